// The flight reconstruction as a sequence of its stages (estimation/flight_stages.hpp).
#include "estimation/flight_fit.hpp"

#include <chrono>

#include "estimation/flight_stages.hpp"

namespace aerofit::estimation {

ReconstructResult Reconstruct(const std::vector<FlightMeasurements>& flights,
                              const dynamics::AeroDatabase<double>& start,
                              const std::vector<FreeCoefficient>& free,
                              const ReconstructOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  ReconstructResult res;
  res.free = free;
  FlightStart s = StartFlights(flights, start, free, o);

  ceres::Solver::Summary summary;
  FlightProblem end = SolveFlights(free, start, o, &s, &summary, &res);
  res.termination = summary.message;
  res.converged = summary.termination_type == ceres::CONVERGENCE;

  // The fitted database.
  res.database = start;
  for (std::size_t f = 0; f < free.size(); ++f) {
    ApplyFreeCoefficient(free[f], s.aero[f].data(), &res.database);
    res.free[f].initial = s.aero[f];
  }
  if (o.tie_yaw_to_pitch) TieYawToPitch(&res.database);

  EvaluateFlightsAtFit(s, free, o, end, &res);
  const FlightCovariance covariance = FlightEstimates(s, free, o, end, &res);
  BestEstimateTrajectories(s, free, o, covariance, &res);
  FlightVerdict(s, free, o, &res);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace aerofit::estimation

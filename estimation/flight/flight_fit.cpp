// The flight reconstruction as a sequence of its stages (estimation/flight/flight_stages.hpp).
#include "aerofit/estimation/flight/flight_fit.hpp"

#include <algorithm>
#include <chrono>

#include "estimation/flight/flight_stages.hpp"

namespace aerofit::estimation {

namespace {

ReconstructResult ReconstructOnce(const std::vector<FlightMeasurements>& flights,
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

/// The free terms started 20 % up and down in turn (a zero start moved by 0.1), within
/// their bounds: another basin than the first start's if the first found a wrong one.
std::vector<FreeCoefficient> PerturbedStart(const std::vector<FreeCoefficient>& free) {
  std::vector<FreeCoefficient> out = free;
  int sign = 1;
  for (FreeCoefficient& f : out)
    for (std::size_t k = 0; k < f.initial.size(); ++k, sign = -sign) {
      double& v = f.initial[k];
      v = v != 0.0 ? v * (1.0 + 0.2 * sign) : 0.1 * sign;
      if (k < f.lower.size()) v = std::max(v, f.lower[k]);
      if (k < f.upper.size()) v = std::min(v, f.upper[k]);
    }
  return out;
}

}  // namespace

ReconstructResult Reconstruct(const std::vector<FlightMeasurements>& flights,
                              const dynamics::AeroDatabase<double>& start,
                              const std::vector<FreeCoefficient>& free,
                              const ReconstructOptions& o) {
  ReconstructResult first = ReconstructOnce(flights, start, free, o);
  if (!first.suspect || !o.restart_when_suspect || free.empty()) return first;
  ReconstructResult second = ReconstructOnce(flights, start, PerturbedStart(free), o);
  ReconstructRestart restart;
  restart.tried = true;
  restart.first_chi_square = first.chi_square;
  restart.second_chi_square = second.chi_square;
  restart.first_converged = first.converged;
  restart.second_converged = second.converged;
  restart.first_suspect = first.suspect;
  restart.second_suspect = second.suspect;
  restart.kept_second = second.converged && second.chi_square < first.chi_square;
  const double other_wall_s = restart.kept_second ? first.wall_time_s : second.wall_time_s;
  ReconstructResult kept = restart.kept_second ? std::move(second) : std::move(first);
  kept.restart = restart;
  kept.wall_time_s += other_wall_s;  // the whole reconstruction's time
  return kept;
}

}  // namespace aerofit::estimation

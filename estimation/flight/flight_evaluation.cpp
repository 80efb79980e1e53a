// The reconstruction at its end point: the data residuals, each flight's channel
// statistics, the chi-square and the degrees of freedom.
#include <cmath>
#include <limits>

#include "estimation/flight/flight_stages.hpp"

namespace aerofit::estimation {

void EvaluateFlightsAtFit(const FlightStart& s, const std::vector<FreeCoefficient>& free,
                          const ReconstructOptions& o, FlightProblem& p,
                          ReconstructResult* result) {
  const std::vector<FlightMeasurements>& flights = s.flights;
  ReconstructResult& res = *result;
  constexpr int kStateSize = kFlightStateSize;
  res.statistics.resize(flights.size());
  int free_terms = 0;
  for (const auto& f : free) free_terms += static_cast<int>(f.terms.size());
  // Evaluate every segment's residuals once more with the final parameters.
  {
    ceres::Problem::EvaluateOptions eo;
    eo.residual_blocks = p.data_blocks;
    std::vector<double> r;
    double cost = 0;
    p.problem->Evaluate(eo, &cost, &r, nullptr, nullptr);
    std::size_t row = 0;
    for (const SegmentCost* seg : p.segments) {
      const SegmentModel& m = seg->model();
      std::size_t f = 0;
      while (f + 1 < flights.size() && &flights[f] != m.flight) ++f;
      for (const auto& [s, c] : m.outputs) {
        const FlightSample& smp = m.flight->samples[s];
        const double z = row < r.size() ? r[row] : 0.0;
        ++row;
        const double resid = z * smp.sigma[c];
        FlightResidualRow rr{flights[f].id,        smp.line, c,           smp.t_s, smp.value[c],
                             smp.value[c] - resid, resid,    smp.sigma[c]};
        res.residuals.push_back(rr);
        res.statistics[f][c].Add(resid, z, smp.t_s, smp.line, 0);
        res.chi_square += z * z;
        ++res.measurements;
      }
      if (m.with_end_state) row += kStateSize;
    }
    for (auto& per : res.statistics)
      for (auto& st : per) st.Finish();
  }
  // Parameters of the equivalent single-shooting problem: 12 per flight for its
  // initial state (the other segments' states are fixed by continuity), the free
  // terms, biases, density scale, wind nodes and the IMU's scale factors and time
  // offsets.
  res.parameters = free_terms;
  for (std::size_t f = 0; f < flights.size(); ++f)
    res.parameters += 12 + (o.gyro_bias ? 3 : 0) + (o.accel_bias ? 3 : 0) +
                      (o.density_scale ? 1 : 0) + WindParameters(o) + ImuParameters(o.imu) +
                      StaticKParameters(o) + (o.gnss_latency_free ? 1 : 0);
  res.parameters -= p.held_count;  // held: fixed, not estimated (a prior is no data)
  res.dof = res.measurements - res.parameters;
  res.reduced_chi_square =
      res.dof > 0 ? res.chi_square / res.dof : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace aerofit::estimation

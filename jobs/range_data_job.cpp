#include "aerofit/jobs/range_data_job.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "aerofit/data/numbers.hpp"
#include "aerofit/dynamics/rotation.hpp"
#include "aerofit/dynamics/state.hpp"
#include "data/echo_value.hpp"

namespace aerofit::jobs {

std::string CheckRangeDataOptions(const RangeDataOptions& o, const std::string& case_name) {
  const std::string id = o.shot_id.empty() ? case_name : o.shot_id;
  if (!data::IsValidShotId(id))
    return "--shot-id: '" + data::EchoValue(id) +
           "' is not a shot id (letters, digits, '_', '-', '.')";
  if (!(std::isfinite(o.sigma_position_m) && o.sigma_position_m >= 0.0))
    return "--sigma-position-m: must be finite and not negative";
  if (!(std::isfinite(o.sigma_angle_deg) && o.sigma_angle_deg >= 0.0))
    return "--sigma-angle-deg: must be finite and not negative";
  if (!std::isfinite(o.sigma_roll_deg)) return "--sigma-roll-deg: must be finite";
  return "";
}

data::RangeShotData RangeDataFromSimulation(const dynamics::SimulationResult& result,
                                            const RangeDataOptions& o,
                                            const std::string& case_name) {
  data::RangeShotData shot;
  shot.shot = o.shot_id.empty() ? case_name : o.shot_id;
  shot.file = o.path;
  std::mt19937_64 rng(o.noise_seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double sigma_angle_rad = o.sigma_angle_deg * data::kRadPerDeg;
  const double sigma_roll_rad =
      o.sigma_roll_deg < 0.0 ? sigma_angle_rad : o.sigma_roll_deg * data::kRadPerDeg;
  for (const auto& smp : result.samples) {
    if (smp.kind != dynamics::SampleKind::kStation && smp.kind != dynamics::SampleKind::kTime)
      continue;
    if (!shot.stations.empty() && !(smp.t_s > shot.stations.back().t_s)) continue;
    data::RangeStation s;
    s.shot = shot.shot;
    s.station = static_cast<int>(shot.stations.size()) + 1;
    s.t_s = smp.t_s;
    const auto e =
        dynamics::EulerFromBodyToPlanet<double>(dynamics::BodyToPlanet<double, 13>(smp.x));
    const double truth[data::kRangeChannels] = {smp.x[0],  smp.x[1],    smp.x[2],
                                                e.phi_rad, e.theta_rad, e.psi_rad};
    for (int c = 0; c < data::kRangeChannels; ++c) {
      const double sigma = c < data::kRangePhi    ? o.sigma_position_m
                           : c == data::kRangePhi ? sigma_roll_rad
                                                  : sigma_angle_rad;
      double v = truth[c] + sigma * n01(rng);
      if (c == data::kRangePhi || c == data::kRangePsi) v = std::remainder(v, 2 * data::kPi);
      if (c == data::kRangeTheta) v = std::clamp(v, -data::kPi / 2, data::kPi / 2);
      s.present[c] = !(c == data::kRangePhi && o.no_roll);
      s.value[c] = s.present[c] ? v : 0.0;
      s.sigma[c] = s.present[c] ? sigma : 0.0;
    }
    shot.stations.push_back(s);
  }
  return shot;
}

}  // namespace aerofit::jobs

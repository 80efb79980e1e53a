// The range fit at its end point: every shot flown at the fitted parameters, its
// residuals, the chi-square, the statistics and the outliers, and why a shot that
// cannot be flown there cannot.
#include <cmath>
#include <cstdio>
#include <map>

#include "estimation/range/range_stages.hpp"
#include "estimation/toolkit/angle_wrap.hpp"

namespace aerofit::estimation {

namespace {

constexpr const char* kChannelLabel[kRangeChannels] = {"x_m",     "y_m",       "z_m",
                                                       "phi_deg", "theta_deg", "psi_deg"};

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// Flies `shot` at the parameters `p` (its state block, then the aero blocks) over
/// all its stations, as ShotResidual does, and says why it cannot be evaluated
/// there: the integration's termination, with the time and the station it stopped
/// before, or the first station and channel whose normalised residual is not
/// finite. Empty when it evaluates. `states` gets the states at the stations
/// reached.
std::string WhyShotFails(const ShotMeasurements& shot, const std::vector<FreeCoefficient>& free,
                         bool tie_yaw_to_pitch, const dynamics::RungeKuttaSettings& integration,
                         const double* const* p,
                         std::vector<dynamics::QuaternionState<double>>* states) {
  states->clear();
  const std::string who = "shot " + shot.id;
  dynamics::QuaternionState<double> x0;
  for (int i = 0; i < kRangeStateSize; ++i) x0[i] = p[0][i];
  if (!x0.allFinite()) return who + ": its initial state is not finite";
  dynamics::VehicleModel<double> model = shot.model;
  for (std::size_t b = 0; b < free.size(); ++b)
    ApplyFreeCoefficient(free[b], p[1 + b], &model.aero);
  if (tie_yaw_to_pitch) TieYawToPitch(&model.aero);
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;
  plan.t_end_s = shot.stations.back().t_s;
  for (const auto& m : shot.stations) plan.times_s.push_back(m.t_s);
  const auto traj =
      FlyShot<double>(model, integration, shot.stations[0].t_s, x0, plan, shot.non_rolling);
  for (const auto& smp : traj.samples)
    if (smp.kind == dynamics::SampleKind::kTime) states->push_back(smp.x);
  const std::size_t reached = states->size();
  if (traj.status != dynamics::IntegrationStatus::kOk || reached < shot.stations.size()) {
    std::string why = who;
    why.append(": the integration stopped at t = ");
    why.append(Number(traj.t_final_s > 0 ? traj.t_final_s : shot.stations[0].t_s)).append(" s");
    if (reached < shot.stations.size()) {
      const auto& m = shot.stations[reached];
      why.append(" before station ").append(std::to_string(m.station));
      why.append(" (line ").append(std::to_string(m.line)).append(", t = ");
      why.append(Number(m.t_s)).append(" s)");
    }
    why.append(": ").append(traj.termination.empty() ? "it ended early" : traj.termination);
    return why;
  }
  for (std::size_t k = 0; k < shot.stations.size(); ++k) {
    const auto& m = shot.stations[k];
    const auto e = dynamics::EulerFromBodyToPlanet<double>(
        dynamics::BodyToPlanet<double, kRangeStateSize>((*states)[k]));
    const double sim[kRangeChannels] = {(*states)[k][0], (*states)[k][1], (*states)[k][2],
                                        e.phi_rad,       e.theta_rad,     e.psi_rad};
    for (int c = 0; c < kRangeChannels; ++c) {
      if (!m.present[c]) continue;
      const double unit = c >= kRangePhi ? 180.0 / M_PI : 1.0;
      const double z = (m.value[c] - sim[c]) / m.sigma[c];
      if (!std::isfinite(z)) {
        // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on a + chain.
        std::string why = who;
        why.append(" station ").append(std::to_string(m.station));
        why.append(" (line ").append(std::to_string(m.line)).append(") ");
        why.append(kChannelLabel[c]).append(": the normalised residual is not finite (measured ");
        why.append(Number(m.value[c] * unit)).append(", simulated ");
        why.append(Number(sim[c] * unit)).append(", sigma ");
        why.append(Number(m.sigma[c] * unit)).append(")");
        return why;
      }
    }
  }
  return "";
}

}  // namespace

ShotStatistics ShotStatisticsOf(const std::string& id, const std::vector<ResidualRow>& rows) {
  ShotStatistics st;
  st.id = id;
  std::map<int, bool> stations;  // station -> any channel measured
  for (const auto& row : rows) {
    if (row.shot != id) continue;
    bool& any = stations[row.station];
    if (!row.present) continue;
    any = true;
    st.channels[row.channel].Add(row.residual, row.residual / row.sigma, row.t_s, row.line,
                                 row.station);
  }
  for (const auto& [station, any] : stations) st.stations_used += any ? 1 : 0;
  for (auto& ch : st.channels) ch.Finish();
  return st;
}

std::vector<std::string> EvaluateAtFit(const std::vector<ShotMeasurements>& shots,
                                       const std::vector<FreeCoefficient>& free,
                                       const RangeBlocks& b, const FitOptions& o, FitResult* res) {
  // measured values of the data, whether or not every shot could be evaluated
  res->chi_square = 0.0;
  for (const auto& shot : shots)
    for (const auto& m : shot.stations)
      for (int c = 0; c < kRangeChannels; ++c) res->measurements += m.present[c] ? 1 : 0;
  std::vector<std::string> failed;
  for (std::size_t s = 0; s < shots.size(); ++s) {
    const auto& shot = shots[s];
    res->shot_ids.push_back(shot.id);
    res->t0_s.push_back(shot.stations[0].t_s);
    Eigen::Matrix<double, 13, 1> x0;
    for (int i = 0; i < kRangeStateSize; ++i) x0[i] = b.states[s][i];
    res->initial_states.push_back(x0);
    std::vector<const double*> params = {b.states[s].data()};
    for (auto& a : b.aero) params.push_back(a.data());
    std::vector<dynamics::QuaternionState<double>> states;
    // The residual rows hold what was evaluated: the stations the shot reached.
    const std::string failure =
        WhyShotFails(shot, free, o.tie_yaw_to_pitch, o.integration, params.data(), &states);
    if (!failure.empty()) {
      failed.push_back(shot.id);
      if (!res->failure.empty()) res->failure.append("; ");
      res->failure.append(failure);
      res->converged = false;
    }
    std::vector<ResidualRow> rows;
    for (std::size_t k = 0; k < states.size(); ++k) {
      const auto& m = shot.stations[k];
      const auto e = dynamics::EulerFromBodyToPlanet<double>(
          dynamics::BodyToPlanet<double, kRangeStateSize>(states[k]));
      const double sim[kRangeChannels] = {states[k][0], states[k][1], states[k][2],
                                          e.phi_rad,    e.theta_rad,  e.psi_rad};
      for (int c = 0; c < kRangeChannels; ++c) {
        ResidualRow row{shot.id,    m.station, m.line, c,          m.t_s,
                        m.value[c], sim[c],    0.0,    m.sigma[c], m.present[c]};
        if (m.present[c]) {
          double d = m.value[c] - sim[c];
          if (c >= kRangePhi) d = WrappedAngleDifference(d);
          row.residual = d;
          const double z = d / m.sigma[c];
          res->chi_square += z * z;
          if (std::abs(z) > o.outlier_threshold_sigma)
            res->outliers.push_back({shot.id, m.station, m.line, c, z});
        }
        rows.push_back(row);
      }
    }
    ShotStatistics st = ShotStatisticsOf(shot.id, rows);
    st.stations_evaluated = static_cast<int>(states.size());
    st.failure = failure;
    res->shots.push_back(st);
    res->residuals.insert(res->residuals.end(), rows.begin(), rows.end());
  }

  if (!failed.empty()) {
    std::string list;
    for (const auto& id : failed) list += (list.empty() ? "" : ", ") + id;
    res->statistics_not_computed = failed.size() == 1 ? "shot " : "shots ";
    res->statistics_not_computed.append(list).append(
        " could not be evaluated at the final parameters");
  } else if (!std::isfinite(res->chi_square)) {
    res->statistics_not_computed = "the chi-square is not finite";
  }
  if (!res->statistics_not_computed.empty()) res->chi_square = kNotComputed;
  return failed;
}

}  // namespace aerofit::estimation

// SegmentSensitivitiesN (estimation/flight/segment_sensitivities.hpp), the definition both
// instantiating files include.
#pragma once

#include <ceres/jet.h>

#include "dynamics/dop853.hpp"
#include "dynamics/equations_of_motion.hpp"
#include "dynamics/propagate.hpp"
#include "dynamics/wind_angles.hpp"
#include "estimation/flight/segment_sensitivities.hpp"
#include "estimation/range/shot_flight.hpp"

namespace aerofit::estimation {

template <int N>
bool SegmentSensitivitiesN(const dynamics::VehicleModel<double>& base, const SegmentParameters& sp,
                           const std::array<double, dynamics::kQuaternionStateSize>& x0, double t0,
                           const std::vector<double>& times, const dynamics::RungeKuttaSettings& rk,
                           Gradients* out) {
  using J = ceres::Jet<double, N>;
  const int lanes = sp.Lanes();
  dynamics::VehicleModel<J> model = base.cast<J>();
  int lane = dynamics::kQuaternionStateSize;
  for (std::size_t f = 0; f < sp.free->size(); ++f) {
    std::vector<J> b;
    for (double v : (*sp.aero)[f]) b.push_back(J(v, lane++));
    ApplyFreeCoefficient((*sp.free)[f], b.data(), &model.aero);
  }
  if (sp.tie) TieYawToPitch(&model.aero);
  model.scale_density = sp.density_free;
  model.density_scale = sp.density_free ? J(sp.density, lane++) : J(1.0);
  std::vector<J>* components[3] = {&model.wind.north_m_s, &model.wind.east_m_s,
                                   &model.wind.down_m_s};
  for (int c = 0; c < 3; ++c) {
    if (!sp.wind_free[c]) continue;
    components[c]->clear();
    for (double v : (*sp.wind)[c]) components[c]->push_back(J(v, lane++));
  }
  dynamics::QuaternionState<J> x;
  for (int i = 0; i < dynamics::kQuaternionStateSize; ++i) x[i] = J(x0[i], i);
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;
  plan.times_s = times;
  plan.t_end_s = times.back();
  ModelRhs<J> rhs{&model};
  dynamics::Dop853<J, dynamics::kQuaternionStateSize, ModelRhs<J>> stepper(rhs, rk);
  const auto traj = dynamics::Propagate<J, dynamics::kQuaternionStateSize>(stepper, t0, x, plan);
  if (traj.status != dynamics::IntegrationStatus::kOk) return false;
  out->clear();
  for (const auto& smp : traj.samples) {
    if (smp.kind != dynamics::SampleKind::kTime) continue;
    const J h = -smp.x[2];
    const auto air = model.atmosphere.Evaluate(h);
    const dynamics::Vec3<J> v =
        dynamics::AirVelocityBody<J, dynamics::kQuaternionStateSize>(model, smp.x);
    const auto a = dynamics::ComputeWindAngles<J>(v, false);
    const J q[4] = {h, a.airspeed_m_s, a.airspeed_m_s / air.speed_of_sound_m_s, a.alpha_total_rad};
    std::array<Eigen::VectorXd, 4> g;
    for (int k = 0; k < 4; ++k) g[k] = q[k].v.head(lanes);
    out->push_back(std::move(g));
  }
  return out->size() == times.size();
}

}  // namespace aerofit::estimation

// Synthetic range shots for the fit tests: the capsule flown by a separate path
// (dynamics::Simulate with the Dormand-Prince 5(4) pair at rtol 1e-13, not the fit's
// DOP853), sampled at range stations, with optional Gaussian noise.
#pragma once

#include <array>
#include <random>
#include <string>
#include <vector>

#include "aerofit/dynamics/simulate.hpp"
#include "aerofit/estimation/range/measurements.hpp"
#include "tests/test_models.hpp"

namespace aerofit::testing {

struct ShotSpec {
  double alpha_t_deg = 10.0, phi_alpha_t_deg = 30.0;
  double p_rad_s = 5.0, q_rad_s = 0.0, r_rad_s = 0.0;
  double station_spacing_m = 2.0, range_m = 200.0;
};

struct Noise {
  double position_m = 0.0, angle_rad = 0.0;
  bool roll_measured = true;
  double roll_rad = -1.0;  // sigma of phi; < 0: angle_rad
  double RollSigma() const { return roll_rad < 0 ? angle_rad : roll_rad; }
};

/// Launch level down-range (theta = alpha, psi = -beta, phi = 0, eqs 70-71).
inline dynamics::QuaternionState<double> LevelLaunch(const ShotSpec& s, double speed = 1000.0) {
  const double d = M_PI / 180;
  double alpha, beta;
  dynamics::AlphaBetaFromTotal(s.alpha_t_deg * d, s.phi_alpha_t_deg * d, &alpha, &beta);
  const Eigen::Vector3d v = dynamics::VelocityFromAlphaBeta(speed, alpha, beta);
  auto x = InitialState(v[0], v[1], v[2], s.p_rad_s, s.q_rad_s, s.r_rad_s, -beta, alpha, 0.0);
  x[0] = 0.0;
  x[1] = 0.0;
  x[2] = -3.0;
  return x;
}

inline estimation::ShotMeasurements MakeShot(const std::string& id,
                                             const dynamics::VehicleModel<double>& truth,
                                             const ShotSpec& spec, const Noise& noise,
                                             std::mt19937* rng) {
  dynamics::OutputPlan plan;
  plan.t_end_s = 1.0;
  plan.stop_at_ground = false;
  plan.stop_after_last_station = true;
  for (double x = 0.0; x <= spec.range_m + 1e-9; x += spec.station_spacing_m)
    plan.stations_x_m.push_back(x);
  dynamics::SimulationSettings s;
  s.integrator = dynamics::IntegratorKind::kDormandPrince;
  s.relative_tolerance = 1e-13;
  s.absolute_tolerance = 1e-15;
  const auto r = dynamics::Simulate(truth, 0.0, LevelLaunch(spec), plan, s);
  estimation::ShotMeasurements shot;
  shot.id = id;
  shot.model = truth;
  std::normal_distribution<double> n01(0.0, 1.0);
  int k = 0;
  for (const auto& smp : r.samples) {
    if (smp.kind != dynamics::SampleKind::kStation && smp.kind != dynamics::SampleKind::kTime)
      continue;
    estimation::StationMeasurement m;
    m.station = k;
    m.line = k + 2;
    m.t_s = smp.t_s;
    const auto e =
        dynamics::EulerFromBodyToPlanet<double>(dynamics::BodyToPlanet<double, 13>(smp.x));
    const double v[6] = {smp.x[0], smp.x[1], smp.x[2], e.phi_rad, e.theta_rad, e.psi_rad};
    for (int c = 0; c < 6; ++c) {
      const double sigma = c < 3
                               ? noise.position_m
                               : (c == estimation::kRangePhi ? noise.RollSigma() : noise.angle_rad);
      m.present[c] = (c != estimation::kRangePhi) || noise.roll_measured;
      m.sigma[c] = sigma > 0 ? sigma : (c < 3 ? 5e-4 : 1.7e-3);  // nominal when noise-free
      m.value[c] = v[c] + (sigma > 0 ? sigma * n01(*rng) : 0.0);
    }
    shot.stations.push_back(m);
    ++k;
  }
  // Station 0 at x = 0 is the launch point itself (sampled by Propagate as a station
  // at t0 only if it is crossed): make sure the first measured time is the start.
  return shot;
}

/// The six measured channels (X, Y, Z, phi, theta, psi) of `model` flown from
/// (t0, x0) by the same separate path as MakeShot (Dormand-Prince 5(4) at rtol 1e-13),
/// sampled at `times_s` (increasing, > t0 or equal to it). Empty if the run fails.
inline std::vector<std::array<double, estimation::kRangeChannels>> ReplayAtTimes(
    const dynamics::VehicleModel<double>& model, double t0_s,
    const dynamics::QuaternionState<double>& x0, const std::vector<double>& times_s) {
  dynamics::OutputPlan plan;
  plan.t_end_s = times_s.back();
  plan.stop_at_ground = false;
  plan.times_s = times_s;
  dynamics::SimulationSettings s;
  s.integrator = dynamics::IntegratorKind::kDormandPrince;
  s.relative_tolerance = 1e-13;
  s.absolute_tolerance = 1e-15;
  const auto r = dynamics::Simulate(model, t0_s, x0, plan, s);
  std::vector<std::array<double, estimation::kRangeChannels>> out;
  if (!r.ok()) return out;
  for (const auto& smp : r.samples) {
    if (smp.kind != dynamics::SampleKind::kTime) continue;
    const auto e =
        dynamics::EulerFromBodyToPlanet<double>(dynamics::BodyToPlanet<double, 13>(smp.x));
    out.push_back({smp.x[0], smp.x[1], smp.x[2], e.phi_rad, e.theta_rad, e.psi_rad});
  }
  if (out.size() != times_s.size()) out.clear();
  return out;
}

}  // namespace aerofit::testing

// Synthetic flights for the reconstruction tests: an entry capsule with Mach-table
// coefficients in the US 1976 atmosphere, flown by a separate path
// (dynamics::Simulate with Dormand-Prince 5(4) at rtol 1e-12, not the estimator's
// DOP853), sampled as an IMU and a position sensor would. The accelerometer is made
// independently of the estimator's measurement model: the specific force is the
// central difference of the simulated planet-frame velocity minus gravity, rotated
// into body axes (f = T_BP^T (dV_P/dt - g)).
#pragma once

#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "aerofit/dynamics/simulate.hpp"
#include "aerofit/estimation/flight/flight_measurements.hpp"
#include "tests/test_models.hpp"

namespace aerofit::testing {

/// A 1 m, 200 kg 70-degree capsule (ballistic coefficient ~170 kg/m^2): C_A_T and
/// C_m(q+alpha_dot) as tables in Mach (the damping turns destabilising below Mach
/// 1.6), C_N_T and C_m0_T linear in alpha_T, a small CM offset for a trim angle.
inline dynamics::VehicleModel<double> EntryCapsule() {
  using dynamics::Curve;
  using dynamics::CurveArgument;
  dynamics::VehicleModel<double> m;
  dynamics::MassProperties p;
  p.mass_kg = 200.0;
  p.ixx_kg_m2 = 25.0;
  p.iyy_kg_m2 = 20.0;
  p.izz_kg_m2 = 20.0;
  m.body = dynamics::RigidBody(p);
  m.r_cm_m = Eigen::Vector3d(0.0, 0.0, 0.01);
  m.gravity = dynamics::Gravity::Earth();
  m.atmosphere = dynamics::Atmosphere::Us1976();
  auto& a = m.aero;
  a.reference_length_m = a.roll_length_m = a.pitch_length_m = a.yaw_length_m = 1.0;
  a.reference_area_m2 = M_PI / 4.0;
  a.static_model = dynamics::StaticModel::kAxisymmetric;
  const std::vector<double> mach = {0.8, 1.2, 1.6, 2.0, 2.4, 2.8, 3.2, 3.6};
  a.c_a_t = Curve<double>::Table(CurveArgument::kMach, mach,
                                 {1.05, 1.30, 1.42, 1.47, 1.50, 1.52, 1.53, 1.535});
  a.c_n_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.0, 0.08});
  a.c_m0_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.0, -0.12});
  a.c_lp = Curve<double>::Constant(-0.005);
  a.c_m_q_plus_alpha_dot = Curve<double>::Table(
      CurveArgument::kMach, mach, {0.10, 0.15, 0.05, -0.05, -0.10, -0.12, -0.13, -0.13});
  a.c_n_r_minus_beta_dot = a.c_m_q_plus_alpha_dot;
  return m;
}

struct FlightSpec {
  double duration_s = 20.0;
  double imu_rate_hz = 50.0, position_rate_hz = 1.0;
  double gyro_bias_rad_s[3] = {2e-4, -1.5e-4, 1e-4};
  double accel_bias_m_s2[3] = {0.02, -0.01, 0.015};
  double gyro_noise_rad_s = 3e-4, accel_noise_m_s2 = 0.01, position_noise_m = 5.0;
  /// The entry's start (EntryState): altitude and flight path angle.
  double altitude_m = 35000.0, flight_path_deg = -25.0;
  /// Another start (at t0_s) instead of the entry's; the samples at t0_s + i / rate.
  std::optional<dynamics::QuaternionState<double>> start;
  double t0_s = 0.0;
  /// An accelerometer reading at the first sample too, by a forward difference
  /// (error h/2 |V''| ~ 1e-3 m/s^2 for a jerk of 20 m/s^3): off, none there.
  bool accel_at_start = false;
};

/// Entry at 35 km, 1000 m/s (Mach 3.3), flight path -25 deg, alpha_T 4 deg, coning
/// (or from another altitude and flight path angle).
inline dynamics::QuaternionState<double> EntryState(double altitude_m = 35000.0,
                                                    double flight_path_deg = -25.0) {
  const double d = M_PI / 180, v = 1000.0, gamma = flight_path_deg * d, at = 4 * d;
  // Level body axes pitched to the flight path, then the wind angles.
  dynamics::QuaternionState<double> x =
      InitialState(v * std::cos(at), v * std::sin(at) * 0.5, v * std::sin(at) * std::sqrt(0.75),
                   0.3, 0.05, -0.04, 0.0, gamma + at * std::sqrt(0.75), 0.0);
  x[0] = 0.0;
  x[1] = 0.0;
  x[2] = -altitude_m;
  return x;
}

inline estimation::FlightMeasurements MakeFlight(const dynamics::VehicleModel<double>& truth,
                                                 const FlightSpec& spec, std::mt19937* rng) {
  const double dt = 1.0 / spec.imu_rate_hz, h = 1e-4;
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;
  const int n = static_cast<int>(std::round(spec.duration_s * spec.imu_rate_hz));
  for (int i = 0; i <= n; ++i) {
    const double t = i * dt;
    if (i > 0) plan.times_s.push_back(t - h);
    plan.times_s.push_back(t);
    plan.times_s.push_back(t + h);
  }
  plan.t_end_s = plan.times_s.back();
  dynamics::SimulationSettings s;
  s.integrator = dynamics::IntegratorKind::kDormandPrince;
  s.relative_tolerance = 1e-12;
  s.absolute_tolerance = 1e-12;
  s.max_steps = 10000000;
  for (double& t : plan.times_s) t += spec.t0_s;
  plan.t_end_s = plan.times_s.back();
  const auto r = dynamics::Simulate(
      truth, spec.t0_s,
      spec.start ? *spec.start : EntryState(spec.altitude_m, spec.flight_path_deg), plan, s);
  std::vector<const dynamics::QuaternionState<double>*> x;
  for (const auto& smp : r.samples)
    if (smp.kind == dynamics::SampleKind::kTime) x.push_back(&smp.x);
  if (x.size() < plan.times_s.size())  // the flight ended early (the ground, the tables)
    throw std::runtime_error("the synthetic flight flew " + std::to_string(x.size()) + " of its " +
                             std::to_string(plan.times_s.size()) + " sample times, to " +
                             std::to_string(x.empty() ? 0.0 : -(*x.back())[2]) + " m (" +
                             r.termination + ")");
  estimation::FlightMeasurements f;
  f.id = "flight";
  f.file = "synthetic";
  f.model = truth;
  std::normal_distribution<double> n01(0.0, 1.0);
  const int every = static_cast<int>(std::round(spec.imu_rate_hz / spec.position_rate_hz));
  auto v_planet = [&](const dynamics::QuaternionState<double>& s) {
    return Eigen::Vector3d(dynamics::BodyToPlanet<double, 13>(s) * s.segment<3>(3));
  };
  for (int i = 0; i <= n; ++i) {
    // Index of t_i in the sample list: t_0, t_0 + h, then (t_i - h, t_i, t_i + h).
    const int k = 3 * i;  // t_0, t_0 + h, then (t_i - h, t_i, t_i + h) for i >= 1
    const auto& xi = *x[k];
    estimation::FlightSample m;
    m.line = i + 2;
    m.t_s = spec.t0_s + i * dt;
    using enum dynamics::FlightChannel;
    for (int a = 0; a < 3; ++a) {
      const int c = kFlightP + a;
      m.present[c] = true;
      m.sigma[c] = spec.gyro_noise_rad_s;
      m.value[c] = xi[6 + a] + spec.gyro_bias_rad_s[a] + spec.gyro_noise_rad_s * n01(*rng);
    }
    // Specific force by central differences (error h^2/6 |V'''| ~ 1e-4 m/s^2, a
    // hundredth of the noise); none at t_0, where only t_0 + h exists.
    const Eigen::Vector3d dv =
        i == 0 ? Eigen::Vector3d((v_planet(*x[1]) - v_planet(*x[0])) / h)
               : Eigen::Vector3d((v_planet(*x[k + 1]) - v_planet(*x[k - 1])) / (2 * h));
    const Eigen::Vector3d f_body = dynamics::BodyToPlanet<double, 13>(xi).transpose() *
                                   (dv - Eigen::Vector3d(0, 0, truth.gravity.g_m_s2));
    for (int a = 0; a < 3 && (i > 0 || spec.accel_at_start); ++a) {
      const int c = kFlightAx + a;
      m.present[c] = true;
      m.sigma[c] = spec.accel_noise_m_s2;
      m.value[c] = f_body[a] + spec.accel_bias_m_s2[a] + spec.accel_noise_m_s2 * n01(*rng);
    }
    if (i % every == 0)
      for (int a = 0; a < 3; ++a) {
        const int c = kFlightX + a;
        m.present[c] = true;
        m.sigma[c] = spec.position_noise_m;
        m.value[c] = xi[a] + spec.position_noise_m * n01(*rng);
      }
    f.samples.push_back(m);
  }
  return f;
}

}  // namespace aerofit::testing

// A synthetic flight of the entry capsule (tests/flight_data.hpp) as a mounted IMU
// reads it, made by a path apart from the estimator's IMU model
// (aerofit/estimation/flight/imu_model.hpp): the flight from dynamics::Simulate (Dormand-Prince at
// rtol 1e-12), each sensor sampled at its own shifted time t + dt exactly (not to
// first order), and the accelerometer from kinematics alone: the planet-frame
// velocity of the sensor's point, V_P + T_BP (omega x r), differenced centrally,
// gravity subtracted, rotated into body and then sensor axes. No right-hand side
// (no omega_dot, no aerodynamic force) enters the readings.
#pragma once

#include <Eigen/Core>
#include <map>
#include <random>
#include <set>
#include <stdexcept>

#include "tests/flight_data.hpp"

namespace aerofit::testing {

struct MountedImu {
  Eigen::Matrix3d body_from_sensor = Eigen::Matrix3d::Identity();  // v_body = M v_sensor
  Eigen::Vector3d lever_arm_body_m = Eigen::Vector3d::Zero();      // r_imu - r_cm
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();            // (1 + s) true + b
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();
  double gyro_time_offset_s = 0.0, accel_time_offset_s = 0.0;  // reads at t + dt
};

/// As MakeFlight (a 50 Hz IMU, 1 Hz position, `spec`'s noise and biases, now in
/// sensor axes), with the IMU mounted as `imu`. A row's accelerometer is left out
/// where t + dt - h < 0 (before the flight).
inline estimation::FlightMeasurements MakeMountedImuFlight(
    const dynamics::VehicleModel<double>& truth, const FlightSpec& spec, const MountedImu& imu,
    std::mt19937* rng) {
  const double dt = 1.0 / spec.imu_rate_hz, h = 1e-4;
  const int n = static_cast<int>(std::round(spec.duration_s * spec.imu_rate_hz));
  const double dg = imu.gyro_time_offset_s, da = imu.accel_time_offset_s;
  std::set<double> times;
  for (int i = 0; i <= n; ++i) {
    const double t = i * dt;
    for (double s : {t, t + dg, t + da, t + da - h, t + da + h})
      if (s >= 0.0) times.insert(s);
  }
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;
  plan.times_s.assign(times.begin(), times.end());
  plan.t_end_s = plan.times_s.back();
  dynamics::SimulationSettings s;
  s.integrator = dynamics::IntegratorKind::kDormandPrince;
  s.relative_tolerance = 1e-12;
  s.absolute_tolerance = 1e-12;
  s.max_steps = 10000000;
  const auto r =
      dynamics::Simulate(truth, 0.0, EntryState(spec.altitude_m, spec.flight_path_deg), plan, s);
  std::map<double, const dynamics::QuaternionState<double>*> at;
  std::size_t k = 0;
  for (const auto& smp : r.samples)
    if (smp.kind == dynamics::SampleKind::kTime && k < plan.times_s.size())
      at[plan.times_s[k++]] = &smp.x;
  if (k < plan.times_s.size()) throw std::runtime_error("the synthetic flight ended early");
  auto x_at = [&](double t) -> const dynamics::QuaternionState<double>& { return *at.at(t); };
  const Eigen::Vector3d r_b = imu.lever_arm_body_m;
  // The sensor point's planet-frame velocity: V_P + T_BP (omega x r), rigid body.
  auto v_sensor_planet = [&](const dynamics::QuaternionState<double>& x) {
    const Eigen::Matrix3d t_bp = dynamics::BodyToPlanet<double, 13>(x);
    const Eigen::Vector3d omega = x.segment<3>(6);
    return Eigen::Vector3d(t_bp * (x.segment<3>(3) + omega.cross(r_b)));
  };
  const Eigen::Matrix3d sensor_from_body = imu.body_from_sensor.transpose();

  estimation::FlightMeasurements f;
  f.id = "flight";
  f.file = "synthetic";
  f.model = truth;
  std::normal_distribution<double> n01(0.0, 1.0);
  const int every = static_cast<int>(std::round(spec.imu_rate_hz / spec.position_rate_hz));
  using enum dynamics::FlightChannel;
  for (int i = 0; i <= n; ++i) {
    const double t = i * dt;
    estimation::FlightSample m;
    m.line = i + 2;
    m.t_s = t;
    if (t + dg >= 0.0) {
      const Eigen::Vector3d g = sensor_from_body * x_at(t + dg).segment<3>(6);
      for (int a = 0; a < 3; ++a) {
        const int c = kFlightP + a;
        m.present[c] = true;
        m.sigma[c] = spec.gyro_noise_rad_s;
        m.value[c] = (1 + imu.gyro_scale[a]) * g[a] + spec.gyro_bias_rad_s[a] +
                     spec.gyro_noise_rad_s * n01(*rng);
      }
    }
    if (t + da - h >= 0.0) {
      // Central difference: error h^2/6 |a'| ~ 1e-8 m/s^2, and rounding 1e-16 * 1000
      // m/s / 1e-4 s = 1e-9 m/s^2, both far below the 0.01 m/s^2 noise.
      const Eigen::Vector3d a_p =
          (v_sensor_planet(x_at(t + da + h)) - v_sensor_planet(x_at(t + da - h))) / (2 * h);
      const Eigen::Vector3d f_body = dynamics::BodyToPlanet<double, 13>(x_at(t + da)).transpose() *
                                     (a_p - Eigen::Vector3d(0, 0, truth.gravity.g_m_s2));
      const Eigen::Vector3d f_sensor = sensor_from_body * f_body;
      for (int a = 0; a < 3; ++a) {
        const int c = kFlightAx + a;
        m.present[c] = true;
        m.sigma[c] = spec.accel_noise_m_s2;
        m.value[c] = (1 + imu.accel_scale[a]) * f_sensor[a] + spec.accel_bias_m_s2[a] +
                     spec.accel_noise_m_s2 * n01(*rng);
      }
    }
    if (i % every == 0)
      for (int a = 0; a < 3; ++a) {
        const int c = kFlightX + a;
        m.present[c] = true;
        m.sigma[c] = spec.position_noise_m;
        m.value[c] = x_at(t)[a] + spec.position_noise_m * n01(*rng);
      }
    f.samples.push_back(m);
  }
  return f;
}

}  // namespace aerofit::testing

// What a mounted IMU reads (aerofit/estimation/flight/imu_model.hpp's ImuModel) at a state, in the
// state's scalar, and the readings turned into body axes: the reconstruction's
// measurement model of the IMU channels. Internal: the templated model behind it
// (dynamics/equations_of_motion.hpp) reaches no public header.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "aerofit/dynamics/state.hpp"
#include "aerofit/estimation/flight/imu_model.hpp"
#include "dynamics/equations_of_motion.hpp"
#include "estimation/flight/flight_outputs.hpp"

namespace aerofit::estimation {

/// What the mounted IMU reads at the state x, sensor axes, before scale factors and
/// biases:
///   gyro  = R_sb omega(x_g),
///   accel = R_sb (F_aero(x_a) / m + omega_dot(x_a) x r + omega(x_a) x (omega(x_a) x r)),
/// with R_sb = body_from_sensor^T, r the lever arm, and the time offsets to first
/// order through the state: x_g = x + dt_g xdot(x), x_a = x + dt_a xdot(x), so that
/// y(x_g) = y(t) + dt_g ydot(t) + O(dt^2) for any reading y of the state (the
/// right-hand side does not depend on time). It holds while dt^2 |y''| / 2 is far
/// below the channel's sigma (docs/flight-data.md). The acceleration of a point r
/// of a rigid body is a_cm + omega_dot x r + omega x (omega x r); the specific
/// force subtracts gravity, which acts on the whole body alike, so only the
/// aerodynamic force (every non-gravitational force) of a_cm remains (eqs 40-43).
/// omega_dot is the right-hand side's rate derivative, eq (89).
/// \param[in] dt_gyro_s, dt_accel_s  the time offsets (Jets when estimated)
/// \param[out] gyro_rad_s, accel_m_s2  sensor axes; either may be null (not wanted)
template <typename T>
void PredictImuReadings(const dynamics::VehicleModel<T>& model,
                        const dynamics::QuaternionState<T>& x, const ImuModel& imu,
                        const T& dt_gyro_s, const T& dt_accel_s, dynamics::Vec3<T>* gyro_rad_s,
                        dynamics::Vec3<T>* accel_m_s2,
                        double t_s = std::numeric_limits<double>::quiet_NaN()) {
  using dynamics::kQuaternionStateSize;
  using dynamics::kRateIndex;
  const Eigen::Matrix<T, 3, 3> sensor_from_body = imu.body_from_sensor.transpose().cast<T>();
  dynamics::QuaternionState<T> xdot;
  dynamics::EvaluateRhsAt<T, kQuaternionStateSize>(model, t_s, x, &xdot);
  if (gyro_rad_s != nullptr) {
    const dynamics::Vec3<T> omega =
        x.template segment<3>(kRateIndex) + dt_gyro_s * xdot.template segment<3>(kRateIndex);
    *gyro_rad_s = sensor_from_body * omega;
  }
  if (accel_m_s2 != nullptr) {
    const dynamics::QuaternionState<T> xa = x + dt_accel_s * xdot;
    dynamics::QuaternionState<T> xa_dot;
    dynamics::RhsWorkspace<T> ws;
    const double t_a = t_s + dynamics::ScalarPart(dt_accel_s);
    dynamics::EvaluateRhsAt<T, kQuaternionStateSize>(model, t_a, xa, &xa_dot, &ws);
    const dynamics::Vec3<T> omega = xa.template segment<3>(kRateIndex);
    const dynamics::Vec3<T> omega_dot = xa_dot.template segment<3>(kRateIndex);
    dynamics::Vec3<T> f_body;
    if (!model.motor) {
      const dynamics::Vec3<T> r = imu.lever_arm_body_m.cast<T>();
      const double inv_mass = 1.0 / model.body.properties.mass_kg;
      f_body = ws.force_aero_body_n * inv_mass + omega_dot.cross(r) + omega.cross(omega.cross(r));
    } else {
      // The lever arm from the centre of mass now: the arm given is from the burnout
      // centre (r_cm_m), and the centre moves forward as the propellant burns. The
      // arm's own rate (the centre moving in the body) is left out, as in the
      // kinematic mode (docs/kinematic.md).
      const Eigen::Vector3d arm = imu.lever_arm_body_m + (model.r_cm_m - ws.r_cm_m);
      const dynamics::Vec3<T> r = arm.cast<T>();
      f_body = ws.SpecificForceBody() + omega_dot.cross(r) + omega.cross(omega.cross(r));
    }
    *accel_m_s2 = sensor_from_body * f_body;
  }
}

/// PredictFlightChannels with the IMU channels (p, q, r, ax, ay, az) as the mounted
/// IMU reads them (PredictImuReadings): sensor axes, at the sensor, time offsets.
template <typename T>
void PredictMountedImu(const dynamics::VehicleModel<T>& model,
                       const dynamics::QuaternionState<T>& x, const ImuModel& imu,
                       const T& dt_gyro_s, const T& dt_accel_s,
                       const std::array<bool, kFlightChannels>& wanted,
                       std::array<T, kFlightChannels>* out,
                       double t_s = std::numeric_limits<double>::quiet_NaN()) {
  std::array<bool, kFlightChannels> others = wanted;
  bool gyro = false, accel = false;
  for (int i = 0; i < 3; ++i) {
    gyro = gyro || wanted[kFlightP + i];
    accel = accel || wanted[kFlightAx + i];
    others[kFlightP + i] = others[kFlightAx + i] = false;
  }
  PredictFlightChannels<T>(model, x, others, out, t_s);
  if (!gyro && !accel) return;
  dynamics::Vec3<T> g, a;
  PredictImuReadings<T>(model, x, imu, dt_gyro_s, dt_accel_s, gyro ? &g : nullptr,
                        accel ? &a : nullptr, t_s);
  for (int i = 0; i < 3; ++i) {
    if (gyro) (*out)[kFlightP + i] = g[i];
    if (accel) (*out)[kFlightAx + i] = a[i];
  }
}

/// The flight with its gyro channels rotated into body axes (absent sensor axes as
/// 0; a body rate present where any gyro is), for the data's guesses of the states
/// (InitialFlightGuess, SegmentGuessesFromData), which read body rates. Scale
/// factors, biases and time offsets are left out: they are small, and the guesses
/// only start the fit.
inline FlightMeasurements GyrosInBodyAxes(const FlightMeasurements& flight, const ImuModel& imu) {
  FlightMeasurements out = flight;
  for (FlightSample& s : out.samples) {
    Eigen::Vector3d sensor = Eigen::Vector3d::Zero();
    bool any = false;
    for (int i = 0; i < 3; ++i)
      if (s.present[kFlightP + i]) {
        sensor[i] = s.value[kFlightP + i];
        any = true;
      }
    if (!any) continue;
    const Eigen::Vector3d body = imu.body_from_sensor * sensor;
    for (int i = 0; i < 3; ++i) {
      s.value[kFlightP + i] = body[i];
      s.present[kFlightP + i] = true;
    }
  }
  return out;
}

/// The samples with a mounted IMU's gyro and accelerometer readings rotated into body
/// axes (v_body = M v_sensor; the lever arm and scale factors left as they are): what
/// the strapdown start integrates (aerofit/estimation/flight/strapdown.hpp). A sample with only some
/// of a sensor's three axes keeps them as they are.
inline std::vector<FlightSample> ImuInBodyAxes(const std::vector<FlightSample>& samples,
                                               const ImuModel& imu) {
  std::vector<FlightSample> out = samples;
  if (imu.body_from_sensor == Eigen::Matrix3d::Identity()) return out;
  for (FlightSample& s : out)
    for (int first : {static_cast<int>(kFlightP), static_cast<int>(kFlightAx)}) {
      if (!(s.present[first] && s.present[first + 1] && s.present[first + 2])) continue;
      const Eigen::Vector3d body =
          imu.body_from_sensor *
          Eigen::Vector3d(s.value[first], s.value[first + 1], s.value[first + 2]);
      for (int i = 0; i < 3; ++i) s.value[first + i] = body[i];
    }
  return out;
}

}  // namespace aerofit::estimation

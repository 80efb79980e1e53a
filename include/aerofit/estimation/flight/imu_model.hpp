// The IMU as it is flown (docs/flight-data.md, "The IMU as mounted"): a rotation
// from the sensor's axes to body axes, the sensor's position away from the centre
// of mass (a lever arm), a scale factor per axis and a time offset per sensor. What
// the mounted gyros and accelerometer read for a given 13-state, in the scalar of
// the state, before the scale factors and biases (estimation/flight/segment_cost.hpp
// applies those: they enter linearly).
//
// The data stay in sensor axes; the body-axis quantities of the model are rotated
// into them. The model's centre of mass is constant (dynamics::VehicleModel::r_cm_m,
// constant mass properties), so the lever arm r = r_imu - r_cm is constant too.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <string>

#include "aerofit/dynamics/state.hpp"
#include "aerofit/estimation/flight/flight_measurements.hpp"

namespace aerofit::estimation {

/// One sensor's time offset dt: the reading logged at time t is the quantity at
/// t + dt (samples stamped with a latency L, later than the instant they measure:
/// dt = -L).
struct ImuTimeOffset {
  bool free = false;
  double value_s = 0.0;  // the held value, or where the estimate starts when free
};

struct ImuModel {
  /// v_body = body_from_sensor v_sensor. Row i holds the sensor-axis components of
  /// the body's axis i (for an axis map, the signed sensor axis that is the body's
  /// x, y, z); the sensor reads body_from_sensor^T v_body.
  Eigen::Matrix3d body_from_sensor = Eigen::Matrix3d::Identity();
  /// r = r_imu - r_cm, body axes, m: from the centre of mass to the sensor.
  Eigen::Vector3d lever_arm_body_m = Eigen::Vector3d::Zero();
  /// Per-axis scale factors s (reading = (1 + s) true + bias), estimated when free,
  /// else 0 (an ideal scale).
  bool gyro_scale_free = false, accel_scale_free = false;
  ImuTimeOffset gyro_time_offset, accel_time_offset;

  /// True for the ideal IMU of the plain channels: body axes, at the centre of
  /// mass, no time offset (held at 0). Scale factors are SegmentCost's and do not
  /// count here.
  bool AtCentreOfMassInBodyAxes() const {
    return body_from_sensor == Eigen::Matrix3d::Identity() && lever_arm_body_m.isZero(0.0) &&
           !gyro_time_offset.free && gyro_time_offset.value_s == 0.0 && !accel_time_offset.free &&
           accel_time_offset.value_s == 0.0;
  }
  /// body_from_sensor a proper rotation (orthonormal to 1e-9, det +1), the lever
  /// arm and the offsets finite.
  bool IsValid(std::string* error) const {
    auto fail = [&](const char* why) {
      if (error) *error = why;
      return false;
    };
    if (!body_from_sensor.allFinite() || !lever_arm_body_m.allFinite() ||
        !std::isfinite(gyro_time_offset.value_s) || !std::isfinite(accel_time_offset.value_s))
      return fail("IMU mounting, lever arm and time offsets must be finite");
    const double ortho =
        (body_from_sensor * body_from_sensor.transpose() - Eigen::Matrix3d::Identity()).norm();
    if (ortho > 1e-9 || std::abs(body_from_sensor.determinant() - 1.0) > 1e-9)
      return fail("IMU mounting is not a proper rotation (orthonormal, det +1)");
    return true;
  }
};

/// The estimated parameters of ImuModel per flight: 3 per free scale factor, 1 per
/// free time offset.
inline int ImuParameters(const ImuModel& imu) {
  return 3 * (static_cast<int>(imu.gyro_scale_free) + static_cast<int>(imu.accel_scale_free)) +
         static_cast<int>(imu.gyro_time_offset.free) + static_cast<int>(imu.accel_time_offset.free);
}

/// Parameter blocks of ImuModel in a segment's integration (1 each): the free time
/// offsets (gyro first). The scale factors are not among them (linear).
inline int ImuTimeOffsetBlocks(const ImuModel* imu) {
  return imu == nullptr ? 0
                        : static_cast<int>(imu->gyro_time_offset.free) +
                              static_cast<int>(imu->accel_time_offset.free);
}

}  // namespace aerofit::estimation

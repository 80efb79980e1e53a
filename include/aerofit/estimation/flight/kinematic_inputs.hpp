// The kinematic mode's inputs as plain structs (estimation/flight/kinematic_model.hpp holds
// the equations, in any scalar): an IMU reading, the rail, the mounting, the motor.
// Light, for the fit's options and the readers.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "aerofit/dynamics/motor.hpp"

namespace aerofit::estimation {

/// One IMU reading as logged: sensor axes, SI.
struct KinematicImuReading {
  double t_s = 0.0;
  int line = 0;
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();
};

/// The launch rail in the kinematic path (docs/kinematic.md, "The rail").
struct KinematicRail {
  /// Lift-off: the body is at rest on the rail before it (the reading's time).
  double liftoff_s = 0.0;
  /// The travel left to the last button's release, from where the path starts.
  double remaining_m = 0.0;
  /// At rest, the body starts to move when u . a exceeds this (m/s^2): below it the
  /// reading's noise, not thrust (the strapdown's lift-off excess).
  double start_threshold_m_s2 = 2.0;
};

/// The mounting and lever arm, fixed; or the lever arm per reading (its index in the
/// readings) where the centre of mass moves over a burn.
struct KinematicMounting {
  Eigen::Matrix3d body_from_sensor = Eigen::Matrix3d::Identity();
  Eigen::Vector3d lever_arm_body_m = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> lever_arm_by_reading;
};

/// The motor in the force rows (aerofit/dynamics/motor.hpp): thrust along body x, s T(t - t_ign),
/// and the burning mass; the path does not need it (the IMU reads the thrust).
using KinematicMotor = dynamics::Motor;

}  // namespace aerofit::estimation

// The IMU as it is mounted (docs/flight-case.md, "imu"; docs/flight-data.md, "The
// IMU as mounted"): the rotation from the sensor's axes to body axes, given as an
// axis map or a quaternion, the sensor's position, and which scale factors and time
// offsets a reconstruction estimates. The parsers return a message instead of
// throwing, so that the flight case (an InputError at its key) and `aerofit
// simulate --imu-axes` (an option error) share them.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

namespace aerofit::data {

class YamlMap;

/// The rotation of an axis map: `axes[i]` names the signed sensor axis that is the
/// body's axis i (i = x, y, z): "X", "+X", "-X", "Y", ..., upper case. Row i of
/// `body_from_sensor` is that signed unit vector in sensor components, so v_body =
/// body_from_sensor v_sensor. The Hedy flight computer's -Y axis points to the nose:
/// axes {x: -Y, y: X, z: Z}, body x = -Y_sensor. On failure returns the message and
/// sets `*bad` to the index (0..2) of the entry at fault, or -1 for the whole map
/// (a reflection, det -1); returns "" on success.
std::string BodyFromSensorAxes(const std::array<std::string, 3>& axes,
                               Eigen::Matrix3d* body_from_sensor, int* bad);

/// The rotation of a unit quaternion q = (w, x, y, z) (Hamilton, scalar first) that
/// turns the sensor's axes into the body's: v_body = R(q) v_sensor. Its norm must be
/// 1 to 1e-6 (it is then normalised); returns "" or the message.
std::string BodyFromSensorQuaternion(const std::array<double, 4>& wxyz,
                                     Eigen::Matrix3d* body_from_sensor);

/// One sensor's time offset: estimated from `initial_s`, or held at `held_s`.
struct ImuTimeOffsetSpec {
  bool free = false;
  double value_s = 0.0;  // held_s, or initial_s when free
};

/// A flight case's optional `imu:` block, SI.
struct ImuSpec {
  bool given = false;
  int line = 0;  // of the block
  Eigen::Matrix3d body_from_sensor = Eigen::Matrix3d::Identity();
  /// The sensor's position from the body datum O (as vehicle.centre_of_mass_m), and
  /// the lever arm r = r_imu - r_cm, body axes, m (zero when not given: at the CM).
  bool position_given = false;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d lever_arm_body_m = Eigen::Vector3d::Zero();
  bool gyro_scale = false, accel_scale = false;
  ImuTimeOffsetSpec gyro_time_offset, accel_time_offset;
  /// `misalignment: {free: true}`: the board's small tilt to the vehicle's axis,
  /// free (the kinematic mode; docs/kinematic.md). Its line, for a refusal.
  bool misalignment_free = false;
  int misalignment_line = 0;
};

/// Reads root's optional `imu:` mapping; `r_cm_m` is the vehicle's centre of mass
/// from O. Throws InputError at the key at fault.
ImuSpec ReadImuSpec(const YamlMap& root, const Eigen::Vector3d& r_cm_m);

}  // namespace aerofit::data

// A strapdown integration of the IMU from the launch rail: the reconstruction's
// start (first state and every multiple-shooting segment start) for a vehicle
// launched from a rail, where the position fixes alone put the fit in wrong basins
// (docs/reconstruct.md, "Initial guesses"). From the samples' gyros (p, q, r, rad/s)
// and specific force (body axes, m/s^2), in the flat planet frame (X north, Y east,
// Z down; gravity g along +Z_P, eqs 48-57):
//  - rest on the rail: the gyro biases (the mean rate: bias plus earth rate, which is
//    ignored), the roll (RollFromRestSpecificForce) and the accelerometer biases the
//    rest reading determines (axial, and lateral along the reading's own direction);
//  - the rail: 1-D motion along the rail with the axial specific force, the attitude
//    the rail's, turning only in roll, until the vehicle has travelled the rail;
//  - then free 6-DOF strapdown: attitude by eqs (24)-(27), RK4 with the rates linear
//    between samples; velocity and position from the specific force rotated to the
//    planet frame plus gravity, exact for an acceleration linear between samples;
//  - aided by the position fixes (barometric altitude h_m, or X_P, Y_P, Z_P channels)
//    after the rail: per axis a least-squares velocity-and-acceleration correction
//    so that the integrated position does not drift quadratically.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "aerofit/dynamics/state.hpp"
#include "aerofit/estimation/flight/flight_measurements.hpp"

namespace aerofit::estimation {

/// The launch rail: its direction (body x on it) and length. SI inside; the flight
/// case gives degrees (docs/flight-case.md, "start").
struct StrapdownRail {
  double elevation_rad = 0.0;  // above the horizon, (0, pi/2]
  double heading_rad = 0.0;    // from north (X_P) towards east (Y_P)
  double length_m = 0.0;       // travel along the rail until the vehicle is free, >= 0
  /// The rail's unit vector in planet axes (X north, Y east, Z down).
  Eigen::Vector3d DirectionPlanet() const;
};

struct StrapdownOptions {
  StrapdownRail rail;
  /// The samples at or before this time are at rest on the rail. NaN: lift-off is
  /// detected as the first sample from which the mean axial specific force over
  /// `liftoff_window_s` exceeds g sin(elevation) by `liftoff_excess_m_s2` (a mean, so
  /// that a shock on the pad does not count: Hedy's log has one of 18.8 m/s^2 0.6 s
  /// before ignition), and the rest ends `liftoff_margin_s` before it (thrust builds
  /// up before it crosses the threshold).
  double rest_until_s = std::numeric_limits<double>::quiet_NaN();
  double liftoff_excess_m_s2 = 2.0;
  double liftoff_window_s = 0.05;
  double liftoff_margin_s = 0.05;
  bool estimate_gyro_bias = true;
  bool estimate_accel_bias = true;
  /// Correct the integrated position after the rail with the position fixes
  /// (h_m, or X_P, Y_P, Z_P); see StrapdownResult::aiding_*.
  bool position_aiding = true;
  /// The samples after this time are not read (NaN: all): the reconstruction stops
  /// the strapdown at its fitted window's end, so that the aiding fits the flight it
  /// starts, not a descent under a parachute the coast's drift says nothing of.
  double until_s = std::numeric_limits<double>::quiet_NaN();
  /// The aiding fits the fixes from this time on (NaN, or before the rail exit: from
  /// the rail exit) and corrects the points from then on, with an offset free when it
  /// is after the rail exit. The reconstruction sets it to its window's start: in a
  /// coast the specific force is small and the strapdown's error is what it had
  /// there plus a velocity error and an accelerometer bias's drift, the correction's
  /// own form; through a boost it is not (an attitude error times the thrust).
  double aiding_from_s = std::numeric_limits<double>::quiet_NaN();
  bool IsValid(std::string* error) const;
};

/// One point of the strapdown trajectory, at an IMU sample's time.
struct StrapdownPoint {
  double t_s = 0.0;
  Eigen::Vector3d r_planet_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_planet_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_body_rad_s = Eigen::Vector3d::Zero();  // gyros less their bias
  Eigen::Vector4d eps = Eigen::Vector4d(0, 0, 0, 1);           // body to planet, scalar-last
};

/// One IMU reading: a sample with all of p, q, r, ax, ay, az.
struct ImuReading {
  double t_s = 0.0;
  Eigen::Vector3d omega_body_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_body_m_s2 = Eigen::Vector3d::Zero();  // specific force
};

struct StrapdownResult {
  std::vector<StrapdownPoint> points;  // one per IMU reading, in time
  int rest_samples = 0;
  double rest_end_s = std::numeric_limits<double>::quiet_NaN();  // last rest sample
  /// The first sample the rail phase moves at, and the first free one (NaN: the
  /// vehicle never left the rail within the samples).
  double liftoff_s = std::numeric_limits<double>::quiet_NaN();
  double rail_exit_s = std::numeric_limits<double>::quiet_NaN();
  /// The roll on the rail (phi of eq 23 with psi = heading, theta = elevation) from
  /// the rest specific force; 0 and not determined without rest samples or on a
  /// vertical rail.
  double roll_rad = 0.0;
  bool roll_determined = false;
  /// Biases (body axes) subtracted from the readings, and their 1-sigma from the
  /// rest samples' scatter (NaN where not determined: no rest, a single sample, or
  /// the accelerometer's lateral component across the rest reading, which is the
  /// roll's own; its value is then 0).
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_sigma_rad_s = Eigen::Vector3d::Constant(std::nan(""));
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_sigma_m_s2 = Eigen::Vector3d::Constant(std::nan(""));
  /// Position aiding, per planet axis: the fixes used and the fitted correction
  /// delta(tau) = c0 + c1 tau + c2 tau^2 / 2, tau = t - aiding_from_s (the rail exit
  /// or StrapdownOptions::aiding_from_s; c0 only where the rest gave no fix of that
  /// axis, or from a time after the rail exit), added to the position (and its
  /// derivative to the velocity) from aiding_from_s on.
  double aiding_from_s = std::numeric_limits<double>::quiet_NaN();
  std::array<int, 3> aiding_fixes{};
  Eigen::Vector3d aiding_offset_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d aiding_velocity_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d aiding_acceleration_m_s2 = Eigen::Vector3d::Zero();

  /// The 13-state (eq 22 inverted for the body velocity) at t_s, linear between
  /// points (the quaternion renormalised); the end points beyond them.
  dynamics::QuaternionState<double> StateAt(double t_s) const;
};

/// The roll angle phi of a body at rest whose x axis is at elevation theta (any
/// heading), from the y and z components of its specific force. At rest the
/// accelerometer reads f_B = [T_BP]^T (0 - g_P) = -g (third row of [T_BP]) =
/// (g sin(theta), -g cos(theta) sin(phi), -g cos(theta) cos(phi)) by eq (23), so
///     phi = atan2(-f_y, -f_z)   (for cos(theta) > 0),
/// phi positive right wing (body y) down: the sign of eq (23). Undefined (0) where
/// f_y = f_z = 0 (a vertical rail).
double RollFromRestSpecificForce(double f_y_m_s2, double f_z_m_s2);

/// Euler parameters of body x along the rail, rolled by phi: eq (23) with psi the
/// heading and theta the elevation, then eqs (32)-(36).
Eigen::Vector4d RailAttitude(const StrapdownRail& rail, double roll_rad);

/// The samples with all six IMU channels, as readings.
std::vector<ImuReading> ImuReadings(const std::vector<FlightSample>& samples);

/// Free 6-DOF strapdown from `start` (at readings[first].t_s), the readings less
/// the biases: points for readings[first..]. g along +Z_P.
std::vector<StrapdownPoint> IntegrateStrapdown(const std::vector<ImuReading>& readings,
                                               std::size_t first, const StrapdownPoint& start,
                                               const Eigen::Vector3d& gyro_bias_rad_s,
                                               const Eigen::Vector3d& accel_bias_m_s2,
                                               double g_m_s2);

/// The strapdown from the rail over `samples` (all the flight's rows, fitted window or
/// not; position fixes aid it), the rail's foot at the rest fixes' mean position
/// (per axis; 0 without one). Empty points without IMU readings.
StrapdownResult StrapdownFromRail(const std::vector<FlightSample>& samples, double g_m_s2,
                                  const StrapdownOptions& options);

}  // namespace aerofit::estimation

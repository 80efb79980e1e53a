// Flight measurements of one flight, as the estimator sees them: SI units, radians,
// every present value with its sigma. Filled by the app from data/ (the flight-data
// CSV, docs/flight-data.md). Channels are sampled at their own rates: a row holds
// the channels measured at its time, the others absent.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dynamics/vehicle_model.hpp"

namespace aerofit::estimation {

/// Measured channels of a flight. Planet frame: X_P, Y_P, Z_P (Z down) of the CM,
/// altitude h = -Z_P, planet-frame velocity; Euler angles of eq (23); body rates
/// (gyros); body-axis specific force at the CM (accelerometer: aerodynamic force /
/// mass, gravity excluded); air data: airspeed, alpha, beta.
enum class FlightChannel {
  kX = 0,
  kY,
  kZ,
  kAltitude,
  kVx,
  kVy,
  kVz,
  kPhi,
  kTheta,
  kPsi,
  kP,
  kQ,
  kR,
  kAx,
  kAy,
  kAz,
  kAirspeed,
  kAlpha,
  kBeta,
};
inline constexpr int kFlightChannels = 19;
/// Names in SI, as in residual files (the CSV may use deg, deg_s).
inline constexpr const char* kFlightChannelNames[kFlightChannels] = {
    "x_m",     "y_m",       "z_m",          "h_m",       "vx_m_s",  "vy_m_s",  "vz_m_s",
    "phi_rad", "theta_rad", "psi_rad",      "p_rad_s",   "q_rad_s", "r_rad_s", "ax_m_s2",
    "ay_m_s2", "az_m_s2",   "airspeed_m_s", "alpha_rad", "beta_rad"};
inline constexpr int Index(FlightChannel c) { return static_cast<int>(c); }

struct FlightSample {
  int line = 0;  // line in its file, for reports
  double t_s = 0.0;
  std::array<double, kFlightChannels> value{};
  std::array<bool, kFlightChannels> present{};
  std::array<double, kFlightChannels> sigma{};  // SI; > 0 where present
};

/// One flight: its model (vehicle, environment, starting database) and its samples,
/// in strictly increasing time.
struct FlightMeasurements {
  std::string id;
  std::string file;  // the data file, for reports
  dynamics::VehicleModel<double> model;
  std::vector<FlightSample> samples;
};

}  // namespace aerofit::estimation

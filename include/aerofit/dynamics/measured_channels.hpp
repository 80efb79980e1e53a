// What an instrument measures of a flight, one definition for the readers (data/)
// and the estimators (estimation/): the channels of a ballistic-range station and
// of flight data, in SI units and radians, in the order of every array indexed by
// them (docs/range-data.md, docs/flight-data.md).
#pragma once

#include <array>

namespace aerofit::dynamics {

/// A range station: planet-frame position of the CM (X_P down-range, Y_P right,
/// Z_P down), m; the Euler angles of eq (23), rad.
enum RangeChannel : int { kRangeX = 0, kRangeY, kRangeZ, kRangePhi, kRangeTheta, kRangePsi };
inline constexpr int kRangeChannels = 6;
inline constexpr std::array<const char*, kRangeChannels> kRangeChannelSiNames = {
    "x_m", "y_m", "z_m", "phi_rad", "theta_rad", "psi_rad"};

/// Flight data: planet-frame position (Z down) of the CM, altitude h = -Z_P,
/// planet-frame velocity; Euler angles of eq (23); body rates (gyros); body-axis
/// specific force at the CM (accelerometer: aerodynamic force / mass, gravity
/// excluded); air data: airspeed, alpha and beta (eqs (66)-(67)); the static
/// pressure a static port reads (aerofit/estimation/flight/static_source.hpp); a GNSS fix as the
/// planet-frame position of the antenna (= CM), north-east-down from the case's
/// site (aerofit/data/geodetic.hpp; the file gives lat_deg, lon_deg, gnss_h_m).
enum FlightChannel : int {
  kFlightX = 0,     // x_m, m
  kFlightY,         // y_m, m
  kFlightZ,         // z_m, m
  kFlightAltitude,  // h_m (e.g. radar), m
  kFlightVx,        // vx_m_s, vy_m_s, vz_m_s, m/s
  kFlightVy,
  kFlightVz,
  kFlightPhi,  // phi_rad, theta_rad, psi_rad
  kFlightTheta,
  kFlightPsi,
  kFlightP,  // p_rad_s, q_rad_s, r_rad_s
  kFlightQ,
  kFlightR,
  kFlightAx,  // ax_m_s2, ay_m_s2, az_m_s2
  kFlightAy,
  kFlightAz,
  kFlightAirspeed,  // airspeed_m_s, >= 0
  kFlightAlpha,     // alpha_rad, beta_rad
  kFlightBeta,
  kFlightStaticPressure,  // p_pa (a file may give p_hpa), > 0
  kFlightGnssNorth,       // gnss_n_m, gnss_e_m, gnss_d_m: from lat_deg, lon_deg, gnss_h_m
  kFlightGnssEast,
  kFlightGnssDown,
};
inline constexpr int kFlightChannels = 23;
/// Names in SI, as in residual files (a flight-data CSV may use deg, deg_s).
inline constexpr std::array<const char*, kFlightChannels> kFlightChannelSiNames = {
    "x_m",      "y_m",     "z_m",       "h_m",      "vx_m_s",       "vy_m_s",
    "vz_m_s",   "phi_rad", "theta_rad", "psi_rad",  "p_rad_s",      "q_rad_s",
    "r_rad_s",  "ax_m_s2", "ay_m_s2",   "az_m_s2",  "airspeed_m_s", "alpha_rad",
    "beta_rad", "p_pa",    "gnss_n_m",  "gnss_e_m", "gnss_d_m"};

}  // namespace aerofit::dynamics

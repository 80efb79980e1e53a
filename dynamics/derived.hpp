// Derived flight quantities for output: wind angles, Mach, dynamic pressure, flight
// path angle, Euler angles, altitude (lecture eqs 28-31, 64-73, 88).
#pragma once

#include <limits>

#include "dynamics/aerodynamics.hpp"
#include "dynamics/equations_of_motion.hpp"

namespace aerofit::dynamics {

template <typename T>
struct FlightQuantities {
  T altitude_m;
  T airspeed_m_s;
  T mach;
  T dynamic_pressure_pa;
  T density_kg_m3;
  T speed_of_sound_m_s;
  T alpha_rad, beta_rad, alpha_total_rad, phi_alpha_total_rad;
  T alpha_dot_rad_s, beta_dot_rad_s;
  T flight_path_angle_rad;  // eq (88), positive above the horizon
  EulerAngles<T> euler;
  Vec3<T> velocity_planet_m_s;    // over the ground
  Vec3<T> wind_planet_m_s;        // W_P(h): the air's velocity over the ground
  Vec3<T> air_velocity_body_m_s;  // v - T_BP^T W_P, body axes
  Vec3<T> force_aero_body_n;
  Vec3<T> moment_aero_body_n_m;
  Vec3<T> force_thrust_body_n;  // a motor's (zero without one)
  T mass_kg;                    // the body's now (the burnout mass plus the propellant left)
  StaticCoefficients<T> coefficients;
};

template <typename T>
FlightQuantities<T> ComputeFlightQuantities(
    const VehicleModel<T>& model, const QuaternionState<T>& x,
    double t_s = std::numeric_limits<double>::quiet_NaN()) {  // t_s: with a motor
  RhsWorkspace<T> ws;
  QuaternionState<T> xdot;
  EvaluateRhsAt<T, kQuaternionStateSize>(model, t_s, x, &xdot, &ws);
  FlightQuantities<T> f;
  f.altitude_m = -x[kPositionIndex + 2];
  f.airspeed_m_s = ws.flow.angles.airspeed_m_s;
  f.mach = ws.flow.mach;
  f.dynamic_pressure_pa = ws.flow.dynamic_pressure_pa;
  f.density_kg_m3 = ws.flow.density_kg_m3;
  f.speed_of_sound_m_s = ws.flow.speed_of_sound_m_s;
  f.alpha_rad = ws.flow.angles.alpha_rad;
  f.beta_rad = ws.flow.angles.beta_rad;
  f.alpha_total_rad = ws.flow.angles.alpha_total_rad;
  f.phi_alpha_total_rad = ws.flow.angles.phi_alpha_total_rad;
  f.alpha_dot_rad_s = ws.angle_rates.alpha_dot_rad_s;
  f.beta_dot_rad_s = ws.angle_rates.beta_dot_rad_s;
  f.velocity_planet_m_s = xdot.template segment<3>(kPositionIndex);
  f.wind_planet_m_s = ws.wind_planet_m_s;
  f.air_velocity_body_m_s = ws.air_velocity_body_m_s;
  f.flight_path_angle_rad = FlightPathAngle<T>(f.velocity_planet_m_s);
  f.euler = EulerFromBodyToPlanet<T>(ws.t_bp);
  f.force_aero_body_n = ws.force_aero_body_n;
  f.moment_aero_body_n_m = ws.moment_aero_body_n_m;
  f.force_thrust_body_n = ws.force_thrust_body_n;
  f.mass_kg = ws.mass_kg;
  f.coefficients = ws.coefficients;
  return f;
}

}  // namespace aerofit::dynamics

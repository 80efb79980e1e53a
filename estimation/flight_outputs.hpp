// What each flight channel (estimation/flight_measurements.hpp) reads for a given
// 13-state, in the scalar of the state: the measurement model of a reconstruction,
// before sensor biases (added by the caller).
#pragma once

#include <array>

#include "dynamics/equations_of_motion.hpp"
#include "dynamics/rotation.hpp"
#include "estimation/flight_measurements.hpp"

namespace aerofit::estimation {

/// Which channels a caller needs, so that the right-hand side is evaluated only
/// when an accelerometer channel is among them.
inline bool NeedsSpecificForce(const std::array<bool, kFlightChannels>& wanted) {
  return wanted[Index(FlightChannel::kAx)] || wanted[Index(FlightChannel::kAy)] ||
         wanted[Index(FlightChannel::kAz)];
}

/// Fills out[c] for every wanted channel c (others untouched).
///  - x, y, z: planet-frame position of the CM; h = -Z_P.
///  - vx, vy, vz: T_BP (u, v, w), eq (22).
///  - phi, theta, psi: Euler angles of T_BP, eqs (29)-(31).
///  - p, q, r: body rates (ideal gyros).
///  - ax, ay, az: specific force at the CM in body axes, F_aero / m (eqs 40-43,
///    58-60): what an ideal accelerometer at the CM reads (gravity is not sensed).
///  - airspeed, alpha, beta: eqs (64), (66), (67) (no wind: air speed = ground speed).
template <typename T>
void PredictFlightChannels(const dynamics::VehicleModel<T>& model,
                           const dynamics::QuaternionState<T>& x,
                           const std::array<bool, kFlightChannels>& wanted,
                           std::array<T, kFlightChannels>* out) {
  auto want = [&](FlightChannel c) { return wanted[Index(c)]; };
  auto set = [&](FlightChannel c, const T& v) { (*out)[Index(c)] = v; };
  for (int i = 0; i < 3; ++i)
    if (wanted[i]) (*out)[i] = x[i];
  if (want(FlightChannel::kAltitude)) set(FlightChannel::kAltitude, -x[2]);
  const dynamics::Mat3<T> t_bp = dynamics::BodyToPlanet<T, dynamics::kQuaternionStateSize>(x);
  const dynamics::Vec3<T> v_body = x.template segment<3>(dynamics::kVelocityIndex);
  if (want(FlightChannel::kVx) || want(FlightChannel::kVy) || want(FlightChannel::kVz)) {
    const dynamics::Vec3<T> v_planet = t_bp * v_body;
    set(FlightChannel::kVx, v_planet[0]);
    set(FlightChannel::kVy, v_planet[1]);
    set(FlightChannel::kVz, v_planet[2]);
  }
  if (want(FlightChannel::kPhi) || want(FlightChannel::kTheta) || want(FlightChannel::kPsi)) {
    const auto e = dynamics::EulerFromBodyToPlanet<T>(t_bp);
    set(FlightChannel::kPhi, e.phi_rad);
    set(FlightChannel::kTheta, e.theta_rad);
    set(FlightChannel::kPsi, e.psi_rad);
  }
  set(FlightChannel::kP, x[dynamics::kRateIndex]);
  set(FlightChannel::kQ, x[dynamics::kRateIndex + 1]);
  set(FlightChannel::kR, x[dynamics::kRateIndex + 2]);
  if (NeedsSpecificForce(wanted)) {
    dynamics::QuaternionState<T> xdot;
    dynamics::RhsWorkspace<T> ws;
    dynamics::EvaluateRhs<T, dynamics::kQuaternionStateSize>(model, x, &xdot, &ws);
    const double inv_mass = 1.0 / model.body.properties.mass_kg;
    set(FlightChannel::kAx, ws.force_aero_body_n[0] * inv_mass);
    set(FlightChannel::kAy, ws.force_aero_body_n[1] * inv_mass);
    set(FlightChannel::kAz, ws.force_aero_body_n[2] * inv_mass);
  }
  if (want(FlightChannel::kAirspeed) || want(FlightChannel::kAlpha) || want(FlightChannel::kBeta)) {
    const auto a = dynamics::ComputeWindAngles<T>(v_body, false);
    set(FlightChannel::kAirspeed, a.airspeed_m_s);
    set(FlightChannel::kAlpha, a.alpha_rad);
    set(FlightChannel::kBeta, a.beta_rad);
  }
}

/// Channels whose residual is an angle difference, wrapped to (-pi, pi].
inline bool IsAngleChannel(int c) {
  return c == Index(FlightChannel::kPhi) || c == Index(FlightChannel::kTheta) ||
         c == Index(FlightChannel::kPsi) || c == Index(FlightChannel::kAlpha) ||
         c == Index(FlightChannel::kBeta);
}

}  // namespace aerofit::estimation

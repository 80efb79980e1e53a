// What each flight channel (aerofit/estimation/flight/flight_measurements.hpp) reads for a given
// 13-state, in the scalar of the state: the measurement model of a reconstruction,
// before sensor biases (added by the caller).
#pragma once

#include <array>
#include <limits>

#include "aerofit/dynamics/rotation.hpp"
#include "aerofit/estimation/flight/flight_measurements.hpp"
#include "dynamics/equations_of_motion.hpp"
#include "dynamics/wind_angles.hpp"

namespace aerofit::estimation {

/// Which channels a caller needs, so that the right-hand side is evaluated only
/// when an accelerometer channel is among them.
inline bool NeedsSpecificForce(const std::array<bool, kFlightChannels>& wanted) {
  return wanted[kFlightAx] || wanted[kFlightAy] || wanted[kFlightAz];
}

/// Fills out[c] for every wanted channel c (others untouched).
///  - x, y, z: planet-frame position of the CM; h = -Z_P.
///  - vx, vy, vz: T_BP (u, v, w), eq (22).
///  - phi, theta, psi: Euler angles of T_BP, eqs (29)-(31).
///  - p, q, r: body rates (ideal gyros).
///  - ax, ay, az: specific force at the CM in body axes, F_aero / m (eqs 40-43,
///    58-60), with a motor (F_aero + F_thrust) / m(t): what an ideal accelerometer at
///    the CM reads (gravity is not sensed).
/// t_s, the sample's time, is needed by a model with a motor only.
///  - airspeed, alpha, beta: eqs (64), (66), (67) of the air-relative velocity.
template <typename T>
void PredictFlightChannels(const dynamics::VehicleModel<T>& model,
                           const dynamics::QuaternionState<T>& x,
                           const std::array<bool, kFlightChannels>& wanted,
                           std::array<T, kFlightChannels>* out,
                           double t_s = std::numeric_limits<double>::quiet_NaN()) {
  auto want = [&](FlightChannel c) { return wanted[c]; };
  auto set = [&](FlightChannel c, const T& v) { (*out)[c] = v; };
  for (int i = 0; i < 3; ++i)
    if (wanted[i]) (*out)[i] = x[i];
  if (want(kFlightAltitude)) set(kFlightAltitude, -x[2]);
  const dynamics::Mat3<T> t_bp = dynamics::BodyToPlanet<T, dynamics::kQuaternionStateSize>(x);
  const dynamics::Vec3<T> v_body = x.template segment<3>(dynamics::kVelocityIndex);
  if (want(kFlightVx) || want(kFlightVy) || want(kFlightVz)) {
    const dynamics::Vec3<T> v_planet = t_bp * v_body;
    set(kFlightVx, v_planet[0]);
    set(kFlightVy, v_planet[1]);
    set(kFlightVz, v_planet[2]);
  }
  if (want(kFlightPhi) || want(kFlightTheta) || want(kFlightPsi)) {
    const auto e = dynamics::EulerFromBodyToPlanet<T>(t_bp);
    set(kFlightPhi, e.phi_rad);
    set(kFlightTheta, e.theta_rad);
    set(kFlightPsi, e.psi_rad);
  }
  set(kFlightP, x[dynamics::kRateIndex]);
  set(kFlightQ, x[dynamics::kRateIndex + 1]);
  set(kFlightR, x[dynamics::kRateIndex + 2]);
  if (NeedsSpecificForce(wanted)) {
    dynamics::QuaternionState<T> xdot;
    dynamics::RhsWorkspace<T> ws;
    dynamics::EvaluateRhsAt<T, dynamics::kQuaternionStateSize>(model, t_s, x, &xdot, &ws);
    if (!model.motor) {
      const double inv_mass = 1.0 / model.body.properties.mass_kg;
      set(kFlightAx, ws.force_aero_body_n[0] * inv_mass);
      set(kFlightAy, ws.force_aero_body_n[1] * inv_mass);
      set(kFlightAz, ws.force_aero_body_n[2] * inv_mass);
    } else {
      const dynamics::Vec3<T> f = ws.SpecificForceBody();
      set(kFlightAx, f[0]);
      set(kFlightAy, f[1]);
      set(kFlightAz, f[2]);
    }
  }
  if (want(kFlightAirspeed) || want(kFlightAlpha) || want(kFlightBeta)) {
    const auto a = dynamics::ComputeWindAngles<T>(
        dynamics::AirVelocityBody<T, dynamics::kQuaternionStateSize>(model, x), false);
    set(kFlightAirspeed, a.airspeed_m_s);
    set(kFlightAlpha, a.alpha_rad);
    set(kFlightBeta, a.beta_rad);
  }
}

/// Channels whose residual is an angle difference, wrapped to (-pi, pi].
inline bool IsAngleChannel(int c) {
  return c == kFlightPhi || c == kFlightTheta || c == kFlightPsi || c == kFlightAlpha ||
         c == kFlightBeta;
}

}  // namespace aerofit::estimation

// The 6-DOF equations of motion (lecture eqs 1-28, 40-91) in the three forms of the
// lecture's "Numerical Integration" section:
//
//  - exact explicit (Case 2, the default): forces depend on the state only, so
//    u', v', w' come first (eqs 6-8 as corrected), then alpha_dot and beta_dot
//    (eqs 74-75), then the moments (eqs 61-63) and p', q', r' (eq 89).
//  - implicit residual F(x', x, t) = x' - f(x, alpha_dot(x', x), beta_dot(x', x)),
//    for a DAE solver (IDAS, as MATLAB's ode15i).
//  - pseudo-explicit: alpha_dot and beta_dot supplied from outside (by finite
//    differences of past states), an approximation the lecture warns about.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "aerofit/dynamics/state.hpp"
#include "aerofit/dynamics/vehicle_model.hpp"
#include "dynamics/aerodynamics.hpp"
#include "dynamics/wind_angles.hpp"

namespace aerofit::dynamics {

/// Per-evaluation results (Pinocchio's "Data"): everything the right-hand side
/// computes on the way, kept for output of derived quantities.
template <typename T>
struct RhsWorkspace {
  Mat3<T> t_bp;
  FlowState<T> flow;                          // of the air-relative velocity
  Vec3<T> wind_planet_m_s = Vec3<T>::Zero();  // W_P(h), north, east, down
  Vec3<T> air_velocity_body_m_s;              // v - T_BP^T W_P, body axes
  StaticCoefficients<T> coefficients;
  Vec3<T> force_aero_body_n;
  Vec3<T> force_gravity_body_n;
  Vec3<T> moment_aero_body_n_m;
  /// A motor's thrust and its moment about the centre of mass (zero without one),
  /// and the body's mass and centre of mass (from O) at this instant.
  /// (Set by every evaluation that keeps its workspace; not zero-filled here, as the
  /// other members are not: a workspace is made per reading.)
  Vec3<T> force_thrust_body_n;
  Vec3<T> moment_thrust_body_n_m;
  T mass_kg;
  Eigen::Vector3d r_cm_m = Eigen::Vector3d::Zero();
  /// The non-gravitational force over the mass (what an accelerometer at the centre
  /// of mass reads, body axes, m/s^2).
  Vec3<T> SpecificForceBody() const { return (force_aero_body_n + force_thrust_body_n) / mass_kg; }
  WindAngleRates<T> angle_rates;
  bool euler_singular = false;
};

/// Where alpha_dot and beta_dot in the moment come from.
enum class AngleRateSource {
  kExact,     // eqs (74)-(75) from this evaluation's u', v', w' (Case 2)
  kFromXdot,  // eqs (74)-(75) from a given x' (implicit residual)
  kGiven,     // supplied values (pseudo-explicit)
};

/// The air-relative velocity in body axes, v - T_BP^T W_P(h) (docs/model.md,
/// "Wind"): what the aerodynamics, the air data and the wind angles see.
template <typename T, int N>
Vec3<T> AirVelocityBody(const VehicleModel<T>& model, const Eigen::Matrix<T, N, 1>& x) {
  const Vec3<T> v_body = x.template segment<3>(kVelocityIndex);
  if (model.wind.IsZero()) return v_body;
  const Mat3<T> t_bp = BodyToPlanet<T, N>(x);
  return v_body -
         t_bp.transpose() * model.wind.Evaluate(-x[kPositionIndex + 2]).velocity_planet_m_s;
}

/// Below this |cos theta| the Euler-angle kinematics (eqs 19, 21) are singular and
/// the Euler form refuses to evaluate.
inline constexpr double kEulerSingularCosTheta = 1e-8;

/// The right-hand side dx/dt = f(x), or a variant (see AngleRateSource).
///
/// \param[in] model  the vehicle in its environment
/// \param[in] x      state (dim 13 quaternion form, or 12 Euler form), see state.hpp
/// \param[out] xdot  dx/dt (same dim)
/// \param[out] ws    intermediate results (may be null)
/// \param[in] source, xdot_given, alpha_dot_given, beta_dot_given  see AngleRateSource
/// \return false only where the Euler form is singular (|cos theta| < 1e-8).
/// \param[in] t_s    the time (s, the flight's clock): only a motor's thrust and
///                   mass depend on it (VehicleModel::motor); NaN for a model without one.
template <typename T, int N>
bool EvaluateRhsAt(const VehicleModel<T>& model, double t_s, const Eigen::Matrix<T, N, 1>& x,
                   Eigen::Matrix<T, N, 1>* xdot, RhsWorkspace<T>* ws_out = nullptr,
                   AngleRateSource source = AngleRateSource::kExact,
                   const Eigen::Matrix<T, N, 1>* xdot_given = nullptr,
                   const T& alpha_dot_given = T(0), const T& beta_dot_given = T(0)) {
  // Everything is computed in locals and copied into the workspace only when the
  // caller asks for it: written through a reference, the intermediate vectors went
  // to memory and came back by store-to-load forwarding on the critical path of
  // every Runge-Kutta stage.
  const Vec3<T> v_body = x.template segment<3>(kVelocityIndex);
  const Vec3<T> omega = x.template segment<3>(kRateIndex);
  const T& p = omega[0];
  const T& q = omega[1];
  const T& r = omega[2];

  const Mat3<T> t_bp = BodyToPlanet<T, N>(x);
  const T altitude_m = -x[kPositionIndex + 2];  // h = -Z_P
  AtmosphereSample<T> air = model.atmosphere.Evaluate(altitude_m);
  if (model.scale_density) air.density_kg_m3 *= model.density_scale;
  // The aerodynamics see the air-relative velocity v_air = v - T_BP^T W_P(h)
  // (docs/model.md, "Wind"); without wind it is v itself, with no arithmetic.
  // The wind's values exist only with a wind: default-constructed, their nine Jets
  // would be zero-filled (every lane) on every evaluation of a windless flight.
  const bool windy = !model.wind.IsZero();
  std::optional<WindSample<T>> wind;
  std::optional<Vec3<T>> wind_body;
  Vec3<T> v_air = v_body;
  if (windy) {
    wind.emplace(model.wind.Evaluate(altitude_m));
    wind_body.emplace(t_bp.transpose() * wind->velocity_planet_m_s);
    v_air = v_body - *wind_body;
  }
  // phi_alphaT itself is not needed here (only its cosine and sine): skipped for speed.
  const FlowState<T> flow =
      MakeFlowState(v_air, air.density_kg_m3, air.speed_of_sound_m_s, ws_out != nullptr);

  // The motor (aerofit/dynamics/motor.hpp): thrust s T(t - t_ign) along its line, and the
  // body with the propellant left, its centre of mass and inertia at this instant.
  // The aerodynamic moments are about that centre (eqs 85-87 at its r_CM).
  // Its values exist only with a motor, as the wind's: zero-filled Jets on every
  // evaluation cost a coasting body 2-4 % of the default range fit.
  std::optional<MassNow> now;
  std::optional<Vec3<T>> force_thrust_body_n, moment_thrust_body_n_m;
  std::optional<T> mass_now_kg;
  if (model.motor) {
    if (!std::isfinite(t_s))
      throw std::logic_error("EvaluateRhsAt: a model with a motor needs the time");
    const Motor& motor = *model.motor;
    const T tau = t_s - model.ignition_s;
    T thrust, burned;
    motor.At(tau, &thrust, &burned);
    // One look-up of the table per evaluation: its values feed the mass properties.
    now.emplace(MassAt(motor, model.body.properties.mass_kg, model.r_cm_m, model.body.inertia,
                       ScalarPart(tau), ScalarPart(burned)));
    mass_now_kg.emplace(model.body.properties.mass_kg + motor.propellant_mass_kg * (1.0 - burned));
    force_thrust_body_n.emplace((model.thrust_scale * thrust) *
                                motor.ThrustDirectionBody().cast<T>());
    moment_thrust_body_n_m.emplace(Vec3<T>::Zero());
    if (std::isfinite(motor.nozzle_x_m)) {
      const Eigen::Vector3d arm = Eigen::Vector3d(motor.nozzle_x_m, 0, 0) - now->r_cm_m;
      *moment_thrust_body_n_m = arm.cast<T>().cross(*force_thrust_body_n);
      // Jet damping: the exhaust leaves with the nozzle's transverse velocity
      // omega x l_e and carries its angular momentum away, -m' l_e^2 (0, q, r)
      // (the propulsive damping C2R = m' (L_ne - L_cg)^2 of model-rocket stability
      // analyses). Its roll part needs the nozzle's radius: left out.
      const double c2r = motor.BurnRateAt(ScalarPart(tau), ScalarPart(thrust)) * arm.squaredNorm();
      (*moment_thrust_body_n_m)[1] -= c2r * q;
      (*moment_thrust_body_n_m)[2] -= c2r * r;
    }
  }
  const StaticCoefficients<T> coefficients =
      ComputeStaticCoefficients(model.aero, flow, now ? now->r_cm_m : model.r_cm_m);

  // Forces and translational dynamics. eqs (40)-(43), (6)-(8)
  const Vec3<T> force_aero_body_n = AeroForceBody(model.aero, flow, coefficients, v_air, p);
  const double mass = now ? now->mass_kg : model.body.properties.mass_kg;
  const Vec3<T> force_gravity_body_n = model.gravity.template ForceBody<T>(mass, t_bp);
  Vec3<T> dv;
  if (!now) {
    const Vec3<T> force = force_aero_body_n + force_gravity_body_n;
    // Constants stay double (a double times a Jet is far cheaper than Jet times Jet).
    const double inv_mass = 1.0 / mass;
    dv[0] = r * v_body[1] - q * v_body[2] + force[0] * inv_mass;   // eq (6), corrected
    dv[1] = -r * v_body[0] + p * v_body[2] + force[1] * inv_mass;  // eq (7)
    dv[2] = -p * v_body[1] + q * v_body[0] + force[2] * inv_mass;  // eq (8)
  } else {
    // The burning body: the forces over its mass now (a fitted ignition's derivative
    // through the mass kept), gravity per unit mass. The centre's own motion in the
    // body and the jet's damping are left out (docs/model.md, "The motor").
    const Vec3<T> g_body = model.gravity.template ForceBody<T>(1.0, t_bp);
    const Vec3<T> a = (force_aero_body_n + *force_thrust_body_n) / *mass_now_kg + g_body;
    dv[0] = r * v_body[1] - q * v_body[2] + a[0];   // eq (6), corrected
    dv[1] = -r * v_body[0] + p * v_body[2] + a[1];  // eq (7)
    dv[2] = -p * v_body[1] + q * v_body[0] + a[2];  // eq (8)
  }

  // alpha_dot, beta_dot. eqs (74)-(77), of the air-relative velocity, whose rate is
  //   d(v_air)/dt = v' - d(T_BP^T W_P)/dt = v' + omega x W_B - T_BP^T (dW_P/dh) h'
  // (the body axes turn under the wind, and the shear changes it along the path).
  // alpha_T' and phi_alphaT' only when the caller keeps the workspace (output).
  const bool all_rates = ws_out != nullptr;
  auto air_rate = [&](const Vec3<T>& dv_ground) -> Vec3<T> {
    if (!windy) return dv_ground;
    const T h_dot = -t_bp.row(2).dot(v_body);  // h' = -Z_P', eq (22)
    return dv_ground + omega.cross(*wind_body) -
           t_bp.transpose() * (wind->shear_planet_per_s * h_dot);
  };
  WindAngleRates<T> angle_rates;
  if (source == AngleRateSource::kExact) {
    angle_rates = ComputeWindAngleRates(flow.angles, v_air, air_rate(dv), all_rates);
  } else if (source == AngleRateSource::kFromXdot) {
    angle_rates = ComputeWindAngleRates<T>(
        flow.angles, v_air, air_rate(xdot_given->template segment<3>(kVelocityIndex)), all_rates);
  } else {
    angle_rates = {alpha_dot_given, beta_dot_given, T(0), T(0)};
  }

  // Moments and rotational dynamics. eqs (44)-(47), (54)-(57), (61)-(63), (89)-(91)
  const Vec3<T> moment_aero_body_n_m =
      AeroMomentBody(model.aero, flow, coefficients, omega, angle_rates.alpha_dot_rad_s,
                     angle_rates.beta_dot_rad_s, v_air);
  Eigen::Matrix<T, 6, 1> quad;
  quad << p * p, q * q, r * r, p * q, p * r, q * r;
  // eq (89) with [A] and [B] of this instant: the rigid body's equation at each
  // moment of the burn (the rate of [A] and the jet's angular momentum left out).
  const Vec3<T> domega =
      now ? Vec3<T>(now->inertia_inverse *
                    (moment_aero_body_n_m + *moment_thrust_body_n_m - now->gyroscopic * quad))
          : Vec3<T>(model.body.inertia_inverse *
                    (moment_aero_body_n_m - model.body.gyroscopic * quad));

  if (ws_out) {
    ws_out->t_bp = t_bp;
    ws_out->flow = flow;
    if (windy) ws_out->wind_planet_m_s = wind->velocity_planet_m_s;
    ws_out->air_velocity_body_m_s = v_air;
    ws_out->coefficients = coefficients;
    ws_out->force_aero_body_n = force_aero_body_n;
    ws_out->force_gravity_body_n = force_gravity_body_n;
    ws_out->force_thrust_body_n = force_thrust_body_n ? *force_thrust_body_n : Vec3<T>::Zero();
    ws_out->moment_thrust_body_n_m =
        moment_thrust_body_n_m ? *moment_thrust_body_n_m : Vec3<T>::Zero();
    ws_out->mass_kg = mass_now_kg ? *mass_now_kg : T(model.body.properties.mass_kg);
    ws_out->r_cm_m = now ? now->r_cm_m : model.r_cm_m;
    ws_out->moment_aero_body_n_m = moment_aero_body_n_m;
    ws_out->angle_rates = angle_rates;
    ws_out->euler_singular = false;
  }

  // Kinematics. eq (22) and eqs (24)-(27) or (19)-(21)
  xdot->template segment<3>(kPositionIndex) = t_bp * v_body;
  xdot->template segment<3>(kVelocityIndex) = dv;
  xdot->template segment<3>(kRateIndex) = domega;
  if constexpr (N == kQuaternionStateSize) {
    xdot->template segment<4>(kAttitudeIndex) =
        QuaternionRate<T>(x.template segment<4>(kAttitudeIndex), p, q, r);
  } else {
    const T& theta = x[kAttitudeIndex + 1];
    const T& phi = x[kAttitudeIndex + 2];
    const T cth = cos(theta);
    const bool singular = abs(ScalarPart(cth)) < kEulerSingularCosTheta;
    if (ws_out) ws_out->euler_singular = singular;
    if (singular) return false;
    const T sph = sin(phi), cph = cos(phi);
    const T qr = q * sph + r * cph;
    (*xdot)[kAttitudeIndex] = qr / cth;                       // eq (19)
    (*xdot)[kAttitudeIndex + 1] = q * cph - r * sph;          // eq (20)
    (*xdot)[kAttitudeIndex + 2] = p + qr * sin(theta) / cth;  // eq (21)
  }
  return true;
}

/// EvaluateRhsAt for a model without a motor (autonomous: no time).
template <typename T, int N>
bool EvaluateRhs(const VehicleModel<T>& model, const Eigen::Matrix<T, N, 1>& x,
                 Eigen::Matrix<T, N, 1>* xdot, RhsWorkspace<T>* ws_out = nullptr,
                 AngleRateSource source = AngleRateSource::kExact,
                 const Eigen::Matrix<T, N, 1>* xdot_given = nullptr,
                 const T& alpha_dot_given = T(0), const T& beta_dot_given = T(0)) {
  return EvaluateRhsAt<T, N>(model, std::numeric_limits<double>::quiet_NaN(), x, xdot, ws_out,
                             source, xdot_given, alpha_dot_given, beta_dot_given);
}

/// Implicit residual F(x', x) = x' - f(x; alpha_dot(x', x), beta_dot(x', x)).
/// Zero exactly where x' solves the explicit Case 2 equations.
template <typename T, int N>
bool ImplicitResidual(const VehicleModel<T>& model, const Eigen::Matrix<T, N, 1>& x,
                      const Eigen::Matrix<T, N, 1>& xdot, Eigen::Matrix<T, N, 1>* residual,
                      double t_s = std::numeric_limits<double>::quiet_NaN()) {
  Eigen::Matrix<T, N, 1> f;
  if (!EvaluateRhsAt<T, N>(model, t_s, x, &f, nullptr, AngleRateSource::kFromXdot, &xdot))
    return false;
  *residual = xdot - f;
  return true;
}

}  // namespace aerofit::dynamics

// The 6-DOF equations integrated in a non-rolling frame (docs/model.md, "The
// non-rolling frame").
//
// In the body axes the transverse components of a spinning body's velocity and
// rates (v, w, q, r) turn with the body at its spin p: an adaptive integrator then
// follows the roll (14 steps per revolution for a .50 calibre shell at 14,000
// rad/s), not the yaw, which is 10-20 times slower. The non-rolling frame N shares
// the body's x axis but does not roll: its angular velocity is (0, q_N, r_N), the
// body's (p, q_N, r_N) less the spin. The body turns relative to N by the roll
// angle phi_r about x, phi_r' = p. For a body whose inertia and aerodynamics do not
// depend on the roll angle (a shell, a body of revolution) every component of the
// state in N then varies at the yaw's frequencies only.
//
// The formulation is exact for any body: the right-hand side is the body-axis one
// (EvaluateRhsAt, eqs 6-8, 89) evaluated at the body state that N and phi_r imply,
// its derivatives turned into N. For a body that does depend on its roll angle it
// is correct but no faster.
//
// State (dim 14): [0..2] X_P, Y_P, Z_P; [3..5] the CM velocity in N (m/s); [6..8]
// the body rates in N, (p, q_N, r_N) (rad/s); [9..12] the Euler parameters of N to
// the planet frame (scalar-last, as eq 28's); [13] phi_r, the body's roll angle
// from N (rad). N is taken equal to the body axes at the start (phi_r = 0).
#pragma once

#include <vector>

#include "aerofit/dynamics/rotation.hpp"
#include "aerofit/dynamics/state.hpp"
#include "dynamics/propagate.hpp"

namespace aerofit::dynamics {

template <typename T>
using NonRollingState = Eigen::Matrix<T, kNonRollingStateSize, 1>;

inline constexpr int kNonRollingRollIndex = 13;

/// The non-rolling state of a body-axis state at the instant N is set to the body
/// axes (phi_r = 0).
template <typename T>
NonRollingState<T> NonRollingFromBody(const QuaternionState<T>& x) {
  NonRollingState<T> y;
  y.template head<kQuaternionStateSize>() = x;
  y[kNonRollingRollIndex] = T(0);
  return y;
}

namespace detail {

/// c = cos(phi_r), s = sin(phi_r) and the Euler parameters of the body from N's:
/// [T_BP] = [T_NP] C(phi_r), C the rotation by phi_r about x (body components to
/// N's), so in Hamilton's product (eqs 24-27 are q' = q (0, omega) / 2) the body's
/// parameters are eps_N (x) (sin(phi_r/2), 0, 0, cos(phi_r/2)).
template <typename T>
Vec4<T> BodyQuaternionFromNonRolling(const NonRollingState<T>& y, T* c, T* s) {
  const T half = y[kNonRollingRollIndex] * 0.5;
  const T sh = sin(half), ch = cos(half);
  *c = ch * ch - sh * sh;
  *s = 2.0 * sh * ch;
  const T& e1 = y[kAttitudeIndex];
  const T& e2 = y[kAttitudeIndex + 1];
  const T& e3 = y[kAttitudeIndex + 2];
  const T& e4 = y[kAttitudeIndex + 3];
  Vec4<T> eps;
  eps << ch * e1 + sh * e4, ch * e2 + sh * e3, ch * e3 - sh * e2, ch * e4 - sh * e1;
  return eps;
}

/// C^T a (N components to body ones) and C a (body to N).
template <typename T>
Vec3<T> NonRollingToBody(const Vec3<T>& a, const T& c, const T& s) {
  return Vec3<T>(a[0], c * a[1] + s * a[2], -s * a[1] + c * a[2]);
}
template <typename T>
Vec3<T> BodyToNonRolling(const Vec3<T>& a, const T& c, const T& s) {
  return Vec3<T>(a[0], c * a[1] - s * a[2], s * a[1] + c * a[2]);
}

}  // namespace detail

namespace detail {

/// The body-axis state of a non-rolling one, with cos(phi_r) and sin(phi_r).
template <typename T>
QuaternionState<T> BodyState(const NonRollingState<T>& y, T* c, T* s) {
  QuaternionState<T> x;
  x.template segment<4>(kAttitudeIndex) = BodyQuaternionFromNonRolling(y, c, s);
  x.template head<3>() = y.template head<3>();
  x.template segment<3>(kVelocityIndex) =
      NonRollingToBody<T>(y.template segment<3>(kVelocityIndex), *c, *s);
  x.template segment<3>(kRateIndex) =
      NonRollingToBody<T>(y.template segment<3>(kRateIndex), *c, *s);
  return x;
}

}  // namespace detail

/// The body-axis state (quaternion form) of a non-rolling one.
template <typename T>
QuaternionState<T> BodyFromNonRolling(const NonRollingState<T>& y) {
  T c, s;
  return detail::BodyState(y, &c, &s);
}

/// dy/dt in the non-rolling frame from a body-axis right-hand side
/// `BodyRhs: bool(double t, const QuaternionState<T>&, QuaternionState<T>*)`.
/// With v_N = C v_B and C' = p K_x C (K_x a = e_x x a):
///   v_N' = C v_B' + p e_x x v_N,   omega_N' = C omega_B' + p e_x x omega_N,
///   eps_N' = eps_N (x) (0, 0, q_N, r_N) / 2   (eqs 24-27 at N's rate),  phi_r' = p.
template <typename T, typename BodyRhs>
struct NonRollingRhs {
  BodyRhs body;
  bool operator()(double t_s, const NonRollingState<T>& y, NonRollingState<T>* ydot) const {
    T c, s;
    const QuaternionState<T> x = detail::BodyState(y, &c, &s);
    const Vec3<T> v_n = y.template segment<3>(kVelocityIndex);
    const Vec3<T> omega_n = y.template segment<3>(kRateIndex);
    QuaternionState<T> xdot;
    if (!body(t_s, x, &xdot)) return false;
    const T& p = omega_n[0];
    const Vec3<T> dv = detail::BodyToNonRolling<T>(xdot.template segment<3>(kVelocityIndex), c, s);
    const Vec3<T> dw = detail::BodyToNonRolling<T>(xdot.template segment<3>(kRateIndex), c, s);
    ydot->template head<3>() = xdot.template head<3>();  // T_BP v_B = T_NP v_N, eq (22)
    ydot->template segment<3>(kVelocityIndex) =
        Vec3<T>(dv[0], dv[1] - p * v_n[2], dv[2] + p * v_n[1]);
    ydot->template segment<3>(kRateIndex) =
        Vec3<T>(dw[0], dw[1] - p * omega_n[2], dw[2] + p * omega_n[1]);
    ydot->template segment<4>(kAttitudeIndex) =
        QuaternionRate<T>(y.template segment<4>(kAttitudeIndex), T(0), omega_n[1], omega_n[2]);
    (*ydot)[kNonRollingRollIndex] = p;
    return true;
  }
};

/// A trajectory integrated in the non-rolling frame, its samples returned as
/// body-axis states (the quaternion form), so that callers see what Propagate of
/// the body-axis equations gives, to the integration's tolerance.
/// `Stepper` is a stepper class template over (T, N, Rhs), e.g. Dop853.
template <template <typename, int, typename> class Stepper, typename T, typename BodyRhs>
Trajectory<T, kQuaternionStateSize> PropagateNonRolling(const BodyRhs& body,
                                                        const RungeKuttaSettings& settings,
                                                        double t0, const QuaternionState<T>& x0,
                                                        const OutputPlan& plan) {
  using Rhs = NonRollingRhs<T, BodyRhs>;
  Stepper<T, kNonRollingStateSize, Rhs> stepper(Rhs{body}, settings);
  const Trajectory<T, kNonRollingStateSize> in_n =
      Propagate<T, kNonRollingStateSize>(stepper, t0, NonRollingFromBody<T>(x0), plan);
  Trajectory<T, kQuaternionStateSize> out;
  out.status = in_n.status;
  out.t_final_s = in_n.t_final_s;
  out.termination = in_n.termination;
  out.samples.reserve(in_n.samples.size());
  for (const auto& smp : in_n.samples)
    out.samples.push_back({smp.t_s, BodyFromNonRolling<T>(smp.x), smp.kind, smp.index});
  return out;
}

}  // namespace aerofit::dynamics

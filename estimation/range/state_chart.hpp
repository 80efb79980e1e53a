// The chart of a range shot's state block in the multiple fit (a Ceres manifold
// through AutoDiffManifold): 13 ambient numbers, 12 tangent directions, chosen so
// that a roll about the shot's own axis is one direction (docs/estimation.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "aerofit/dynamics/scalar.hpp"
#include "aerofit/dynamics/state.hpp"

namespace aerofit::estimation {

/// The chart of a shot's state block (13 numbers, 12 tangent directions):
///   delta = (dX_P, dY_P, dZ_P, du, dv, dw, dp, dq, dr, a_x, a_y, a_z).
/// The attitude turns by a in the body axes (Ceres' quaternion convention: the
/// increment quaternion is (cos|a|, sin|a| a/|a|), a rotation by 2|a|), and the
/// body components of the velocity and of the rates turn with the axes, so that
/// the velocity and angular velocity stay where they are in space:
///   q' = q (x) dq(a),  v' = R(a)^T (v + dv),  omega' = R(a)^T (omega + domega).
/// A roll about the shot's own axis is then the single direction a_x, and a pitch
/// or yaw of the attitude changes the angles of attack, not the flight path. With
/// the planet-axes chart (EigenQuaternionManifold) and body-axes v, w, q, r, that
/// roll was a near-cancellation of four columns: the column-scaled analysis took it
/// for a null direction (and named v, w and the attitude undetermined), and
/// Levenberg-Marquardt crept along it for hundreds of iterations.
///
/// hold_roll: a_x does nothing (its Jacobian column is zero, so the analysis names
/// the shot's attitude_x undetermined). For a shot that measures no phi: its data
/// define no roll reference, so the roll angle at the first station is a convention
/// (the starting value: phi = 0, as for a level launch) and is held there. Fitted,
/// it drifts to wherever a weak asymmetry of the model puts it (a centre-of-mass
/// offset; a pitch damping of alpha beside a yaw damping of beta): 80 deg off the
/// truth in tests/range_fit_noise_test.cpp, dragging the pitch damping along.
///
/// hold_spin: dp does nothing (a roll-less shot whose spin is given and held as p0,
/// docs/fit-case.md, "spin"). A turn of the axes still carries omega along, so p
/// stays the given spin to second order in the turn.
/// spin_per_m (not 0): p is tied to the speed, p = spin_per_m |v| (a held twist: p/V
/// = 2 pi / twist, whatever V0 the fit finds); dp does nothing either. Holding p
/// itself at the starting state's V0 instead carried that start's speed error into
/// p, and a shell's C_m_alpha is 75 times as sensitive to the spin as that.
struct StateChart {
  bool hold_roll = false;
  bool hold_spin = false;
  double spin_per_m = 0.0;

  template <typename T>
  static Eigen::Quaternion<T> Increment(const T* a) {
    const T n2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
    T w, s;
    if (dynamics::ScalarPart(n2) < 1e-16) {  // series: exact derivatives at a = 0
      w = T(1.0) - n2 / T(2.0);
      s = T(1.0) - n2 / T(6.0);
    } else {
      const T n = sqrt(n2);
      w = cos(n);
      s = sin(n) / n;
    }
    return Eigen::Quaternion<T>(w, s * a[0], s * a[1], s * a[2]);
  }

  template <typename T>
  bool Plus(const T* x, const T* d, T* y) const {
    const int a = dynamics::kAttitudeIndex;
    const T turn[3] = {hold_roll ? T(0.0) : d[9], d[10], d[11]};
    const Eigen::Quaternion<T> dq = Increment(turn);
    const Eigen::Quaternion<T> q = Eigen::Quaternion<T>(x[a + 3], x[a], x[a + 1], x[a + 2]) * dq;
    const Eigen::Matrix<T, 3, 3> rt = dq.toRotationMatrix().transpose();
    for (int i = 0; i < 3; ++i) y[i] = x[i] + d[i];
    const T dp = hold_spin || spin_per_m != 0.0 ? T(0.0) : d[6];
    for (int block = 3; block <= 6; block += 3) {
      const Eigen::Matrix<T, 3, 1> u(x[block] + (block == 6 ? dp : d[block]),
                                     x[block + 1] + d[block + 1], x[block + 2] + d[block + 2]);
      const Eigen::Matrix<T, 3, 1> turned = rt * u;
      for (int i = 0; i < 3; ++i) y[block + i] = turned[i];
    }
    if (spin_per_m != 0.0) y[6] = T(spin_per_m) * sqrt(y[3] * y[3] + y[4] * y[4] + y[5] * y[5]);
    y[a] = q.x();
    y[a + 1] = q.y();
    y[a + 2] = q.z();
    y[a + 3] = q.w();
    return true;
  }

  template <typename T>
  bool Minus(const T* y, const T* x, T* d) const {
    const int a = dynamics::kAttitudeIndex;
    const Eigen::Quaternion<T> qx(x[a + 3], x[a], x[a + 1], x[a + 2]);
    const Eigen::Quaternion<T> qy(y[a + 3], y[a], y[a + 1], y[a + 2]);
    Eigen::Quaternion<T> dq = qx.conjugate() * qy;
    if (dynamics::ScalarPart(dq.w()) < 0.0) dq.coeffs() = -dq.coeffs();
    const T s2 = dq.x() * dq.x() + dq.y() * dq.y() + dq.z() * dq.z();
    T f;  // a = f (dq.x, dq.y, dq.z), |a| = atan2(|vec|, w)
    if (dynamics::ScalarPart(s2) < 1e-16) {
      f = T(1.0) / dq.w();
    } else {
      const T sn = sqrt(s2);
      f = atan2(sn, dq.w()) / sn;
    }
    d[9] = hold_roll ? T(0.0) : f * dq.x();
    d[10] = f * dq.y();
    d[11] = f * dq.z();
    const Eigen::Matrix<T, 3, 3> r = dq.toRotationMatrix();
    for (int i = 0; i < 3; ++i) d[i] = y[i] - x[i];
    for (int block = 3; block <= 6; block += 3) {
      const Eigen::Matrix<T, 3, 1> u(y[block], y[block + 1], y[block + 2]);
      const Eigen::Matrix<T, 3, 1> back = r * u;
      for (int i = 0; i < 3; ++i) d[block + i] = back[i] - x[block + i];
    }
    if (hold_spin || spin_per_m != 0.0) d[6] = T(0.0);
    return true;
  }
};

}  // namespace aerofit::estimation

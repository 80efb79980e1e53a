// State vectors of the 6-DOF model.
//
// Quaternion form (13 states, the integration default):
//   [0..2]  X_P, Y_P, Z_P   position of the CM in the planet frame, m
//   [3..5]  u, v, w         CM velocity in body axes, m/s (eq 1)
//   [6..8]  p, q, r         body rates, rad/s (eq 2)
//   [9..12] e1, e2, e3, e4  Euler parameters, scalar-last (eqs 24-28)
// Euler form (12 states): the same first nine, then
//   [9..11] psi, theta, phi Euler angles, rad (eqs 19-23)
#pragma once

#include <Eigen/Core>

#include "aerofit/dynamics/rotation.hpp"

namespace aerofit::dynamics {

enum class AttitudeForm { kQuaternion, kEuler };

inline constexpr int kQuaternionStateSize = 13;
inline constexpr int kEulerStateSize = 12;
/// The non-rolling frame's state (dynamics/non_rolling.hpp): the quaternion form's
/// 13 in that frame, and the body's roll angle from it.
inline constexpr int kNonRollingStateSize = 14;
inline constexpr int kPositionIndex = 0;
inline constexpr int kVelocityIndex = 3;
inline constexpr int kRateIndex = 6;
inline constexpr int kAttitudeIndex = 9;

template <typename T>
using QuaternionState = Eigen::Matrix<T, kQuaternionStateSize, 1>;
template <typename T>
using EulerState = Eigen::Matrix<T, kEulerStateSize, 1>;

/// Whether a state of size N carries Euler parameters at kAttitudeIndex.
template <int N>
inline constexpr bool kHasQuaternion = N == kQuaternionStateSize || N == kNonRollingStateSize;

template <int N>
inline constexpr AttitudeForm FormOfSize = (N == kQuaternionStateSize) ? AttitudeForm::kQuaternion
                                                                       : AttitudeForm::kEuler;

/// [T_BP] from whichever attitude the state carries.
template <typename T, int N>
Mat3<T> BodyToPlanet(const Eigen::Matrix<T, N, 1>& x) {
  if constexpr (N == kQuaternionStateSize) {
    return BodyToPlanetFromQuaternion<T>(x.template segment<4>(kAttitudeIndex));
  } else {
    return BodyToPlanetFromEuler<T>(x[kAttitudeIndex], x[kAttitudeIndex + 1],
                                    x[kAttitudeIndex + 2]);
  }
}

/// Euler-form state from a quaternion-form one (eqs 28-31).
template <typename T>
EulerState<T> ToEulerState(const QuaternionState<T>& xq) {
  EulerState<T> xe;
  xe.template head<9>() = xq.template head<9>();
  const EulerAngles<T> e = EulerFromBodyToPlanet<T>(BodyToPlanet<T, 13>(xq));
  xe[kAttitudeIndex] = e.psi_rad;
  xe[kAttitudeIndex + 1] = e.theta_rad;
  xe[kAttitudeIndex + 2] = e.phi_rad;
  return xe;
}

/// Quaternion-form state from an Euler-form one (eqs 23, 32-36).
template <typename T>
QuaternionState<T> ToQuaternionState(const EulerState<T>& xe) {
  QuaternionState<T> xq;
  xq.template head<9>() = xe.template head<9>();
  xq.template segment<4>(kAttitudeIndex) = QuaternionFromBodyToPlanet<T>(BodyToPlanet<T, 12>(xe));
  return xq;
}

}  // namespace aerofit::dynamics

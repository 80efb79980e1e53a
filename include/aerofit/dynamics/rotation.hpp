// Attitude: the body-to-planet matrix [T_BP] from Euler angles or Euler parameters,
// and the conversions between them (lecture eqs 23, 28-39).
//
// Euler parameters are stored scalar-last, as in the lecture: eps = (e1, e2, e3, e4)
// with e4 the scalar part.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aerofit/dynamics/scalar.hpp"

namespace aerofit::dynamics {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Vec4 = Eigen::Matrix<T, 4, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

/// Euler angles of the psi (z), theta (y), phi (x) sequence, in radians.
template <typename T>
struct EulerAngles {
  T psi_rad;
  T theta_rad;
  T phi_rad;
};

/// [T_BP], body to planet, from Euler angles. eq (23)
template <typename T>
Mat3<T> BodyToPlanetFromEuler(const T& psi, const T& theta, const T& phi) {
  const T cps = cos(psi), sps = sin(psi);
  const T cth = cos(theta), sth = sin(theta);
  const T cph = cos(phi), sph = sin(phi);
  Mat3<T> t_bp;
  t_bp << cth * cps, sph * sth * cps - cph * sps, cph * sth * cps + sph * sps,  //
      cth * sps, sph * sth * sps + cph * cps, cph * sth * sps - sph * cps,      //
      -sth, sph * cth, cph * cth;
  return t_bp;
}

/// [T_BP], body to planet, from Euler parameters (scalar-last). eq (28)
/// The parameters are used as given; callers keep them normalised (eq 37).
template <typename T>
Mat3<T> BodyToPlanetFromQuaternion(const Vec4<T>& eps) {
  const T& e1 = eps[0];
  const T& e2 = eps[1];
  const T& e3 = eps[2];
  const T& e4 = eps[3];
  Mat3<T> t_bp;
  const T e11 = e1 * e1, e22 = e2 * e2, e33 = e3 * e3, e44 = e4 * e4;
  t_bp << e11 - e22 - e33 + e44, 2.0 * (e1 * e2 - e3 * e4), 2.0 * (e1 * e3 + e2 * e4),  //
      2.0 * (e1 * e2 + e3 * e4), -e11 + e22 - e33 + e44, 2.0 * (e2 * e3 - e1 * e4),     //
      2.0 * (e1 * e3 - e2 * e4), 2.0 * (e2 * e3 + e1 * e4), -e11 - e22 + e33 + e44;
  return t_bp;
}

/// Euler angles from [T_BP]. eqs (29)-(31)
/// theta is clamped to [-pi/2, pi/2] against round-off in T31.
template <typename T>
EulerAngles<T> EulerFromBodyToPlanet(const Mat3<T>& t_bp) {
  T s = -t_bp(2, 0);
  if (ScalarPart(s) > 1.0) s = T(1.0);
  if (ScalarPart(s) < -1.0) s = T(-1.0);
  return {atan2(t_bp(1, 0), t_bp(0, 0)), asin(s), atan2(t_bp(2, 1), t_bp(2, 2))};
}

/// Euler parameters from [T_BP]. eqs (32)-(36), with e4 >= 0.
///
/// Eqs (33)-(36) divide by e4, which vanishes for rotations of pi; there the
/// largest of the four parameters is taken from the diagonal instead (Shepperd's
/// choice), which is the same formula family and exact for every attitude.
template <typename T>
Vec4<T> QuaternionFromBodyToPlanet(const Mat3<T>& t) {
  const T trace = t(0, 0) + t(1, 1) + t(2, 2);  // eq (32)
  Vec4<T> eps;
  const double tr = ScalarPart(trace);
  const double d0 = ScalarPart(t(0, 0)), d1 = ScalarPart(t(1, 1)), d2 = ScalarPart(t(2, 2));
  if (tr >= d0 && tr >= d1 && tr >= d2) {
    const T e4 = sqrt((trace + T(1)) / T(4));  // eq (33)
    eps << (t(2, 1) - t(1, 2)) / (T(4) * e4),  // eq (34)
        (t(0, 2) - t(2, 0)) / (T(4) * e4),     // eq (35)
        (t(1, 0) - t(0, 1)) / (T(4) * e4),     // eq (36)
        e4;
  } else if (d0 >= d1 && d0 >= d2) {
    const T e1 = sqrt((T(1) + T(2) * t(0, 0) - trace) / T(4));
    eps << e1, (t(0, 1) + t(1, 0)) / (T(4) * e1), (t(0, 2) + t(2, 0)) / (T(4) * e1),
        (t(2, 1) - t(1, 2)) / (T(4) * e1);
  } else if (d1 >= d2) {
    const T e2 = sqrt((T(1) + T(2) * t(1, 1) - trace) / T(4));
    eps << (t(0, 1) + t(1, 0)) / (T(4) * e2), e2, (t(1, 2) + t(2, 1)) / (T(4) * e2),
        (t(0, 2) - t(2, 0)) / (T(4) * e2);
  } else {
    const T e3 = sqrt((T(1) + T(2) * t(2, 2) - trace) / T(4));
    eps << (t(0, 2) + t(2, 0)) / (T(4) * e3), (t(1, 2) + t(2, 1)) / (T(4) * e3), e3,
        (t(1, 0) - t(0, 1)) / (T(4) * e3);
  }
  if (ScalarPart(eps[3]) < 0.0) eps = -eps;  // same attitude; keep e4 >= 0
  return eps;
}

/// Renormalised Euler parameters: eps_iR = K eps_i for i = 1..4. eqs (38)-(39)
/// (the lecture prints "for i = 4"; all four are rescaled, see the errata).
template <typename T>
Vec4<T> RenormalisedQuaternion(const Vec4<T>& eps) {
  const T k_eps = T(1) / sqrt(eps.squaredNorm());  // eq (38)
  return eps * k_eps;                              // eq (39)
}

/// Euler-parameter rates from body rates. eqs (24)-(27)
template <typename T>
Vec4<T> QuaternionRate(const Vec4<T>& eps, const T& p, const T& q, const T& r) {
  const T& e1 = eps[0];
  const T& e2 = eps[1];
  const T& e3 = eps[2];
  const T& e4 = eps[3];
  Vec4<T> d;
  d << (e4 * p - e3 * q + e2 * r) * 0.5,  // eq (24)
      (e3 * p + e4 * q - e1 * r) * 0.5,   // eq (25)
      (-e2 * p + e1 * q + e4 * r) * 0.5,  // eq (26)
      (-e1 * p - e2 * q - e3 * r) * 0.5;  // eq (27)
  return d;
}

}  // namespace aerofit::dynamics

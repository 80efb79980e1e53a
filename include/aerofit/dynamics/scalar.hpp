// Scalar helpers shared by every templated routine of the forward model.
//
// Every function in dynamics/ is templated on the scalar T so that double and
// ceres::Jet flow through the same code. Unqualified calls (sqrt, atan2, ...) find
// std:: for double through these using-declarations and the Jet overloads through
// argument-dependent lookup, so dynamics/ never has to include Ceres.
#pragma once

#include <cmath>
#include <type_traits>

#include "aerofit/dynamics/atan_kernel.hpp"

/// For the small pieces of the right-hand side (wind angles, coefficients, forces,
/// moments): inlined whatever the compiler's size heuristics say, so that their
/// results stay in registers instead of going through memory on the critical path
/// of each Runge-Kutta stage (measured in bench/rhs_bench and shot_bench).
#define AEROFIT_ALWAYS_INLINE [[gnu::always_inline]] inline

namespace aerofit::dynamics {

using std::abs;
using std::acos;
using std::asin;
using std::atan;
using std::atan2;
using std::cos;
using std::exp;
using std::log;
using std::pow;
using std::sin;
using std::sqrt;

/// The value part of a scalar: itself for double, the `.a` member of a ceres::Jet.
/// Used for discrete decisions (branches, step-size control) that must not carry
/// derivatives.
inline double ScalarPart(double x) { return x; }
template <typename T>
requires requires(const T& t) { t.a; }
inline double ScalarPart(const T& x) { return ScalarPart(x.a); }

/// atan2(y, x), the same value and derivative, computed as atan(y / x) where x > 0
/// and |y| <= |x| (half the cost of glibc's atan2, which the right-hand side calls
/// three times); atan2 itself elsewhere.
template <typename T>
T Atan2(const T& y, const T& x) {
  const double xs = ScalarPart(x), ys = ScalarPart(y);
  if (xs > 0.0 && std::abs(ys) <= xs) return atan(y / x);
  return atan2(y, x);
}

/// The same for double: the inlined kernel where x > 0 and |y| <= 0.66 x (angles
/// within 33.4 deg of the x axis, where the wind angles of a flight spend their time),
/// glibc's atan2 elsewhere. Within 2 ulp of atan2 (tests/atan_kernel_test.cpp).
/// atan2(y, x) given inv_x = 1 / x, computed beforehand off the critical path: the
/// kernel's argument is then y * inv_x, a multiply where y / x was a division.
template <typename T>
AEROFIT_ALWAYS_INLINE T Atan2WithInverse(const T& y, const T& x, const T& inv_x) {
  if constexpr (std::is_same_v<T, double>) {
    if (x > 0.0 && std::abs(y) <= kAtanKernelMaxArgument * x) [[likely]]
      return y == 0.0 ? y : AtanKernel(y * inv_x);
    return std::atan2(y, x);
  } else {
    return Atan2(y, x);
  }
}

AEROFIT_ALWAYS_INLINE double Atan2(double y, double x) {
  // y = +-0 returns y itself, as atan2 does (the kernel's sum would drop the sign).
  if (x > 0.0 && std::abs(y) <= kAtanKernelMaxArgument * x) return y == 0.0 ? y : AtanKernel(y / x);
  return std::atan2(y, x);
}

}  // namespace aerofit::dynamics

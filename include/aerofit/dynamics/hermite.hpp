// C1 piecewise-cubic Hermite interpolation on non-uniform nodes, templated on the
// node values so that table nodes can be fitted parameters (ceres::Jet).
//
// Why not ceres::CubicInterpolator: it needs uniformly spaced samples held as
// double, while aero tables have non-uniform breakpoints and, in a fit, Jet-valued
// nodes. The slopes here are the three-point (parabolic) estimates, so the curve
// reproduces any quadratic exactly and is continuous with its first derivative.
#pragma once

#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "aerofit/dynamics/scalar.hpp"

namespace aerofit::dynamics {

/// Index i with nodes[i] <= x < nodes[i+1], clamped to [0, n-2]. Needs n >= 2.
inline std::size_t HermiteInterval(const std::vector<double>& nodes, double x) {
  const auto it = std::upper_bound(nodes.begin(), nodes.end(), x);
  std::size_t i = (it == nodes.begin()) ? 0 : static_cast<std::size_t>(it - nodes.begin()) - 1;
  return std::min(i, nodes.size() - 2);
}

/// Slope estimate at node i (three-point parabola through the neighbours).
template <typename T>
T HermiteSlope(const std::vector<double>& x, const T* y, std::size_t n, std::size_t i) {
  if (n == 2) return (y[1] - y[0]) / T(x[1] - x[0]);
  if (i == 0) {  // one-sided parabola through nodes 0, 1, 2
    const double h0 = x[1] - x[0], h1 = x[2] - x[1];
    const T d0 = (y[1] - y[0]) / T(h0), d1 = (y[2] - y[1]) / T(h1);
    return d0 + (d0 - d1) * T(h0 / (h0 + h1));
  }
  if (i == n - 1) {
    const double h0 = x[n - 2] - x[n - 3], h1 = x[n - 1] - x[n - 2];
    const T d0 = (y[n - 2] - y[n - 3]) / T(h0), d1 = (y[n - 1] - y[n - 2]) / T(h1);
    return d1 + (d1 - d0) * T(h1 / (h0 + h1));
  }
  const double hm = x[i] - x[i - 1], hp = x[i + 1] - x[i];
  const T dm = (y[i] - y[i - 1]) / T(hm), dp = (y[i + 1] - y[i]) / T(hp);
  return (dm * T(hp) + dp * T(hm)) / T(hm + hp);
}

/// Interpolated value at x of the table (x_nodes, y[0..n-1]). Outside the node range
/// the end value is held (the documented extrapolation policy: no silent growth).
/// The result is a T, or an X when the values are plain double (a fixed table
/// evaluated at a Jet argument).
template <typename T, typename X>
auto HermiteEvaluate(const std::vector<double>& x_nodes, const T* y, const X& x)
    -> std::conditional_t<std::is_same_v<T, double>, X, T> {
  using R = std::conditional_t<std::is_same_v<T, double>, X, T>;
  const std::size_t n = x_nodes.size();
  if (n == 1) return R(y[0]);
  const double xs = ScalarPart(x);
  if (xs <= x_nodes.front()) return R(y[0]);
  if (xs >= x_nodes.back()) return R(y[n - 1]);
  const std::size_t i = HermiteInterval(x_nodes, xs);
  const double h = x_nodes[i + 1] - x_nodes[i];
  const X s = (x - X(x_nodes[i])) / X(h);
  const X s2 = s * s, s3 = s2 * s;
  const X h00 = X(2) * s3 - X(3) * s2 + X(1);
  const X h10 = s3 - X(2) * s2 + s;
  const X h01 = X(-2) * s3 + X(3) * s2;
  const X h11 = s3 - s2;
  const T m0 = HermiteSlope(x_nodes, y, n, i);
  const T m1 = HermiteSlope(x_nodes, y, n, i + 1);
  return h00 * y[i] + h10 * T(h) * m0 + h01 * y[i + 1] + h11 * T(h) * m1;
}

/// The table's interpolated value and its slope d/dx at x, the same interpolant as
/// HermiteEvaluate (the slope is its exact derivative; 0 outside the node range,
/// where the end value is held). Values and argument of one scalar type.
template <typename T>
void HermiteEvaluateWithSlope(const std::vector<double>& x_nodes, const T* y, const T& x, T* value,
                              T* slope) {
  const std::size_t n = x_nodes.size();
  const double xs = ScalarPart(x);
  if (n == 1 || xs <= x_nodes.front() || xs >= x_nodes.back()) {
    *value = (n == 1 || xs <= x_nodes.front()) ? y[0] : y[n - 1];
    *slope = T(0.0);
    return;
  }
  const std::size_t i = HermiteInterval(x_nodes, xs);
  const double h = x_nodes[i + 1] - x_nodes[i];
  const T s = (x - T(x_nodes[i])) / T(h);
  const T s2 = s * s, s3 = s2 * s;
  const T m0 = HermiteSlope(x_nodes, y, n, i);
  const T m1 = HermiteSlope(x_nodes, y, n, i + 1);
  *value = (T(2) * s3 - T(3) * s2 + T(1)) * y[i] + (s3 - T(2) * s2 + s) * T(h) * m0 +
           (T(-2) * s3 + T(3) * s2) * y[i + 1] + (s3 - s2) * T(h) * m1;
  // d/ds of the four basis polynomials, then ds/dx = 1 / h.
  const T d00 = T(6) * s2 - T(6) * s, d10 = T(3) * s2 - T(4) * s + T(1);
  const T d01 = T(-6) * s2 + T(6) * s, d11 = T(3) * s2 - T(2) * s;
  *slope = (d00 * y[i] + d10 * T(h) * m0 + d01 * y[i + 1] + d11 * T(h) * m1) / T(h);
}

}  // namespace aerofit::dynamics

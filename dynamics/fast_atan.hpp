// atan(z) for |z| <= 1 in double, within about 1 ulp of the exact value (2 of
// glibc's correctly rounded one, tests/fast_atan_test.cpp), at about half
// the cost of glibc's atan (which is correctly rounded and checks for it). The
// right-hand side takes three angles per evaluation (alpha, beta, alpha_T, eqs
// 66-68), each an atan of a ratio of magnitude <= 1 (see Atan2 in scalar.hpp); in
// a shot of ~7000 evaluations they were a fifth of the time (bench/shot_bench).
//
// Method: argument reduction on a table of 9 points c_k = k / 8 (k = 0..8),
//   atan(z) = atan(c_k) + atan(t),  t = (z - c_k) / (1 + z c_k),
// with k the nearest point, so |t| <= (1/16) / (1 + c_k z) <= 1/16; then the Taylor
// series of atan(t) to t^13: the first omitted term t^15 / 15 <= 6e-20, far below
// half an ulp of the result (>= 2^-4 * 2^-53 for k >= 1; for k = 0 the result is t
// itself and the relative truncation error is t^14 / 15 <= 1e-18). The table
// values atan(k/8) are glibc's (correctly rounded) at first use; the remaining
// error is the rounding of the table value, of t and of the final sum
// (tests/fast_atan_test.cpp checks 1e6 arguments against std::atan).
#pragma once

#include <array>
#include <cmath>

namespace aerofit::dynamics {

namespace detail {
inline const std::array<double, 9>& AtanTable() {
  static const std::array<double, 9> table = [] {
    std::array<double, 9> t{};
    for (int k = 0; k <= 8; ++k) t[k] = std::atan(k / 8.0);
    return t;
  }();
  return table;
}
}  // namespace detail

/// atan(z) for |z| <= 1 (the caller guarantees the range; outside it the result
/// is wrong). Odd: atan(-z) = -atan(z) exactly.
[[gnu::always_inline]] inline double AtanUnit(double z) {
  const double a = std::abs(z);
  const int k = static_cast<int>(a * 8.0 + 0.5);  // nearest c_k = k/8, k in 0..8
  const double c = k * 0.125;
  const double t = (a - c) / (1.0 + a * c);
  const double t2 = t * t;
  // t - t^3 P(t^2), P = 1/3 - t^2/5 + t^4/7 - t^6/9 + t^8/11 - t^10/13, in
  // Estrin's form (pairs, then pairs of pairs) for a short dependency chain: the
  // right-hand side waits on this value.
  const double t4 = t2 * t2;
  const double p01 = 1.0 / 3.0 - t2 * (1.0 / 5.0);
  const double p23 = 1.0 / 7.0 - t2 * (1.0 / 9.0);
  const double p45 = 1.0 / 11.0 - t2 * (1.0 / 13.0);
  const double p = p01 + t4 * (p23 + t4 * p45);
  const double atan_t = t - t * t2 * p;
  const double r = detail::AtanTable()[k] + atan_t;
  return z < 0.0 ? -r : r;
}

}  // namespace aerofit::dynamics

// Pieces shared by the high-order embedded Runge-Kutta pairs (DOP853, Verner 9(8)):
// the stage sum unrolled over a compile-time tableau, and Hairer's initial step.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

#include "dynamics/runge_kutta.hpp"

namespace aerofit::dynamics {

/// out = y0 + h sum_{j<S} kA[S][j] k[j], unrolled at compile time: the tableau's zeros
/// cost nothing and each component's sum stays in a register. The newest stage, the
/// one just evaluated, is added last, so the next evaluation waits on one multiply-add
/// per component and not on the whole sum (the stages are a dependent chain).
template <const auto& kA, int S, typename Vec>
AEROFIT_ALWAYS_INLINE void StageSum(const Vec* k, const Vec& y0, double h, Vec* out) {
  using T = typename Vec::Scalar;
  [&]<int... J>(std::integer_sequence<int, J...>) {
    for (int i = 0; i < Vec::RowsAtCompileTime; ++i) {
      T acc = T(0);
      ((kA[S][J] != 0.0 ? (void)(acc += kA[S][J] * k[J][i]) : (void)0), ...);
      (*out)[i] = y0[i] + h * acc;
    }
  }
  (std::make_integer_sequence<int, S>{});
}

/// Hairer's starting step (Solving ODEs I, II.4) for a method of the given order:
/// h0 from |y| / |f|, one explicit Euler trial for the second derivative, then
/// h1 = (0.01 / max(|f|, |f'|))^(1/order). Value parts only. `eval` is
/// bool(double t, const Vec& x, Vec* xdot).
template <typename Vec, typename Eval>
double HairerInitialStep(double t, const Vec& y, const Vec& f0, const RungeKuttaSettings& s,
                         int order, Eval&& eval) {
  constexpr int n = Vec::RowsAtCompileTime;
  auto scale = [&](int i) {
    return s.absolute_tolerance + s.relative_tolerance * std::abs(ScalarPart(y[i]));
  };
  double d0 = 0, d1 = 0;
  for (int i = 0; i < n; ++i) {
    d0 += std::pow(ScalarPart(y[i]) / scale(i), 2);
    d1 += std::pow(ScalarPart(f0[i]) / scale(i), 2);
  }
  d0 = std::sqrt(d0 / n);
  d1 = std::sqrt(d1 / n);
  double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  h0 = std::min(h0, s.max_step_s);
  Vec f1;
  if (!eval(t + h0, Vec(y + h0 * f0), &f1)) return h0 * 1e-3;
  double d2 = 0;
  for (int i = 0; i < n; ++i) d2 += std::pow((ScalarPart(f1[i]) - ScalarPart(f0[i])) / scale(i), 2);
  d2 = std::sqrt(d2 / n) / h0;
  const double h1 = (std::max(d1, d2) <= 1e-15) ? std::max(1e-6, h0 * 1e-3)
                                                : std::pow(0.01 / std::max(d1, d2), 1.0 / order);
  return std::min({100 * h0, h1, s.max_step_s});
}

}  // namespace aerofit::dynamics

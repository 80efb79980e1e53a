// The stage sum of the high-order embedded Runge-Kutta pairs (DOP853, Verner 9(8)),
// unrolled over a compile-time tableau.
#pragma once

#include <Eigen/Core>
#include <utility>

#include "aerofit/dynamics/scalar.hpp"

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

}  // namespace aerofit::dynamics

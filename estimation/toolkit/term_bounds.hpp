// The bounds of a free aero block on a Ceres problem: what the range fit and the
// flight reconstruction both set (docs/fit-case.md, `lower`, `upper`). Internal to the
// estimation library.
#pragma once

#include <ceres/ceres.h>

#include <cmath>
#include <vector>

#include "aerofit/estimation/toolkit/free_coefficients.hpp"

namespace aerofit::estimation {

/// Sets the finite bounds of `f`'s terms on block `a`; a term with `held[k]` true is
/// constant in the problem and gets none (Ceres refuses bounds on a held term's
/// subset manifold).
inline void SetTermBounds(const FreeCoefficient& f, double* a, ceres::Problem* problem,
                          const std::vector<bool>* held = nullptr) {
  for (std::size_t k = 0; k < f.terms.size(); ++k) {
    if (held && (*held)[k]) continue;
    const int i = static_cast<int>(k);
    if (std::isfinite(f.lower[k])) problem->SetParameterLowerBound(a, i, f.lower[k]);
    if (std::isfinite(f.upper[k])) problem->SetParameterUpperBound(a, i, f.upper[k]);
  }
}

}  // namespace aerofit::estimation

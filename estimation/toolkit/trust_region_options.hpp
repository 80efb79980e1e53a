// A fit's trust-region strategy (aerofit/estimation/toolkit/trust_region.hpp) as Ceres' solver
// options. Internal: it needs ceres/solver.h, which no public header includes.
#pragma once

#include <ceres/solver.h>

#include "aerofit/estimation/toolkit/trust_region.hpp"

namespace aerofit::estimation {

/// Sets Ceres' strategy for `t` (dogleg: the traditional one).
inline void ApplyTrustRegion(TrustRegion t, ceres::Solver::Options* so) {
  so->trust_region_strategy_type =
      t == TrustRegion::kDogleg ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  so->dogleg_type = ceres::TRADITIONAL_DOGLEG;
}

}  // namespace aerofit::estimation

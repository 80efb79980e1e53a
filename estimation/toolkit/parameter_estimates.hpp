// From a covariance to the reported estimates, one rule for the range fit and the
// reconstruction (docs/estimation.md, "Covariance and undetermined parameters"): a
// sigma only for a determined parameter at a usable covariance, the weak ones
// flagged but kept, and correlations only between determined parameters.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "aerofit/estimation/range/range_fit.hpp"

namespace aerofit::estimation {

/// A determined parameter whose final 1-sigma exceeds this multiple of |value| is
/// flagged poorly_determined; its value and sigma are still reported.
inline constexpr double kPoorlyDeterminedSigmaRatio = 0.5;

/// One estimate. `sigma` is its 1-sigma as computed (scaled or not); it is reported
/// only when `determined` and `covariance_ok` (NaN otherwise: a covariance at a
/// point that is not the optimum is no covariance).
inline ParameterEstimate MakeParameterEstimate(std::string name, double value, double sigma,
                                               bool determined, bool covariance_ok) {
  ParameterEstimate pe;
  pe.name = std::move(name);
  pe.value = value;
  pe.determined = determined;
  // A weak term keeps its number: only rank deficiency takes it away.
  pe.poorly_determined =
      determined && covariance_ok && sigma > kPoorlyDeterminedSigmaRatio * std::fabs(value);
  pe.sigma = determined && covariance_ok ? sigma : std::numeric_limits<double>::quiet_NaN();
  return pe;
}

/// The correlation matrix of `covariance`: 1 on the diagonal; NaN between a pair of
/// which one is not determined or has no variance (a covariance of zeros: none).
inline Eigen::MatrixXd CorrelationOf(const Eigen::MatrixXd& covariance,
                                     const std::vector<bool>& determined) {
  const int n = static_cast<int>(covariance.rows());
  Eigen::MatrixXd r = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double d = std::sqrt(covariance(i, i) * covariance(j, j));
      if (i != j)
        r(i, j) = (d > 0 && determined[i] && determined[j])
                      ? covariance(i, j) / d
                      : std::numeric_limits<double>::quiet_NaN();
    }
  return r;
}

}  // namespace aerofit::estimation

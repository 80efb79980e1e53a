// What the Jacobian at a point says about each parameter, shared by the range fit
// and the reconstruction (docs/estimation.md, "Covariance and undetermined
// parameters"): the numerical null space of the column-scaled J^T J, each column's
// marginal 1-sigma, and the pseudo-inverse without the null space.
#pragma once

#include <ceres/crs_matrix.h>
#include <ceres/problem.h>

#include <Eigen/Core>
#include <vector>

#include "estimation/toolkit/normal_matrix.hpp"

namespace aerofit::estimation {

/// Below this eigenvalue of the column-scaled J^T J, relative to its largest, a
/// direction in parameter space counts as not determined by the data: its sigma
/// would be more than 1e5 times that of the best-determined combination.
inline constexpr double kNullRelativeEigenvalue = 1e-10;

/// A column is in the null space when a null direction holds more than this share
/// of its weight (the square of its eigenvector component).
inline constexpr double kNullColumnWeight = 0.05;

struct Identifiability {
  bool ok = false;            // false: the Jacobian could not be evaluated
  std::vector<bool> null;     // in the numerical null space, or nothing depends on it
  std::vector<double> sigma;  // marginal 1-sigma of unit-sigma residuals; inf if null
  /// The pseudo-inverse of J^T J without the null space (the covariance of
  /// unit-sigma residuals, unscaled); empty unless asked for.
  Eigen::MatrixXd covariance;
};

/// The analysis of a column-scaled normal matrix.
Identifiability AnalyseIdentifiability(const ScaledNormalMatrix& normal, bool with_covariance);

/// The same of `problem`'s Jacobian with respect to the blocks of `order` in their
/// tangent spaces (every other block held), over `residual_blocks` (all when null),
/// without loss functions, the residual blocks evaluated on `threads` threads. Not ok
/// when the Jacobian cannot be evaluated or is not finite.
Identifiability AnalyseJacobian(ceres::Problem& problem, const std::vector<double*>& order,
                                const std::vector<ceres::ResidualBlockId>* residual_blocks,
                                bool with_covariance, int threads = 1);

/// A reconstruction's two analyses: over every residual block (the data and the
/// smoothing), with the covariance, and over `data_blocks` alone, without: from one
/// evaluation of the Jacobian on `threads` threads. Neither is ok when the Jacobian
/// cannot be evaluated or is not finite.
struct WithAndWithoutSmoothing {
  Identifiability with_smoothing;
  Identifiability data_alone;
};
/// `jacobian`, when given, keeps the evaluated Jacobian (the data blocks' rows
/// first, in their order, then every other block's).
WithAndWithoutSmoothing AnalyseJacobianWithAndWithoutSmoothing(
    ceres::Problem& problem, const std::vector<double*>& order,
    const std::vector<ceres::ResidualBlockId>& data_blocks, int threads,
    ceres::CRSMatrix* jacobian = nullptr);

}  // namespace aerofit::estimation

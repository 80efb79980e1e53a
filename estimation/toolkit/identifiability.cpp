#include "estimation/toolkit/identifiability.hpp"

#include <ceres/cost_function.h>
#include <ceres/crs_matrix.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

namespace aerofit::estimation {

Identifiability AnalyseIdentifiability(const ScaledNormalMatrix& sn, bool with_covariance) {
  Identifiability a;
  const int n = static_cast<int>(sn.scale.size());
  const Eigen::VectorXd& scale = sn.scale;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sn.normal);
  a.ok = true;
  a.null.assign(n, false);
  a.sigma.assign(n, 0.0);
  for (int c = 0; c < n; ++c)
    if (scale[c] == 0.0) a.null[c] = true;  // no residual depends on it at all
  const double max_ev = n > 0 ? eig.eigenvalues().maxCoeff() : 0.0;
  // The directions kept, each divided by the square root of its eigenvalue: the
  // pseudo-inverse is kept * kept^T, one matrix product (n rank-one updates of an n x n
  // matrix were the covariance's whole time for a reconstruction of a thousand
  // parameters).
  Eigen::MatrixXd kept(with_covariance ? n : 0, with_covariance ? n : 0);
  int n_kept = 0;
  for (int e = 0; e < n; ++e) {
    const double ev = eig.eigenvalues()[e];
    const bool null_direction = !(ev > kNullRelativeEigenvalue * max_ev);
    for (int c = 0; c < n; ++c) {
      const double w = eig.eigenvectors()(c, e) * eig.eigenvectors()(c, e);
      if (null_direction) {
        if (w > kNullColumnWeight) a.null[c] = true;
      } else {
        a.sigma[c] += w / ev;
      }
    }
    if (with_covariance && !null_direction)
      kept.col(n_kept++) = eig.eigenvectors().col(e) / std::sqrt(ev);
  }
  Eigen::MatrixXd inv;
  if (with_covariance) {
    inv = Eigen::MatrixXd::Zero(n, n);
    inv.selfadjointView<Eigen::Lower>().rankUpdate(kept.leftCols(n_kept));
    inv.triangularView<Eigen::StrictlyUpper>() = inv.transpose();
  }
  for (int c = 0; c < n; ++c)
    a.sigma[c] =
        a.null[c] ? std::numeric_limits<double>::infinity() : std::sqrt(a.sigma[c]) * scale[c];
  if (with_covariance) a.covariance = scale.asDiagonal() * inv * scale.asDiagonal();
  return a;
}

namespace {

/// `problem`'s Jacobian over `blocks` (all when empty) with respect to `order`, without
/// loss functions, on `threads` threads. False when it cannot be evaluated.
bool JacobianCrs(ceres::Problem& problem, const std::vector<double*>& order,
                 const std::vector<ceres::ResidualBlockId>& blocks, int threads,
                 ceres::CRSMatrix* crs) {
  ceres::Problem::EvaluateOptions eo;
  eo.num_threads = std::max(1, threads);
  eo.parameter_blocks = order;
  eo.residual_blocks = blocks;
  eo.apply_loss_function = false;
  return problem.Evaluate(eo, nullptr, nullptr, nullptr, crs);
}

}  // namespace

Identifiability AnalyseJacobian(ceres::Problem& problem, const std::vector<double*>& order,
                                const std::vector<ceres::ResidualBlockId>* residual_blocks,
                                bool with_covariance, int threads) {
  ceres::CRSMatrix crs;
  if (!JacobianCrs(problem, order,
                   residual_blocks ? *residual_blocks : std::vector<ceres::ResidualBlockId>{},
                   threads, &crs))
    return {};
  ScaledNormalMatrix sn;
  if (!ScaledNormalFromCrs(crs, &sn)) return {};
  return AnalyseIdentifiability(sn, with_covariance);
}

WithAndWithoutSmoothing AnalyseJacobianWithAndWithoutSmoothing(
    ceres::Problem& problem, const std::vector<double*>& order,
    const std::vector<ceres::ResidualBlockId>& data_blocks, int threads,
    ceres::CRSMatrix* jacobian) {
  // One evaluation: the data blocks' rows first, then every other block's (the
  // smoothing), so that the data alone are the Jacobian's leading rows.
  std::vector<ceres::ResidualBlockId> all;
  problem.GetResidualBlocks(&all);
  const std::set<ceres::ResidualBlockId> data(data_blocks.begin(), data_blocks.end());
  std::vector<ceres::ResidualBlockId> blocks = data_blocks;
  int data_rows = 0;
  for (ceres::ResidualBlockId id : data_blocks)
    data_rows += problem.GetCostFunctionForResidualBlock(id)->num_residuals();
  for (ceres::ResidualBlockId id : all)
    if (data.count(id) == 0) blocks.push_back(id);
  ceres::CRSMatrix crs;
  WithAndWithoutSmoothing out;
  if (!JacobianCrs(problem, order, blocks, threads, &crs)) return out;
  ScaledNormalMatrix with, alone;
  if (!ScaledNormalFromCrs(crs, &with) || !ScaledNormalFromCrs(crs, &alone, data_rows)) return out;
  out.with_smoothing = AnalyseIdentifiability(with, true);
  out.data_alone = AnalyseIdentifiability(alone, false);
  if (jacobian) *jacobian = std::move(crs);
  return out;
}

}  // namespace aerofit::estimation

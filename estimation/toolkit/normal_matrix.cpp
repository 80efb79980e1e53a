#include "estimation/toolkit/normal_matrix.hpp"

#include <algorithm>
#include <cmath>

namespace aerofit::estimation {

bool ScaledNormalFromCrs(const ceres::CRSMatrix& jacobian, ScaledNormalMatrix* out, int rows) {
  const int n = jacobian.num_cols;
  const int num_rows = rows < 0 ? jacobian.num_rows : std::min(rows, jacobian.num_rows);
  const std::size_t num_values = static_cast<std::size_t>(jacobian.rows[num_rows]);
  Eigen::VectorXd norm2 = Eigen::VectorXd::Zero(n);
  for (std::size_t k = 0; k < num_values; ++k) {
    const double v = jacobian.values[k];
    if (!std::isfinite(v)) return false;
    norm2[jacobian.cols[k]] += v * v;
  }
  Eigen::VectorXd scale(n);
  for (int c = 0; c < n; ++c) scale[c] = norm2[c] > 0 ? 1.0 / std::sqrt(norm2[c]) : 0.0;
  // Upper triangle, one row's outer product at a time (a row holds the few blocks
  // its residual depends on), then mirrored.
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(n, n);
  for (int r = 0; r < num_rows; ++r) {
    const int begin = jacobian.rows[r], end = jacobian.rows[r + 1];
    for (int a = begin; a < end; ++a) {
      const int ca = jacobian.cols[a];
      const double va = jacobian.values[a] * scale[ca];
      if (va == 0.0) continue;
      for (int b = begin; b < end; ++b) {
        const int cb = jacobian.cols[b];
        if (cb < ca) continue;
        normal(ca, cb) += va * jacobian.values[b] * scale[cb];
      }
    }
  }
  for (int c = 0; c < n; ++c)
    for (int r = c + 1; r < n; ++r) normal(r, c) = normal(c, r);
  out->scale = std::move(scale);
  out->normal = std::move(normal);
  return true;
}

}  // namespace aerofit::estimation

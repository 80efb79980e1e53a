#pragma once
// The column-scaled normal matrix (J S)^T (J S) of a Jacobian that Ceres gives in
// compressed rows, accumulated row by row: memory of the order of the columns
// squared, not rows x columns. A range fit's or a reconstruction's Jacobian is
// block-sparse (a shot's rows see its own initial state and the aero terms, a
// segment's rows its own state, the next one and the shared terms), and the rows
// grow with the stations or the IMU samples: a dense copy of it was the peak of
// memory, and quadratic in a flight's length (issue 14, "bounded resources").
#include <ceres/crs_matrix.h>

#include <Eigen/Core>

namespace aerofit::estimation {

struct ScaledNormalMatrix {
  /// 1 / (the column's norm); 0 for a column no residual depends on.
  Eigen::VectorXd scale;
  /// (J S)^T (J S) with S = diag(scale): a unit diagonal for every non-zero column.
  Eigen::MatrixXd normal;
};

/// False (and `out` untouched) when a Jacobian value is not finite. Over the first
/// `rows` rows of `jacobian` (all when negative).
bool ScaledNormalFromCrs(const ceres::CRSMatrix& jacobian, ScaledNormalMatrix* out, int rows = -1);

}  // namespace aerofit::estimation

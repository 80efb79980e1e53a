// The work of a fit summed over its Ceres solves (the range fit's continuation
// stages, the reconstruction's two stages): iterations, evaluations and their time.
#pragma once

#include <ceres/solver.h>

#include <algorithm>

namespace aerofit::estimation {

/// Adds one solve to `result`'s totals (FitResult, ReconstructResult).
template <class Result>
void AddSolverSummary(const ceres::Solver::Summary& summary, Result* result) {
  // Ceres lists iteration 0 (the start) too; none at all when it failed there.
  result->iterations += std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  result->residual_time_s += summary.residual_evaluation_time_in_seconds;
  result->jacobian_time_s += summary.jacobian_evaluation_time_in_seconds;
  result->linear_solver_time_s += summary.linear_solver_time_in_seconds;
  result->residual_evaluations += summary.num_residual_evaluations;
  result->jacobian_evaluations += summary.num_jacobian_evaluations;
}

}  // namespace aerofit::estimation

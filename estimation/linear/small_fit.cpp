// The small least-squares fits of a shot's reduction, the velocity decay and the roll:
// their residuals (auto-differentiated), their Ceres options and their covariance.
// The one file of the reduction that includes the whole of Ceres (linear_steps.hpp).
#include <ceres/ceres.h>

#include <cmath>

#include "estimation/linear/linear_steps.hpp"

namespace aerofit::estimation {
namespace {

// x(t) = x0 + ln(1 + k V0 tau) / k with k = rho S C_D / (2m): constant drag, no
// gravity along the range.
struct DragResidual {
  double tau_s, x_m, sigma_m, k_per_cd;

  template <typename T>
  bool operator()(const T* const p, T* r) const {  // p = x0, V0, C_D
    const T k = T(k_per_cd) * p[2];
    const T kv = k * p[1] * tau_s;
    // ln(1 + kv)/k -> V0 tau as k -> 0, written to keep the derivative finite.
    const T dist = abs(kv) < T(1e-9) ? p[1] * tau_s * (T(1) - kv / T(2)) : log(T(1) + kv) / k;
    r[0] = (p[0] + dist - x_m) / sigma_m;
    return true;
  }
};

// phi(s) = phi0 + nu0 (exp(c s) - 1)/c: the spin per metre decays (or grows) with
// exponent c = K_lp + k_a.
struct RollResidual {
  double s_m, phi_rad, sigma_rad;

  template <typename T>
  bool operator()(const T* const p, T* r) const {  // p = phi0, nu0, c
    const T cs = p[2] * s_m;
    const T grow =
        abs(cs) < T(1e-6) ? T(s_m) * (T(1) + cs / T(2) + cs * cs / T(6)) : (exp(cs) - T(1)) / p[2];
    r[0] = (p[0] + p[1] * grow - phi_rad) / sigma_rad;
    return true;
  }
};

}  // namespace

ceres::Solver::Options QuietOptions() {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 100;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  so.logging_type = ceres::SILENT;
  return so;
}

Eigen::MatrixXd SmallCovariance(ceres::Problem* problem, int n, double* chi2, int* dof) {
  double cost = 0;
  ceres::CRSMatrix crs;
  *chi2 = 0;
  *dof = 0;
  // A failed evaluation (a non-finite residual: a corrupt station) has no covariance.
  if (!problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, &crs) ||
      crs.num_rows == 0 || crs.num_cols != n || !std::isfinite(cost))
    return {};
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int row = 0; row < crs.num_rows; ++row)
    for (int k = crs.rows[row]; k < crs.rows[row + 1]; ++k) j(row, crs.cols[k]) = crs.values[k];
  if (!j.allFinite()) return {};
  *chi2 = 2 * cost;
  *dof = crs.num_rows - n;
  const Eigen::MatrixXd info = j.transpose() * j;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(info);
  if (*dof <= 0 || !lu.isInvertible()) return {};
  return lu.inverse() * (*chi2 / *dof);
}

void AddDragResidual(ceres::Problem* problem, double tau_s, double x_m, double sigma_m,
                     double k_per_cd, double* p) {
  problem->AddResidualBlock(new ceres::AutoDiffCostFunction<DragResidual, 1, 3>(
                                new DragResidual{tau_s, x_m, sigma_m, k_per_cd}),
                            nullptr, p);
}

void AddRollResidual(ceres::Problem* problem, double s_m, double phi_rad, double sigma_rad,
                     double* p) {
  problem->AddResidualBlock(new ceres::AutoDiffCostFunction<RollResidual, 1, 3>(
                                new RollResidual{s_m, phi_rad, sigma_rad}),
                            nullptr, p);
}

}  // namespace aerofit::estimation

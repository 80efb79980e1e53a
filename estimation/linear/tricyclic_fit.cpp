#include "aerofit/estimation/linear/tricyclic_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace aerofit::estimation {
namespace {

constexpr int kLinear = 8;  // Re, Im of K_F, K_S, c0, c1

// (theta, psi) residuals of one station against the model, whitened.
struct TricyclicResidual {
  AttitudeSample m;
  double s0;

  template <typename T>
  bool operator()(const T* const x, T* residual) const {
    const T s = T(m.s_m - s0);
    auto arm = [&](int re_k, int lambda) {
      const T decay = exp(x[lambda] * s);
      const T c = cos(x[lambda + 1] * s), sn = sin(x[lambda + 1] * s);
      // K exp((lambda + i omega) s) = (Re K + i Im K) decay (c + i sn)
      return std::pair<T, T>{decay * (x[re_k] * c - x[re_k + 1] * sn),
                             decay * (x[re_k] * sn + x[re_k + 1] * c)};
    };
    const auto [fr, fi] = arm(kReKFast, kLambdaFast);
    const auto [sr, si] = arm(kReKSlow, kLambdaSlow);
    const T re = fr + sr + x[kReC0] + x[kReC1] * s;
    const T im = fi + si + x[kImC0] + x[kImC1] * s;
    // D = -psi + i theta
    residual[0] = m.has_theta ? (T(m.theta_rad) - im) / m.sigma_theta_rad : T(0);
    residual[1] = m.has_psi ? (T(m.psi_rad) + re) / m.sigma_psi_rad : T(0);
    return true;
  }

  static ceres::CostFunction* Create(const AttitudeSample& m, double s0) {
    return new ceres::AutoDiffCostFunction<TricyclicResidual, 2, kTricyclicParameters>(
        new TricyclicResidual{m, s0});
  }
};

// The grid search's normal equations (for fixed turning rates, no damping, the best
// linear part), summed once where they do not depend on the pair of rates. The linear
// part is [K_F, K_S, c0, c1]: of the 8 x 8 normal matrix's lower triangle (all that
// LDLT reads) only the 2 x 2 block between the two arms depends on the pair; each
// arm's own block and its block with c0, c1 depend on its rate alone, and the rest on
// neither. Each entry is the same sum, term by term in the same order, as in the whole
// matrix summed per pair (which took 10 % of the default range fit's time), so the
// search picks the same pair with the same numbers.
class GridNormalEquations {
 public:
  GridNormalEquations(const std::vector<AttitudeSample>& samples, double s0,
                      const std::vector<std::vector<Complex>>& basis)
      : samples_(samples), basis_(basis) {
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const Complex g[2] = {Complex(1.0, 0.0), Complex(samples[k].s_m - s0, 0.0)};
      Rows c;  // the rows of c0, c1 (entries 4-7)
      for (int j = 0; j < 2; ++j) c[j] = RowsOf(g[j]);
      constant_rows_.push_back(c);
    }
    arm_.resize(basis.size());
    for (std::size_t q = 0; q < basis.size(); ++q) SumArm(q);
    SumConstant();
  }

  /// The weighted sum of squares of the best linear part for the fast arm's rate i and
  /// the slow arm's j (infinite where singular), and that part in `z`.
  double Solve(std::size_t i, std::size_t j, Eigen::Matrix<double, kLinear, 1>* z) const {
    Eigen::Matrix<double, kLinear, kLinear> ata = constant_ata_;
    Eigen::Matrix<double, kLinear, 1> atb = constant_atb_;
    PlaceArm(arm_[i], 0, &ata, &atb);
    PlaceArm(arm_[j], 2, &ata, &atb);
    // The block between the arms: rows of the slow arm (2, 3), columns of the fast (0, 1).
    double cross[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      const AttitudeSample& m = samples_[k];
      const Row2 fast = RowsOf(basis_[i][k]), slow = RowsOf(basis_[j][k]);
      if (m.has_theta) {
        const double w = 1.0 / (m.sigma_theta_rad * m.sigma_theta_rad);
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b) cross[a][b] += (w * slow.theta[a]) * fast.theta[b];
      }
      if (m.has_psi) {
        const double w = 1.0 / (m.sigma_psi_rad * m.sigma_psi_rad);
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b) cross[a][b] += (w * slow.psi[a]) * fast.psi[b];
      }
    }
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) ata(2 + a, b) = cross[a][b];
    const Eigen::LDLT<Eigen::Matrix<double, kLinear, kLinear>> ldlt(ata);
    if (ldlt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
    *z = ldlt.solve(atb);
    if (!z->allFinite()) return std::numeric_limits<double>::infinity();
    return std::max(0.0, btb_ - z->dot(atb));
  }

 private:
  // One complex basis value's two entries in the theta row and in the psi row:
  // Im D = sum (Re z Im g + Im z Re g); -Re D = -sum (Re z Re g - Im z Im g).
  struct Row2 {
    double theta[2], psi[2];
  };
  using Rows = std::array<Row2, 2>;
  static Row2 RowsOf(const Complex& g) { return {{g.imag(), g.real()}, {-g.real(), g.imag()}}; }

  // An arm's own lower 2 x 2 block, its rows against c0, c1 (c's rows, the arm's
  // columns) and its right-hand side.
  struct Arm {
    double self[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
    double with_constant[4][2] = {};
    double rhs[2] = {0.0, 0.0};
  };

  void SumArm(std::size_t q) {
    Arm& arm = arm_[q];
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      const AttitudeSample& m = samples_[k];
      const Row2 r = RowsOf(basis_[q][k]);
      const Rows& c = constant_rows_[k];
      auto add = [&](const double* row, const double* c0, const double* c1, double w,
                     double measured) {
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b <= a; ++b) arm.self[a][b] += (w * row[a]) * row[b];
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b) {
            arm.with_constant[a][b] += (w * c0[a]) * row[b];
            arm.with_constant[2 + a][b] += (w * c1[a]) * row[b];
          }
        for (int a = 0; a < 2; ++a) arm.rhs[a] += (w * measured) * row[a];
      };
      if (m.has_theta)
        add(r.theta, c[0].theta, c[1].theta, 1.0 / (m.sigma_theta_rad * m.sigma_theta_rad),
            m.theta_rad);
      if (m.has_psi)
        add(r.psi, c[0].psi, c[1].psi, 1.0 / (m.sigma_psi_rad * m.sigma_psi_rad), m.psi_rad);
    }
  }

  void SumConstant() {
    constant_ata_.setZero();
    constant_atb_.setZero();
    btb_ = 0.0;
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      const AttitudeSample& m = samples_[k];
      const Rows& c = constant_rows_[k];
      auto add = [&](const double row[4], double w, double measured) {
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b <= a; ++b) constant_ata_(4 + a, 4 + b) += (w * row[a]) * row[b];
        for (int a = 0; a < 4; ++a) constant_atb_[4 + a] += (w * measured) * row[a];
        btb_ += (w * measured) * measured;
      };
      if (m.has_theta) {
        const double row[4] = {c[0].theta[0], c[0].theta[1], c[1].theta[0], c[1].theta[1]};
        add(row, 1.0 / (m.sigma_theta_rad * m.sigma_theta_rad), m.theta_rad);
      }
      if (m.has_psi) {
        const double row[4] = {c[0].psi[0], c[0].psi[1], c[1].psi[0], c[1].psi[1]};
        add(row, 1.0 / (m.sigma_psi_rad * m.sigma_psi_rad), m.psi_rad);
      }
    }
  }

  // An arm's sums at columns `col`, `col` + 1 of the lower triangle.
  static void PlaceArm(const Arm& arm, int col, Eigen::Matrix<double, kLinear, kLinear>* ata,
                       Eigen::Matrix<double, kLinear, 1>* atb) {
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b <= a; ++b) (*ata)(col + a, col + b) = arm.self[a][b];
      for (int c = 0; c < 4; ++c) (*ata)(4 + c, col + a) = arm.with_constant[c][a];
      (*atb)[col + a] = arm.rhs[a];
    }
  }

  const std::vector<AttitudeSample>& samples_;
  const std::vector<std::vector<Complex>>& basis_;
  std::vector<Rows> constant_rows_;
  std::vector<Arm> arm_;
  Eigen::Matrix<double, kLinear, kLinear> constant_ata_;
  Eigen::Matrix<double, kLinear, 1> constant_atb_;
  double btb_ = 0.0;
};

}  // namespace

Complex TricyclicResult::ArmsAt(double s_m) const {
  const double s = s_m - s0_m;
  return k_fast * std::exp(fast.Exponent() * s) + k_slow * std::exp(slow.Exponent() * s);
}

Complex TricyclicResult::At(double s_m) const { return ArmsAt(s_m) + c0 + c1 * (s_m - s0_m); }

TricyclicResult FitTricyclic(const std::vector<AttitudeSample>& samples, const TricyclicOptions& o,
                             bool sigmas_nominal) {
  TricyclicResult r;
  r.covariance.setZero();
  int both = 0;
  for (const auto& m : samples) both += (m.has_theta && m.has_psi) ? 1 : 0;
  if (both < 7) {
    r.why = "fewer than 7 stations with both theta and psi (" + std::to_string(both) + ")";
    return r;
  }
  r.s0_m = samples.front().s_m;
  const double length = samples.back().s_m - r.s0_m;
  std::vector<double> gaps;
  for (std::size_t k = 1; k < samples.size(); ++k)
    gaps.push_back(samples[k].s_m - samples[k - 1].s_m);
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  const double spacing = gaps[gaps.size() / 2];
  if (!(length > 0) || !(spacing > 0)) {
    r.why = "the stations do not advance along the range";
    return r;
  }

  // Grid search over the two turning rates, on the first stations only (the grid's
  // step shrinks with the arc's length while the Nyquist rate stays): then the
  // refinement on arcs that double until they hold every station.
  const std::size_t window = std::min<std::size_t>(samples.size(), o.grid_stations);
  const std::vector<AttitudeSample> head(samples.begin(), samples.begin() + window);
  const double head_length = head.back().s_m - r.s0_m;
  const double omega_max = o.nyquist_fraction * M_PI / spacing;
  const double step = o.grid_step_fraction * M_PI / head_length;
  const int half = std::max(1, static_cast<int>(std::ceil(omega_max / step)));
  std::vector<double> omegas;
  for (int i = -half; i <= half; ++i) omegas.push_back(i * step);
  std::vector<std::vector<Complex>> basis(omegas.size());
  for (std::size_t i = 0; i < omegas.size(); ++i)
    for (const auto& m : head)
      basis[i].push_back(std::exp(Complex(0.0, omegas[i] * (m.s_m - r.s0_m))));
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_i = 0, best_j = 1;
  Eigen::Matrix<double, kLinear, 1> z, best_z = Eigen::Matrix<double, kLinear, 1>::Zero();
  const GridNormalEquations normal(head, r.s0_m, basis);
  for (std::size_t i = 0; i < omegas.size(); ++i)
    for (std::size_t j = i + 2; j < omegas.size(); ++j) {
      const double cost = normal.Solve(i, j, &z);
      if (cost < best) {
        best = cost;
        best_i = i;
        best_j = j;
        best_z = z;
      }
    }
  if (!std::isfinite(best)) {
    r.why = "no pair of turning rates gives a solvable linear fit";
    return r;
  }

  double x[kTricyclicParameters];
  for (int k = 0; k < kLinear; ++k) x[k] = best_z[k];
  x[kLambdaFast] = 0.0;
  x[kOmegaFast] = omegas[best_i];
  x[kLambdaSlow] = 0.0;
  x[kOmegaSlow] = omegas[best_j];
  ceres::Solver::Options so;
  so.max_num_iterations = o.max_iterations;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  ceres::Problem problem;
  ceres::Solver::Summary summary;
  std::size_t added = 0;
  for (std::size_t arc = window;; arc = std::min(samples.size(), 2 * arc)) {
    for (; added < arc; ++added)
      problem.AddResidualBlock(TricyclicResidual::Create(samples[added], r.s0_m), nullptr, x);
    // Uniform stations cannot tell omega from omega +- 2 pi / spacing: a step of the
    // refinement may land on an alias, which is folded back into the band the grid
    // searched, and refined again.
    for (int fold = 0; fold < 3; ++fold) {
      ceres::Solve(so, &problem, &summary);
      if (!summary.IsSolutionUsable()) {
        r.why = "the tricyclic refinement failed: " + summary.message;
        return r;
      }
      bool folded = false;
      for (int w : {kOmegaFast, kOmegaSlow}) {
        const double turns = std::round(x[w] * spacing / (2 * M_PI));
        if (turns != 0.0) {
          x[w] -= turns * 2 * M_PI / spacing;
          folded = true;
        }
      }
      if (!folded) break;
    }
    if (arc == samples.size()) break;
  }

  // Jacobian at the solution, for the covariance.
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  if (!problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &residuals, nullptr, &crs) ||
      crs.num_rows == 0 || !std::isfinite(cost)) {
    r.why = "the tricyclic fit's residuals could not be evaluated at its solution";
    return r;
  }
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int row = 0; row < crs.num_rows; ++row)
    for (int k = crs.rows[row]; k < crs.rows[row + 1]; ++k) j(row, crs.cols[k]) = crs.values[k];
  for (const auto& m : samples) r.measurements += (m.has_theta ? 1 : 0) + (m.has_psi ? 1 : 0);
  r.dof = r.measurements - kTricyclicParameters;
  r.chi_square = 2.0 * cost;
  double sum_sq = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double sig[2] = {samples[k].sigma_theta_rad, samples[k].sigma_psi_rad};
    const bool has[2] = {samples[k].has_theta, samples[k].has_psi};
    for (int c = 0; c < 2; ++c)
      if (has[c]) {
        const double d = residuals[2 * k + c] * sig[c];
        sum_sq += d * d;
        ++count;
      }
  }
  r.rms_rad = count ? std::sqrt(sum_sq / count) : 0.0;
  if (!j.allFinite() || r.dof <= 0) {
    r.why = "the arms are not determined by these stations (no finite Jacobian)";
    return r;
  }
  const Eigen::MatrixXd info = j.transpose() * j;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(info);
  if (!lu.isInvertible()) {
    r.why = "the arms are not determined by these stations (singular information matrix)";
    return r;
  }
  r.covariance = lu.inverse();
  if (sigmas_nominal) r.covariance *= r.chi_square / r.dof;

  // Fast arm first.
  if (std::abs(x[kOmegaFast]) < std::abs(x[kOmegaSlow])) {
    Eigen::Matrix<int, kTricyclicParameters, 1> perm;
    for (int k = 0; k < kTricyclicParameters; ++k) perm[k] = k;
    std::swap(perm[kReKFast], perm[kReKSlow]);
    std::swap(perm[kImKFast], perm[kImKSlow]);
    std::swap(perm[kLambdaFast], perm[kLambdaSlow]);
    std::swap(perm[kOmegaFast], perm[kOmegaSlow]);
    double y[kTricyclicParameters];
    Eigen::Matrix<double, kTricyclicParameters, kTricyclicParameters> c;
    for (int a = 0; a < kTricyclicParameters; ++a) {
      y[a] = x[perm[a]];
      for (int b = 0; b < kTricyclicParameters; ++b) c(a, b) = r.covariance(perm[a], perm[b]);
    }
    std::copy(y, y + kTricyclicParameters, x);
    r.covariance = c;
  }
  r.k_fast = {x[kReKFast], x[kImKFast]};
  r.k_slow = {x[kReKSlow], x[kImKSlow]};
  r.c0 = {x[kReC0], x[kImC0]};
  r.c1 = {x[kReC1], x[kImC1]};
  r.fast = {x[kLambdaFast], x[kOmegaFast]};
  r.slow = {x[kLambdaSlow], x[kOmegaSlow]};
  r.ok = true;
  return r;
}

}  // namespace aerofit::estimation

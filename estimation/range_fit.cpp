#include "estimation/range_fit.hpp"

#include <ceres/ceres.h>
#include <ceres/product_manifold.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "estimation/initial_state.hpp"
#include "estimation/shot_residual.hpp"

namespace aerofit::estimation {

namespace {

constexpr int kStateSize = dynamics::kQuaternionStateSize;
constexpr int kStateTangent = 12;
constexpr const char* kStateNames[kStateTangent] = {
    "x_m",     "y_m",     "z_m",     "u_m_s",          "v_m_s",          "w_m_s",
    "p_rad_s", "q_rad_s", "r_rad_s", "attitude_x_rad", "attitude_y_rad", "attitude_z_rad"};

/// Below this eigenvalue of the column-scaled J^T J, relative to its largest, a
/// direction in parameter space counts as not determined by the data: its sigma
/// would be more than 1e5 times that of the best-determined combination.
constexpr double kNullRelativeEigenvalue = 1e-10;

class ProgressPrinter : public ceres::IterationCallback {
 public:
  explicit ProgressPrinter(std::string stage) : stage_(std::move(stage)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    std::printf("  %-14s iter %3d  cost %12.6e  |gradient| %9.3e  |step| %9.3e  %7.3f s\n",
                stage_.c_str(), s.iteration, s.cost, s.gradient_max_norm, s.step_norm,
                s.cumulative_time_in_seconds);
    std::fflush(stdout);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  std::string stage_;
};

RobustLoss MakeLoss(const FitOptions& o) {
  RobustLoss l;
  l.scale = o.loss_scale;
  l.kind = o.loss == LossKind::kHuber    ? RobustLoss::Kind::kHuber
           : o.loss == LossKind::kCauchy ? RobustLoss::Kind::kCauchy
                                         : RobustLoss::Kind::kNone;
  return l;
}

int LastStationOfArc(int stations, double fraction) {
  // At least 6 stations: 13 state parameters need ~30 measured values.
  const int n = static_cast<int>(std::ceil(fraction * stations));
  return std::min(stations, std::max(n, std::min(stations, 6))) - 1;
}

struct Blocks {
  std::vector<std::array<double, kStateSize>> states;
  std::vector<std::vector<double>> aero;
};

struct StageProblem {
  std::unique_ptr<ceres::Problem> problem;
  std::vector<double*> state_blocks, aero_blocks;
};

StageProblem BuildProblem(const std::vector<ShotMeasurements>& shots,
                          const std::vector<FreeCoefficient>& free, const FitOptions& o,
                          double fraction, bool aero_free, bool last_stage, Blocks* b) {
  dynamics::RungeKuttaSettings integration = o.integration;
  if (!last_stage) {
    integration.relative_tolerance =
        std::max(integration.relative_tolerance, o.early_stage_relative_tolerance);
    integration.absolute_tolerance =
        std::max(integration.absolute_tolerance, 1e-3 * o.early_stage_relative_tolerance);
  }
  dynamics::RungeKuttaSettings jacobian_integration = ShotResidual::NoSettings();
  if (o.jacobian_relative_tolerance > integration.relative_tolerance) {
    jacobian_integration = integration;
    jacobian_integration.relative_tolerance = o.jacobian_relative_tolerance;
    jacobian_integration.absolute_tolerance =
        std::max(integration.absolute_tolerance, 1e-3 * o.jacobian_relative_tolerance);
  }
  StageProblem sp;
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  sp.problem = std::make_unique<ceres::Problem>(po);
  for (auto& a : b->aero) sp.aero_blocks.push_back(a.data());
  for (std::size_t s = 0; s < shots.size(); ++s) {
    const int last = LastStationOfArc(static_cast<int>(shots[s].stations.size()), fraction);
    std::vector<double*> blocks = {b->states[s].data()};
    for (double* a : sp.aero_blocks) blocks.push_back(a);
    // The robust loss is applied per residual inside the functor (see RobustLoss).
    sp.problem->AddResidualBlock(
        ShotResidual::Create(&shots[s], &free, o.tie_yaw_to_pitch, integration, last,
                             o.numeric_jacobian, MakeLoss(o), jacobian_integration),
        nullptr, blocks);
    sp.problem->SetManifold(
        b->states[s].data(),
        new ceres::ProductManifold<ceres::EuclideanManifold<9>, ceres::EigenQuaternionManifold>(
            ceres::EuclideanManifold<9>(), ceres::EigenQuaternionManifold()));
    sp.state_blocks.push_back(b->states[s].data());
  }
  for (std::size_t f = 0; f < free.size(); ++f) {
    double* a = sp.aero_blocks[f];
    if (!aero_free) {
      sp.problem->SetParameterBlockConstant(a);
      continue;
    }
    for (std::size_t k = 0; k < free[f].terms.size(); ++k) {
      if (std::isfinite(free[f].lower[k]))
        sp.problem->SetParameterLowerBound(a, k, free[f].lower[k]);
      if (std::isfinite(free[f].upper[k]))
        sp.problem->SetParameterUpperBound(a, k, free[f].upper[k]);
    }
  }
  return sp;
}

// Parameters (tangent-space columns of the Jacobian) that lie in the numerical null
// space of the column-scaled J^T J.
std::vector<bool> UndeterminedColumns(ceres::Problem& problem, const std::vector<double*>& order) {
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = order;
  eo.apply_loss_function = false;
  ceres::CRSMatrix crs;
  if (!problem.Evaluate(eo, nullptr, nullptr, nullptr, &crs)) return {};
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) j(r, crs.cols[k]) = crs.values[k];
  const int n = crs.num_cols;
  Eigen::VectorXd scale(n);
  for (int c = 0; c < n; ++c) {
    const double norm = j.col(c).norm();
    scale[c] = norm > 0 ? 1.0 / norm : 0.0;
  }
  const Eigen::MatrixXd js = j * scale.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(js.transpose() * js);
  std::vector<bool> undetermined(n, false);
  for (int c = 0; c < n; ++c)
    if (scale[c] == 0.0) undetermined[c] = true;  // no residual depends on it at all
  const double max_ev = eig.eigenvalues().maxCoeff();
  for (int e = 0; e < n; ++e) {
    if (eig.eigenvalues()[e] > kNullRelativeEigenvalue * max_ev) continue;
    for (int c = 0; c < n; ++c)
      if (eig.eigenvectors()(c, e) * eig.eigenvectors()(c, e) > 0.05) undetermined[c] = true;
  }
  return undetermined;
}

}  // namespace

FitResult FitRange(const std::vector<ShotMeasurements>& shots_in,
                   const dynamics::AeroDatabase<double>& start,
                   const std::vector<FreeCoefficient>& free, const FitOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  FitResult res;
  res.free = free;

  // Each shot flies the starting database (its free terms are overwritten by the
  // parameter blocks in every evaluation).
  std::vector<ShotMeasurements> shots = shots_in;
  for (auto& s : shots) s.model.aero = start;

  Blocks b;
  for (const auto& f : free) b.aero.push_back(f.initial);
  for (const auto& s : shots) {
    const auto x0 = InitialStateFromData(s, o.initial_guess_stations);
    std::array<double, kStateSize> a;
    for (int i = 0; i < kStateSize; ++i) a[i] = x0[i];
    b.states.push_back(a);
  }

  ceres::Solver::Summary summary;
  StageProblem sp;
  // The arc schedule; a stage whose start cannot even be integrated (the previous,
  // shorter arc left the parameters where the longer one diverges) gets a stage
  // half-way in between first, at most a few times.
  std::vector<double> fractions = o.arc_fractions;
  int backtracks = 0;
  for (std::size_t stage = 0; stage < fractions.size(); ++stage) {
    const bool aero_free = stage > 0 || fractions.size() == 1;
    const bool last_stage = stage + 1 == fractions.size();
    sp = BuildProblem(shots, free, o, fractions[stage], aero_free, last_stage, &b);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = last_stage ? o.max_iterations : o.early_stage_max_iterations;
    so.function_tolerance = last_stage ? o.function_tolerance : o.early_stage_function_tolerance;
    so.gradient_tolerance = o.gradient_tolerance;
    so.parameter_tolerance = o.parameter_tolerance;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    char label[64];
    std::snprintf(label, sizeof label, "stage %zu (%3.0f%%)", stage + 1, 100 * fractions[stage]);
    ProgressPrinter printer(label);
    if (o.progress) {
      so.callbacks.push_back(&printer);
      so.update_state_every_iteration = false;
    }
    ceres::Solve(so, sp.problem.get(), &summary);
    res.iterations += static_cast<int>(summary.iterations.size()) - 1;
    res.residual_time_s += summary.residual_evaluation_time_in_seconds;
    res.jacobian_time_s += summary.jacobian_evaluation_time_in_seconds;
    res.linear_solver_time_s += summary.linear_solver_time_in_seconds;
    res.residual_evaluations += summary.num_residual_evaluations;
    res.jacobian_evaluations += summary.num_jacobian_evaluations;
    if (summary.termination_type == ceres::FAILURE) {
      const bool at_start = summary.iterations.size() <= 1;
      if (at_start && stage > 0 && backtracks < 6 &&
          fractions[stage] - fractions[stage - 1] > 0.01) {
        fractions.insert(fractions.begin() + stage,
                         0.5 * (fractions[stage - 1] + fractions[stage]));
        ++backtracks;
        --stage;  // run the inserted stage next
        continue;
      }
      break;
    }
  }
  res.termination = summary.message;
  res.initial_cost = summary.initial_cost;
  res.final_cost = summary.final_cost;
  res.converged = summary.termination_type == ceres::CONVERGENCE;

  // The fitted database.
  res.database = start;
  for (std::size_t f = 0; f < free.size(); ++f) {
    ApplyFreeCoefficient(free[f], b.aero[f].data(), &res.database);
    res.free[f].initial = b.aero[f];
  }
  if (o.tie_yaw_to_pitch) TieYawToPitch(&res.database);
  for (auto& s : shots) s.model.aero = res.database;

  // Residuals, chi-square, statistics, outliers (no loss function: the plain
  // normalised residuals).
  int free_terms = 0;
  for (const auto& f : free) free_terms += static_cast<int>(f.terms.size());
  for (std::size_t s = 0; s < shots.size(); ++s) {
    const auto& shot = shots[s];
    res.shot_ids.push_back(shot.id);
    res.t0_s.push_back(shot.stations[0].t_s);
    Eigen::Matrix<double, 13, 1> x0;
    for (int i = 0; i < kStateSize; ++i) x0[i] = b.states[s][i];
    res.initial_states.push_back(x0);
    ShotResidual functor{&shot,
                         &free,
                         o.tie_yaw_to_pitch,
                         o.integration,
                         static_cast<int>(shot.stations.size()) - 1,
                         RobustLoss{},
                         ShotResidual::NoSettings()};
    std::vector<const double*> params = {b.states[s].data()};
    for (auto& a : b.aero) params.push_back(a.data());
    std::vector<dynamics::QuaternionState<double>> states;
    ShotStatistics st;
    st.id = shot.id;
    if (!functor.Simulate<double>(params.data(), &states)) {
      res.termination += "; replay of shot " + shot.id + " failed";
      res.converged = false;
      res.shots.push_back(st);
      continue;
    }
    for (std::size_t k = 0; k < shot.stations.size(); ++k) {
      const auto& m = shot.stations[k];
      const auto e = dynamics::EulerFromBodyToPlanet<double>(
          dynamics::BodyToPlanet<double, kStateSize>(states[k]));
      const double sim[kChannels] = {states[k][0], states[k][1], states[k][2],
                                     e.phi_rad,    e.theta_rad,  e.psi_rad};
      bool any = false;
      for (int c = 0; c < kChannels; ++c) {
        ResidualRow row{shot.id,    m.station, m.line, c,          m.t_s,
                        m.value[c], sim[c],    0.0,    m.sigma[c], m.present[c]};
        if (m.present[c]) {
          double d = m.value[c] - sim[c];
          if (c >= kPhi) d = std::remainder(d, 2 * M_PI);
          row.residual = d;
          const double z = d / m.sigma[c];
          res.chi_square += z * z;
          ++res.measurements;
          ++st.count[c];
          st.rms[c] += d * d;
          st.max_abs[c] = std::max(st.max_abs[c], std::abs(d));
          if (std::abs(z) > o.outlier_threshold_sigma)
            res.outliers.push_back({shot.id, m.station, m.line, c, z});
          any = true;
        }
        res.residuals.push_back(row);
      }
      st.stations_used += any ? 1 : 0;
    }
    for (int c = 0; c < kChannels; ++c)
      st.rms[c] = st.count[c] ? std::sqrt(st.rms[c] / st.count[c]) : 0.0;
    res.shots.push_back(st);
  }

  // Which parameters the data determine.
  std::vector<double*> order = sp.state_blocks;
  for (double* a : sp.aero_blocks) order.push_back(a);
  std::vector<bool> undetermined;
  if (summary.termination_type != ceres::FAILURE)
    undetermined = UndeterminedColumns(*sp.problem, order);
  if (undetermined.empty()) {  // the Jacobian could not be evaluated: nothing is usable
    res.converged = false;
    res.termination += "; the Jacobian at the end point could not be evaluated";
    res.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return res;
  }
  int determined_count = 0;
  for (bool u : undetermined) determined_count += u ? 0 : 1;
  res.parameters = determined_count;
  res.dof = res.measurements - determined_count;
  res.reduced_chi_square = res.dof > 0 ? res.chi_square / res.dof : 0.0;
  res.sigmas_scaled = o.sigmas_nominal && res.dof > 0;
  // With a robust loss the scale comes from the robustified cost, 2 F / dof, so that
  // a rejected outlier does not inflate every sigma (the loss is inside the
  // residuals, so Ceres' cost F is already the robust one).
  res.scaling_chi_square = o.loss == LossKind::kNone
                               ? res.reduced_chi_square
                               : (res.dof > 0 ? 2.0 * res.final_cost / res.dof : 0.0);
  const double sigma_scale = res.sigmas_scaled ? std::sqrt(res.scaling_chi_square) : 1.0;

  // Covariance (Ceres, dense SVD). Only exactly null directions are dropped: the
  // threshold is on the eigenvalues of the unscaled J^T J, whose spread between a
  // position in metres and a damping coefficient is legitimately ~1e-15 (the
  // singular values of J, ~3e-8 apart, are still far above round-off). Parameters
  // that the data cannot determine are named by the column-scaled analysis above.
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  co.min_reciprocal_condition_number = 1e-24;
  co.apply_loss_function = true;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (double* s : sp.state_blocks) pairs.push_back({s, s});
  for (std::size_t i = 0; i < sp.aero_blocks.size(); ++i)
    for (std::size_t j = i; j < sp.aero_blocks.size(); ++j)
      pairs.push_back({sp.aero_blocks[i], sp.aero_blocks[j]});
  const bool cov_ok = cov.Compute(pairs, sp.problem.get());
  res.usable = res.converged && cov_ok;

  // Aero estimates and correlations.
  std::vector<int> offset;
  int total = 0;
  for (const auto& f : free) {
    offset.push_back(total);
    total += static_cast<int>(f.terms.size());
  }
  Eigen::MatrixXd c_aero = Eigen::MatrixXd::Zero(total, total);
  if (cov_ok) {
    for (std::size_t i = 0; i < free.size(); ++i)
      for (std::size_t j = i; j < free.size(); ++j) {
        const int ni = static_cast<int>(free[i].terms.size()),
                  nj = static_cast<int>(free[j].terms.size());
        Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> blk(ni, nj);
        cov.GetCovarianceBlock(sp.aero_blocks[i], sp.aero_blocks[j], blk.data());
        c_aero.block(offset[i], offset[j], ni, nj) = blk;
        c_aero.block(offset[j], offset[i], nj, ni) = blk.transpose();
      }
  }
  const int state_cols = kStateTangent * static_cast<int>(shots.size());
  for (std::size_t f = 0; f < free.size(); ++f)
    for (std::size_t k = 0; k < free[f].terms.size(); ++k) {
      const int col = state_cols + offset[f] + static_cast<int>(k);
      ParameterEstimate pe;
      pe.name = free[f].Name(k);
      pe.value = b.aero[f][k];
      pe.determined = !undetermined[col];
      pe.sigma = pe.determined && cov_ok
                     ? std::sqrt(std::max(0.0, c_aero(offset[f] + k, offset[f] + k))) * sigma_scale
                     : std::numeric_limits<double>::quiet_NaN();
      if (!pe.determined) res.undetermined.push_back(pe.name);
      res.aero.push_back(pe);
    }
  res.aero_correlation = Eigen::MatrixXd::Identity(total, total);
  for (int i = 0; i < total; ++i)
    for (int j = 0; j < total; ++j) {
      const double d = std::sqrt(c_aero(i, i) * c_aero(j, j));
      if (i != j)
        res.aero_correlation(i, j) = (d > 0 && res.aero[i].determined && res.aero[j].determined)
                                         ? c_aero(i, j) / d
                                         : std::nan("");
    }

  // State estimates (tangent space: 9 Euclidean + 3 attitude).
  for (std::size_t s = 0; s < shots.size(); ++s) {
    Eigen::Matrix<double, kStateTangent, kStateTangent, Eigen::RowMajor> cs;
    cs.setZero();
    if (cov_ok) cov.GetCovarianceMatrixInTangentSpace({sp.state_blocks[s]}, cs.data());
    std::vector<ParameterEstimate> ps;
    for (int k = 0; k < kStateTangent; ++k) {
      const int col = kStateTangent * static_cast<int>(s) + k;
      ParameterEstimate pe;
      pe.name = "shot " + shots[s].id + " " + kStateNames[k];
      pe.value = k < 9 ? b.states[s][k] : 0.0;  // attitude: the tangent offset is 0
      pe.determined = !undetermined[col];
      pe.sigma = pe.determined && cov_ok ? std::sqrt(std::max(0.0, cs(k, k))) * sigma_scale
                                         : std::numeric_limits<double>::quiet_NaN();
      if (!pe.determined) res.undetermined.push_back(pe.name);
      ps.push_back(pe);
    }
    res.states.push_back(ps);
  }
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace aerofit::estimation

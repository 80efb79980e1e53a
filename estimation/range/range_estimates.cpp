// The range fit's estimates: degrees of freedom, the covariance (Ceres: sparse QR, or dense SVD)
// and the reported values, sigmas and correlations; or, when the Jacobian at the
// end point cannot be evaluated, the values reached without them.
#include <cmath>
#include <limits>
#include <memory>

#include "estimation/range/range_stages.hpp"
#include "estimation/toolkit/parallel_for.hpp"
#include "estimation/toolkit/parameter_estimates.hpp"

namespace aerofit::estimation {

namespace {

constexpr const char* kStateNames[kRangeStateTangent] = {
    "x_m",     "y_m",     "z_m",     "u_m_s",          "v_m_s",          "w_m_s",
    "p_rad_s", "q_rad_s", "r_rad_s", "attitude_x_rad", "attitude_y_rad", "attitude_z_rad"};

std::string StateName(const ShotMeasurements& shot, int k) {
  return "shot " + shot.id + " " + kStateNames[k];
}

/// The tangent value of a state parameter: the state's own for position, velocity
/// and rates; 0 for the attitude (the tangent offset from the fitted attitude).
double StateValue(const RangeBlocks& b, std::size_t s, int k) {
  return k < 9 ? b.states[s][k] : 0.0;
}

int TermCount(const std::vector<FreeCoefficient>& free) {
  int total = 0;
  for (const auto& f : free) total += static_cast<int>(f.terms.size());
  return total;
}

}  // namespace

void EstimatesWithoutCovariance(const std::vector<ShotMeasurements>& shots,
                                const std::vector<FreeCoefficient>& free, const RangeBlocks& b,
                                FitResult* res) {
  const double none = kNotComputed;
  for (std::size_t f = 0; f < free.size(); ++f)
    for (std::size_t k = 0; k < free[f].terms.size(); ++k)
      res->aero.push_back(MakeParameterEstimate(free[f].Name(k), b.aero[f][k], none, true, false));
  const int total = TermCount(free);
  res->aero_correlation =
      CorrelationOf(Eigen::MatrixXd::Zero(total, total), std::vector<bool>(total, true));
  for (std::size_t s = 0; s < shots.size(); ++s) {
    std::vector<ParameterEstimate> ps;
    for (int k = 0; k < kRangeStateTangent; ++k)
      ps.push_back(
          MakeParameterEstimate(StateName(shots[s], k), StateValue(b, s, k), none, true, false));
    res->states.push_back(ps);
  }
}

void EstimatesWithCovariance(const std::vector<ShotMeasurements>& shots,
                             const std::vector<FreeCoefficient>& free, const RangeBlocks& b,
                             const RangeStructure& structure, const Identifiability& analysis,
                             const FitOptions& o, StageProblem& sp, FitResult* res) {
  const std::vector<bool>& undetermined = analysis.null;
  int determined_count = 0;
  for (bool u : undetermined) determined_count += u ? 0 : 1;
  res->parameters = determined_count;
  res->parameters_counted = true;
  res->dof = res->measurements - determined_count;
  if (res->dof > 0) {
    res->reduced_chi_square = res->chi_square / res->dof;
  } else if (res->statistics_not_computed.empty()) {
    res->statistics_not_computed = "no degrees of freedom (";
    res->statistics_not_computed.append(std::to_string(res->measurements))
        .append(" measured values, ")
        .append(std::to_string(determined_count))
        .append(" determined parameters)");
  }
  res->sigmas_scaled = o.sigmas_nominal && res->dof > 0;
  // With a robust loss the scale comes from the robustified cost, 2 F / dof, so that
  // a rejected outlier does not inflate every sigma (the loss is inside the
  // residuals, so Ceres' cost F is already the robust one).
  res->scaling_chi_square = o.loss == LossKind::kNone
                                ? res->reduced_chi_square
                                : (res->dof > 0 ? 2.0 * res->final_cost / res->dof : kNotComputed);
  const double sigma_scale = res->sigmas_scaled ? std::sqrt(res->scaling_chi_square) : 1.0;

  // Covariance. Only exactly null directions are dropped. With every column
  // determined (the analysis found no null direction) by sparse QR of the Jacobian
  // (SuiteSparse): the default case's 3,030 x 67 Jacobian in 3 ms, where the dense SVD
  // takes 20 ms (docs/performance.md, "The covariance by sparse QR"). Otherwise, or where
  // QR finds the Jacobian rank-deficient, by dense SVD, with the threshold on the
  // eigenvalues of the unscaled J^T J, whose spread between a position in metres and a
  // damping coefficient is legitimately ~1e-15 (the singular values of J, ~3e-8 apart,
  // are still far above round-off). Parameters that the data cannot determine are
  // named by the column-scaled analysis.
  std::vector<std::pair<const double*, const double*>> pairs;
  for (double* s : sp.state_blocks) pairs.push_back({s, s});
  for (std::size_t i = 0; i < sp.aero_blocks.size(); ++i)
    for (std::size_t j = i; j < sp.aero_blocks.size(); ++j)
      pairs.push_back({sp.aero_blocks[i], sp.aero_blocks[j]});
  const auto covariance = [&](ceres::CovarianceAlgorithmType type) {
    ceres::Covariance::Options co;
    co.algorithm_type = type;
    co.num_threads = ThreadCount(o.threads);
    co.null_space_rank = -1;
    co.min_reciprocal_condition_number = 1e-24;
    co.apply_loss_function = true;
    auto cov = std::make_unique<ceres::Covariance>(co);
    if (!cov->Compute(pairs, sp.problem.get())) cov.reset();
    return cov;
  };
  std::unique_ptr<ceres::Covariance> computed_cov;
  if (determined_count == static_cast<int>(undetermined.size()))
    computed_cov = covariance(ceres::SPARSE_QR);
  if (!computed_cov) computed_cov = covariance(ceres::DENSE_SVD);
  const bool computed = computed_cov != nullptr;
  const ceres::Covariance* cov = computed_cov.get();
  res->usable = res->converged && computed;
  // A covariance at a point that is not the optimum is no covariance: no sigma and
  // no correlation then (flags and numbers agree).
  const bool cov_ok = res->usable;
  if (!res->converged)
    res->covariance_not_computed = "the fit did not converge";
  else if (!computed)
    res->covariance_not_computed =
        "the covariance could not be computed (rank-deficient or singular)";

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
        cov->GetCovarianceBlock(sp.aero_blocks[i], sp.aero_blocks[j], blk.data());
        c_aero.block(offset[i], offset[j], ni, nj) = blk;
        c_aero.block(offset[j], offset[i], nj, ni) = blk.transpose();
      }
  }
  std::vector<bool> determined;
  for (std::size_t f = 0; f < free.size(); ++f)
    for (std::size_t k = 0; k < free[f].terms.size(); ++k) {
      const double sigma =
          std::sqrt(std::max(0.0, c_aero(offset[f] + k, offset[f] + k))) * sigma_scale;
      std::string why;
      if (structure.structural[f])
        why = "roll-only coefficient and no shot measures phi: held at its starting value";
      else if (undetermined[structure.aero_column[f] + static_cast<int>(k)])
        why = "in the null space of the data";
      ParameterEstimate pe =
          MakeParameterEstimate(free[f].Name(k), b.aero[f][k], sigma, why.empty(), cov_ok);
      pe.why_undetermined = why;
      if (!pe.determined) res->undetermined.push_back(pe.name);
      determined.push_back(pe.determined);
      res->aero.push_back(pe);
    }
  res->aero_correlation = CorrelationOf(c_aero, determined);

  // State estimates, in the tangent space of StateChart: position, velocity and rates
  // along the fitted body axes, attitude turns about them. (Not flagged poorly
  // determined: a position or a rate near 0 has no magnitude to judge a sigma by.)
  for (std::size_t s = 0; s < shots.size(); ++s) {
    Eigen::Matrix<double, kRangeStateTangent, kRangeStateTangent, Eigen::RowMajor> cs;
    cs.setZero();
    if (cov_ok) cov->GetCovarianceMatrixInTangentSpace({sp.state_blocks[s]}, cs.data());
    std::vector<ParameterEstimate> ps;
    for (int k = 0; k < kRangeStateTangent; ++k) {
      const int col = kRangeStateTangent * static_cast<int>(s) + k;
      ParameterEstimate pe;
      pe.name = StateName(shots[s], k);
      pe.value = StateValue(b, s, k);
      pe.determined = !undetermined[col];
      if (!pe.determined) pe.why_undetermined = "in the null space of the data";
      if (k == 9 && !structure.shot_measures_roll[s]) {
        pe.determined = false;
        pe.why_undetermined =
            "the roll angle about the shot's axis: no phi measured, so no roll reference; held "
            "at its starting value";
      }
      if (k == 6 && structure.shot_spin_held[s]) {
        pe.determined = false;
        pe.why_undetermined =
            "the spin: no phi measured, held at the given twist's or p0's value (spin:)";
      }
      pe.sigma = pe.determined && cov_ok ? std::sqrt(std::max(0.0, cs(k, k))) * sigma_scale
                                         : std::numeric_limits<double>::quiet_NaN();
      if (!pe.determined) res->undetermined.push_back(pe.name);
      ps.push_back(pe);
    }
    res->states.push_back(ps);
  }
}

}  // namespace aerofit::estimation

// The ballistic-range multiple fit: aero coefficients shared by all shots, each
// shot's initial state its own, fitted by Levenberg-Marquardt (Ceres) to positions
// and attitudes at the stations, with a 1-sigma covariance that says which
// parameters the data cannot determine.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "aerofit/dynamics/aero_database.hpp"
#include "aerofit/dynamics/rk_settings.hpp"
#include "aerofit/estimation/linear/linear_reduction.hpp"
#include "aerofit/estimation/range/measurements.hpp"
#include "aerofit/estimation/toolkit/free_coefficients.hpp"
#include "aerofit/estimation/toolkit/loss_kind.hpp"
#include "aerofit/estimation/toolkit/residual_statistics.hpp"
#include "aerofit/estimation/toolkit/trust_region.hpp"

namespace aerofit::estimation {

/// The value of a statistic that was not computed (the writers print null, an empty
/// cell, "not computed" with the reason beside it).
inline constexpr double kNotComputed = std::numeric_limits<double>::quiet_NaN();

/// Where each shot's starting state comes from.
enum class InitialStateSource {
  /// The linear-theory reduction of the shot (tricyclic fit, velocity decay, roll,
  /// swerve), where it finds an epicyclic motion and flies closer to the data than
  /// the quadratic guess; the quadratic guess otherwise. The default.
  kLinearTheory,
  /// Quadratics through the first `initial_guess_stations` stations.
  kQuadratic,
};

struct FitOptions {
  LossKind loss = LossKind::kNone;
  double loss_scale = 3.0;     // in units of sigma
  bool sigmas_nominal = true;  // scale the covariance by the reduced chi-square
  bool tie_yaw_to_pitch = false;
  /// Integration of each shot. max_steps is kept small: a trial step of the
  /// optimiser far from the data (huge rates) would otherwise integrate for minutes;
  /// past the limit the evaluation fails and Ceres shortens its step.
  dynamics::RungeKuttaSettings integration = [] {
    dynamics::RungeKuttaSettings s;
    s.relative_tolerance = 1e-9;  // ~3e-8 relative state error over 26 cycles (shot_bench)
    s.absolute_tolerance = 1e-12;
    s.max_steps = 20000;
    return s;
  }();
  /// The frame each shot is integrated in: kAuto takes the non-rolling one for a
  /// spinning shell (docs/estimation.md, "The non-rolling frame").
  dynamics::IntegrationFrame frame = dynamics::IntegrationFrame::kAuto;
  int max_iterations = 50;
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-10;
  /// The stages before the last stop early: they only need to bring the last close.
  /// 1e-4 (0.01 % of the cost per iteration): the first stage fits the states with the
  /// aero terms held at their guess, whose misfit no state can remove, and at 1e-6 it
  /// crept on for 34 of the default case's 63 iterations, lowering the cost by 0.04 %;
  /// the end point moved by 1.2e-4 of a sigma (docs/performance.md, issue 24). 1e-2
  /// (a stage stops once an iteration gains less than 1 % of the cost): 4 fewer
  /// iterations again, the end point within 4e-8 of a sigma of 1e-4's.
  double early_stage_function_tolerance = 1e-2;
  int early_stage_max_iterations = 50;
  /// The stages before the last fit by plain least squares, the last with `loss`
  /// (a graduated start, as robust estimators start from the least-squares
  /// solution). The robust loss is applied as sign(r) sqrt(rho(r^2)) per residual
  /// (RobustLoss), and far from the optimum, where the held aero terms leave most
  /// residuals tens of sigmas out, that is |r|-like: Gauss-Newton's model of it is
  /// poor and Levenberg-Marquardt crept (the default case's first stage: 16
  /// iterations, the cost 1 % lower per iteration at the end). Without it the early
  /// stages take 2-4 iterations: the default case 37 -> 15 iterations, the end point
  /// within 1e-7 of a sigma; with 10 or 15 blunders of 30-300 sigma, 2 and 3 of them
  /// on the first stage's arc of each shot, the end points agree within 1.5e-4 of a
  /// sigma (docs/performance.md, "Least squares before the robust loss"). true: every
  /// stage with `loss`.
  bool early_stage_robust_loss = false;
  /// Continuation over the arc: the fraction of each shot's stations fitted in
  /// successive stages. The first stage fits the initial states only (aero held at
  /// its guess); each later stage frees the aero terms its arc determines (1-sigma
  /// within their magnitude), the last stage every term. Short arcs first make the
  /// fit converge from coefficient guesses far off, where fitting all stations at
  /// once would lock onto a wrong phase of the pitching motion.
  std::vector<double> arc_fractions = {0.06, 0.08, 0.12, 0.18, 0.27, 0.4, 0.6, 1.0};
  int initial_guess_stations = 3;
  InitialStateSource initial_state = InitialStateSource::kLinearTheory;
  /// Threads evaluating the shots (Ceres evaluates residual blocks, one per shot, in
  /// parallel; the starting states are reduced in parallel). 0: every core.
  int threads = 0;
  /// Free terms whose start is missing (0) or 50 % off their shots' linear-theory
  /// value start from it (estimation/linear/linear_start.hpp). Needs kLinearTheory. Off by
  /// default: a fit case asks for it (settings.start_from_linear_theory).
  bool coefficients_from_linear_theory = false;
  /// Levenberg-Marquardt by default (the continuation's stages, the basin test and
  /// the campaign were measured with it); a case may ask for dogleg.
  TrustRegion trust_region = TrustRegion::kLevenbergMarquardt;
  double outlier_threshold_sigma = 5.0;  // |residual| / sigma above which a station is listed
  bool progress = false;                 // one line per iteration on stdout
  bool numeric_jacobian = false;         // central differences (benchmark comparison only)
  /// Relative tolerance of the integration in the stages before the last (the last
  /// uses `integration`): early stages only need to get close.
  double early_stage_relative_tolerance = 1e-7;
  /// Relative tolerance of the Jet integration that gives the Jacobian (the
  /// residuals always use `integration`); never tighter than the residuals'. The
  /// Jacobian's relative error is of this order, the optimum moves by about this
  /// fraction of a sigma, and the Jet integration takes about half the steps of
  /// rtol 1e-9 (docs/estimation.md). 0: the same as the residuals.
  double jacobian_relative_tolerance = 1e-6;
};

struct ParameterEstimate {
  std::string name;  // "C_m0_T[1]", "shot 2 u_m_s"
  double value = 0.0;
  double sigma = 0.0;  // 1-sigma (scaled if sigmas are nominal); NaN if undetermined
  /// false only where the information matrix is rank-deficient in this parameter
  /// (structurally, or numerically below the stated threshold): no number then.
  bool determined = true;
  std::string why_undetermined;  // empty when determined (docs/estimation.md)
  /// Determined, with a finite sigma, but 1-sigma > 50 % of |value|: the estimate
  /// and its sigma are reported (to combine tests and plan shots) and flagged.
  bool poorly_determined = false;
};

struct ResidualRow {
  std::string shot;
  int station, line, channel;
  double t_s, measured, simulated, residual, sigma;  // residual = measured - simulated
  bool present;
};

struct ShotStatistics {
  std::string id;
  int stations_used = 0;  // stations with at least one measured channel evaluated
  /// Stations at which the shot was flown at the final parameters (all of them
  /// unless `failure` says why not).
  int stations_evaluated = 0;
  /// Why the shot could not be evaluated at the final parameters (the shot, the
  /// station and channel, the integration's termination); empty when it was.
  std::string failure;
  std::array<ResidualStatistics, kRangeChannels> channels{};  // m or rad
};

/// The statistics of shot `id`'s rows among `rows` (its present values): the fit's,
/// the replay's and the validation's. stations_evaluated and failure are left to
/// the caller.
ShotStatistics ShotStatisticsOf(const std::string& id, const std::vector<ResidualRow>& rows);

struct Outlier {
  std::string shot;
  int station, line, channel;
  double normalized_residual;
};

struct FitResult {
  bool converged = false;
  bool usable = false;      // converged and the covariance computed
  std::string termination;  // Ceres' termination message
  int iterations = 0;       // over all stages (never negative)
  /// Ceres cost (with the loss) of the last stage; NaN when not computed (no
  /// evaluation succeeded), with the reason in cost_not_computed.
  double initial_cost = kNotComputed, final_cost = kNotComputed;
  std::string cost_not_computed;  // empty when the costs are numbers
  /// Sum of squared normalised residuals, no loss; NaN when some shot could not be
  /// evaluated at the final parameters (reason in statistics_not_computed).
  double chi_square = kNotComputed;
  int measurements = 0;  // measured values in the data (every shot, every station)
  /// Determined parameters and dof = measurements - parameters: only when
  /// parameters_counted (the Jacobian at the end point was analysed).
  int parameters = 0, dof = 0;
  bool parameters_counted = false;
  double reduced_chi_square = kNotComputed;  // NaN when not computed
  std::string statistics_not_computed;       // empty when every statistic is a number
  /// What the sigmas were scaled by (squared): the reduced chi-square, or with a
  /// robust loss 2 x (robust cost) / dof.
  double scaling_chi_square = kNotComputed;
  bool sigmas_scaled = false;  // the covariance was scaled by the reduced chi-square
  /// Why there is no covariance (and so no sigma, no correlation); empty when usable.
  std::string covariance_not_computed;
  /// Which shots could not be evaluated at the final parameters, where and why
  /// ("shot shot2 station 7 (line 9) x_m: ..."); empty when all were.
  std::string failure;
  double wall_time_s = 0, residual_time_s = 0, jacobian_time_s = 0, linear_solver_time_s = 0;
  int residual_evaluations = 0, jacobian_evaluations = 0;

  dynamics::AeroDatabase<double> database;  // the starting database with the fit applied
  std::vector<FreeCoefficient> free;        // as fitted (initial = fitted values)
  std::vector<ParameterEstimate> aero;      // one per free term, in block order
  Eigen::MatrixXd aero_correlation;         // aero x aero
  std::vector<std::string> undetermined;    // names of parameters the data cannot see
  std::vector<std::string> shot_ids;
  std::vector<double> t0_s;
  std::vector<Eigen::Matrix<double, 13, 1>> initial_states;  // fitted, at t0
  /// Per shot: integrated in the non-rolling frame (FitOptions::frame), or in the body axes.
  std::vector<bool> non_rolling;
  std::vector<std::vector<ParameterEstimate>> states;  // per shot, 12 tangent params
  std::vector<ShotStatistics> shots;
  std::vector<ResidualRow> residuals;
  std::vector<Outlier> outliers;
  /// The shots' linear-theory reductions (empty with InitialStateSource::kQuadratic),
  /// and the free terms that started from them.
  std::vector<LinearReduction> linear_theory;
  std::vector<std::string> start_notes;
};

/// Fits. `start` is the starting database; the free terms' values in it are
/// replaced by FreeCoefficient::initial before the fit.
FitResult FitRange(const std::vector<ShotMeasurements>& shots,
                   const dynamics::AeroDatabase<double>& start,
                   const std::vector<FreeCoefficient>& free, const FitOptions& options);

}  // namespace aerofit::estimation

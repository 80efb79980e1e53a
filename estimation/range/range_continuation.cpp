// The range fit's continuation over the arc: stage by stage, every shot on a
// growing first part of its stations, the aero terms released as the arc
// determines them (docs/estimation.md, "Arc continuation").
#include <ceres/autodiff_cost_function.h>
#include <ceres/autodiff_manifold.h>

#include <cstdio>

#include "estimation/range/range_stages.hpp"
#include "estimation/range/state_chart.hpp"
#include "estimation/toolkit/job_control.hpp"
#include "estimation/toolkit/parallel_for.hpp"
#include "estimation/toolkit/progress_printer.hpp"
#include "estimation/toolkit/solver_totals.hpp"
#include "estimation/toolkit/term_bounds.hpp"
#include "estimation/toolkit/trust_region_options.hpp"

namespace aerofit::estimation {

namespace {

/// The continuation's release rule: a held aero term is released once its 1-sigma on
/// the current arc is within this multiple of its magnitude (the larger of its
/// starting and its current value), i.e. once its 2-sigma interval no longer spans
/// the term itself (docs/estimation.md, "Arc continuation").
constexpr double kUndeterminedSigmaRatio = 0.5;

/// Per aero block and term: held at its current value in a stage.
using TermMask = std::vector<std::vector<bool>>;

TermMask MaskOf(const std::vector<FreeCoefficient>& free, bool value) {
  TermMask m;
  for (const auto& f : free) m.emplace_back(f.terms.size(), value);
  return m;
}

// The magnitude an aero term's sigma is judged against: the larger of its starting
// and its current value (0: no magnitude known).
double TermScale(const FreeCoefficient& f, std::size_t k, double value) {
  return std::max(std::abs(f.initial[k]), std::abs(value));
}

/// The problem of one continuation stage: every shot on the first `fraction` of its
/// stations; the aero terms marked in `held` are held at their current values. The
/// Jacobians are integrated over the first `next_fraction` (the next stage's arc; no
/// longer than `fraction` in the last stage), so that the one the stage ends at also
/// serves the next stage's start (ShotCostFunction).
StageProblem BuildProblem(const std::vector<ShotMeasurements>& shots,
                          const std::vector<FreeCoefficient>& free, const FitOptions& o,
                          double fraction, double next_fraction, const TermMask& held,
                          bool last_stage, RangeBlocks* b) {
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
  if (b->memos.size() != shots.size()) {
    b->memos.clear();
    for (std::size_t s = 0; s < shots.size(); ++s)
      b->memos.push_back(std::make_shared<JacobianMemo>());
  }
  for (std::size_t s = 0; s < shots.size(); ++s) {
    const int stations = static_cast<int>(shots[s].stations.size());
    const int last = LastStationOfArc(stations, fraction);
    const int lookahead = LastStationOfArc(stations, std::max(fraction, next_fraction));
    std::vector<double*> blocks = {b->states[s].data()};
    for (double* a : sp.aero_blocks) blocks.push_back(a);
    // The robust loss is applied per residual inside the functor (see RobustLoss).
    sp.problem->AddResidualBlock(
        ShotResidual::Create(&shots[s], &free, o.tie_yaw_to_pitch, integration, last,
                             o.numeric_jacobian, StageLoss(o, last_stage), jacobian_integration,
                             shots[s].non_rolling, b->memos[s], lookahead),
        nullptr, blocks);
    const GivenSpin& spin = shots[s].spin;
    const bool twist = spin.source == GivenSpin::Source::kTwist;
    sp.problem->SetManifold(
        b->states[s].data(),
        new ceres::AutoDiffManifold<StateChart, kRangeStateSize, kRangeStateTangent>(
            new StateChart{!MeasuresRoll(shots[s]), SpinHeld(shots[s]) && !twist,
                           SpinHeld(shots[s]) && twist ? spin.spin_per_m : 0.0}));
    if (SpinPrior(shots[s])) {
      // The prior's sigma a fraction of p0 at the starting speed.
      const double p0 =
          std::abs(spin.P0(Eigen::Map<const Eigen::Vector3d>(&b->states[s][3]).norm()));
      sp.problem->AddResidualBlock(
          new ceres::AutoDiffCostFunction<SpinPriorResidual, 1, kRangeStateSize>(
              new SpinPriorResidual{twist ? spin.spin_per_m : 0.0, spin.p0_rad_s,
                                    spin.sigma_fraction * p0}),
          nullptr, b->states[s].data());
    }
    sp.state_blocks.push_back(b->states[s].data());
  }
  for (std::size_t f = 0; f < free.size(); ++f) {
    double* a = sp.aero_blocks[f];
    const int n = static_cast<int>(free[f].terms.size());
    std::vector<int> constant;
    for (int k = 0; k < n; ++k)
      if (held[f][k]) constant.push_back(k);
    if (static_cast<int>(constant.size()) == n) {
      sp.problem->SetParameterBlockConstant(a);
      continue;
    }
    if (!constant.empty()) sp.problem->SetManifold(a, new ceres::SubsetManifold(n, constant));
    for (int k = 0; k < n; ++k) {
      if (held[f][k]) continue;
      if (std::isfinite(free[f].lower[k]))
        sp.problem->SetParameterLowerBound(a, k, free[f].lower[k]);
      if (std::isfinite(free[f].upper[k]))
        sp.problem->SetParameterUpperBound(a, k, free[f].upper[k]);
    }
  }
  return sp;
}

}  // namespace

StageProblem RunContinuation(const std::vector<ShotMeasurements>& shots,
                             const std::vector<FreeCoefficient>& free,
                             const RangeStructure& structure, const FitOptions& o,
                             RangeBlocks* blocks, ceres::Solver::Summary* summary, FitResult* res) {
  const int threads = ThreadCount(o.threads);
  const std::vector<bool>& structural = structure.structural;
  TermMask structural_mask = MaskOf(free, false);
  for (std::size_t f = 0; f < free.size(); ++f)
    structural_mask[f].assign(free[f].terms.size(), structural[f]);
  RangeBlocks& b = *blocks;
  StageProblem sp;
  // The arc schedule; a stage whose start cannot even be integrated (the previous,
  // shorter arc left the parameters where the longer one diverges) gets a stage
  // half-way in between first, at most a few times.
  std::vector<double> fractions = o.arc_fractions;
  int backtracks = 0;
  // Aero terms released so far. Before the last stage a term is released only once
  // the arc determines it (its sigma on that arc within kUndeterminedSigmaRatio of
  // its magnitude): Levenberg-Marquardt scales its damping by each parameter's own
  // curvature, so a term a short arc hardly sees (a damping derivative over two
  // pitch cycles) would take steps of hundreds of times its size, to where the next,
  // longer arc cannot be integrated. The last stage frees every term.
  TermMask released = MaskOf(free, false);
  for (std::size_t stage = 0; stage < fractions.size(); ++stage) {
    const bool last_stage = stage + 1 == fractions.size();
    const bool states_only = stage == 0 && !last_stage;
    TermMask held = MaskOf(free, true);
    if (last_stage) {
      held = structural_mask;
    } else if (!states_only) {
      bool pending = false;
      for (std::size_t f = 0; f < free.size(); ++f)
        for (std::size_t k = 0; k < free[f].terms.size(); ++k)
          pending = pending || (!structural[f] && !released[f][k]);
      // The arc's view of every term, all of them free.
      StageProblem trial = BuildProblem(shots, free, o, fractions[stage], fractions[stage + 1],
                                        structural_mask, false, &b);
      const Identifiability an =
          pending ? AnalyseJacobian(*trial.problem, AnalysisOrder(trial, structure), nullptr, false,
                                    threads)
                  : Identifiability{};
      for (std::size_t f = 0; f < free.size(); ++f)
        for (std::size_t k = 0; k < free[f].terms.size() && an.ok && !structural[f]; ++k) {
          const double sigma = an.sigma[structure.aero_column[f] + k];
          const double scale = TermScale(free[f], k, b.aero[f][k]);
          if (scale > 0 && sigma <= kUndeterminedSigmaRatio * scale) released[f][k] = true;
        }
      for (std::size_t f = 0; f < free.size(); ++f)
        for (std::size_t k = 0; k < free[f].terms.size(); ++k)
          held[f][k] = structural[f] || !released[f][k];
    }
    sp = BuildProblem(shots, free, o, fractions[stage],
                      last_stage ? fractions[stage] : fractions[stage + 1], held, last_stage, &b);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = last_stage ? o.max_iterations : o.early_stage_max_iterations;
    so.function_tolerance = last_stage ? o.function_tolerance : o.early_stage_function_tolerance;
    so.gradient_tolerance = o.gradient_tolerance;
    so.parameter_tolerance = o.parameter_tolerance;
    so.num_threads = threads;
    so.logging_type = ceres::SILENT;
    ApplyTrustRegion(o.trust_region, &so);
    char label[64];
    std::snprintf(label, sizeof label, "stage %zu (%3.0f%%)", stage + 1, 100 * fractions[stage]);
    ProgressPrinter printer(label);
    if (o.progress) {
      std::string names;
      for (std::size_t f = 0; f < free.size(); ++f)
        for (std::size_t k = 0; k < free[f].terms.size(); ++k)
          if (held[f][k]) names += " " + free[f].Name(k);
      if (!names.empty())
        std::printf("  %-14s held:%s\n", label, states_only ? " all aero terms" : names.c_str());
      so.callbacks.push_back(&printer);
      so.update_state_every_iteration = false;
    }
    ThrowIfCancelled();  // before a stage, not only after it
    JobControlCallback control(label);
    so.callbacks.push_back(&control);
    ceres::Solve(so, sp.problem.get(), summary);
    ThrowIfCancelled();
    AddSolverSummary(*summary, res);
    if (summary->termination_type == ceres::FAILURE) {
      const bool at_start = summary->iterations.size() <= 1;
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
  return sp;
}

}  // namespace aerofit::estimation

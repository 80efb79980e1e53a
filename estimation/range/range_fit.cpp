// The range multiple fit as a sequence of its stages (estimation/range/range_stages.hpp).
#include "aerofit/estimation/range/range_fit.hpp"

#include <chrono>

#include "estimation/range/range_stages.hpp"
#include "estimation/toolkit/parallel_for.hpp"

namespace aerofit::estimation {

namespace {

/// Why the end point has no analysis of its Jacobian (and so no covariance).
std::string WhyNoAnalysis(const ceres::Solver::Summary& summary, const FitResult& res,
                          bool shots_failed) {
  if (shots_failed) return res.statistics_not_computed;
  if (summary.termination_type == ceres::FAILURE)
    return "the solver failed (" + summary.message + ")";
  return "the Jacobian at the end point could not be evaluated";
}

}  // namespace

FitResult FitRange(const std::vector<ShotMeasurements>& shots_in,
                   const dynamics::AeroDatabase<double>& start,
                   const std::vector<FreeCoefficient>& free_in, const FitOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  FitResult res;
  RangeStart s = StartShots(shots_in, start, free_in, o, &res);
  const RangeStructure structure = StructureOf(s.shots, s.free);

  ceres::Solver::Summary summary;
  StageProblem end = RunContinuation(s.shots, s.free, structure, o, &s.blocks, &summary, &res);
  res.termination = summary.message;
  res.converged = summary.termination_type == ceres::CONVERGENCE;
  // Ceres leaves its costs at -1 when no evaluation succeeded.
  if (!summary.iterations.empty() && summary.initial_cost >= 0 && summary.final_cost >= 0) {
    res.initial_cost = summary.initial_cost;
    res.final_cost = summary.final_cost;
  } else {
    res.cost_not_computed = "no evaluation succeeded in the last stage (" + summary.message + ")";
  }

  // The fitted database.
  res.database = start;
  for (std::size_t f = 0; f < s.free.size(); ++f) {
    ApplyFreeCoefficient(s.free[f], s.blocks.aero[f].data(), &res.database);
    res.free[f].initial = s.blocks.aero[f];
  }
  if (o.tie_yaw_to_pitch) TieYawToPitch(&res.database);
  for (auto& shot : s.shots) shot.model.aero = res.database;

  const std::vector<std::string> failed = EvaluateAtFit(s.shots, s.free, s.blocks, o, &res);

  // Which parameters the data determine.
  Identifiability analysis;
  if (summary.termination_type != ceres::FAILURE && failed.empty())
    analysis = AnalyseJacobian(*end.problem, AnalysisOrder(end, structure), nullptr, false,
                               ThreadCount(o.threads));
  if (analysis.ok) {
    EstimatesWithCovariance(s.shots, s.free, s.blocks, structure, analysis, o, end, &res);
  } else {  // the Jacobian could not be evaluated: nothing is usable
    res.converged = false;
    const std::string why = WhyNoAnalysis(summary, res, !failed.empty());
    if (failed.empty() && summary.termination_type != ceres::FAILURE)
      res.termination += "; the Jacobian at the end point could not be evaluated";
    if (res.statistics_not_computed.empty()) res.statistics_not_computed = why;
    res.covariance_not_computed = why;
    EstimatesWithoutCovariance(s.shots, s.free, s.blocks, &res);
  }
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace aerofit::estimation

// The stages of the range multiple fit (estimation/range/range_fit.cpp reads as their
// sequence): the shots' start, the arc continuation, the evaluation at the fitted
// parameters, and the estimates with or without a covariance. Internal to the
// estimation library.
#pragma once

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "aerofit/estimation/range/range_fit.hpp"
#include "estimation/range/shot_residual.hpp"
#include "estimation/toolkit/identifiability.hpp"

namespace aerofit::estimation {

inline constexpr int kRangeStateSize = dynamics::kQuaternionStateSize;
inline constexpr int kRangeStateTangent = 12;

/// The loss of FitOptions, applied residual by residual in ShotResidual.
inline RobustLoss MakeLoss(const FitOptions& o) {
  RobustLoss l;
  l.scale = o.loss_scale;
  l.kind = o.loss;
  return l;
}

/// The loss of a continuation stage: the case's in the last, plain least squares in
/// the stages before it unless early_stage_robust_loss (FitOptions).
inline RobustLoss StageLoss(const FitOptions& o, bool last_stage) {
  return last_stage || o.early_stage_robust_loss ? MakeLoss(o) : RobustLoss{};
}

/// The last station of a shot's first `fraction` of `stations`.
inline int LastStationOfArc(int stations, double fraction) {
  // At least 6 stations: 13 state parameters need ~30 measured values.
  const int n = static_cast<int>(std::ceil(fraction * stations));
  return std::min(stations, std::max(n, std::min(stations, 6))) - 1;
}

/// Whether a shot measures phi at any station.
inline bool MeasuresRoll(const ShotMeasurements& shot) {
  for (const auto& m : shot.stations)
    if (m.present[kRangePhi]) return true;
  return false;
}

/// A roll-less shot's spin held, or with a prior: the given spin (ShotMeasurements::
/// spin, resolved to p0 by StartShots) is used only where no phi is measured (where
/// phi is, the roll determines p).
inline bool SpinHeld(const ShotMeasurements& shot) {
  return shot.spin.Held() && !MeasuresRoll(shot);
}
inline bool SpinPrior(const ShotMeasurements& shot) {
  return shot.spin.Given() && !shot.spin.Held() && !MeasuresRoll(shot);
}

/// The spin prior's residual on a shot's state block: (p - p0) / sigma, or for a
/// twist (p - spin_per_m |v|) / sigma.
struct SpinPriorResidual {
  double spin_per_m, p0_rad_s, sigma_rad_s;
  template <typename T>
  bool operator()(const T* const x, T* r) const {
    const T p0 = spin_per_m != 0.0 ? T(spin_per_m) * sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5])
                                   : T(p0_rad_s);
    r[0] = (x[6] - p0) / T(sigma_rad_s);
    return true;
  }
};

/// The parameter blocks: each shot's state, each free curve's terms.
struct RangeBlocks {
  std::vector<std::array<double, kRangeStateSize>> states;
  std::vector<std::vector<double>> aero;
  /// Per shot, the last Jacobian its cost evaluated (ShotCostFunction), shared by the
  /// stages' problems; made by the first BuildProblem.
  std::vector<std::shared_ptr<JacobianMemo>> memos;
};

/// What the fit starts from: the shots flying the starting database (their free
/// terms overwritten by the blocks in every evaluation), the free terms (some
/// possibly started from linear theory) and the blocks at their starting values.
struct RangeStart {
  std::vector<ShotMeasurements> shots;
  std::vector<FreeCoefficient> free;
  RangeBlocks blocks;
};

/// Linear theory first, as ranges reduce a shot: every shot's reduction (in
/// parallel), the free terms whose start is missing or 50 % off from them, then each
/// shot's starting state (docs/estimation.md, "Initial states and convergence").
/// Records the reductions, the start notes and the free terms in `res`.
RangeStart StartShots(const std::vector<ShotMeasurements>& shots,
                      const dynamics::AeroDatabase<double>& start,
                      const std::vector<FreeCoefficient>& free, const FitOptions& o,
                      FitResult* res);

/// Which terms the data can see at all. Roll-only coefficients (C_lp, C_l0_T, C_l)
/// act on the roll rate alone, and the data see the roll rate directly only through
/// phi. When no shot measures phi they are seen only through weak couplings
/// (gyroscopic, a CM offset), and worse, only multiplied by a roll rate the data
/// hardly fix: held at their starting values throughout, and reported undetermined.
struct RangeStructure {
  std::vector<bool> structural;  // per free curve: held, and undetermined
  /// The curve's first tangent column in the analysis (-1 when structural): every
  /// shot's 12 state columns first, then the curves not held structurally.
  std::vector<int> aero_column;
  std::vector<bool> shot_measures_roll;
  /// Per shot: no phi measured and its given spin held (ShotMeasurements::spin).
  std::vector<bool> shot_spin_held;
};
RangeStructure StructureOf(const std::vector<ShotMeasurements>& shots,
                           const std::vector<FreeCoefficient>& free);

/// The problem of one stage: its Ceres problem and the blocks in it.
struct StageProblem {
  std::unique_ptr<ceres::Problem> problem;
  std::vector<double*> state_blocks, aero_blocks;
};

/// The blocks of `p` in the analysis's column order (RangeStructure::aero_column).
std::vector<double*> AnalysisOrder(const StageProblem& p, const RangeStructure& structure);

/// The continuation over the arc (FitOptions::arc_fractions) from `blocks`, which it
/// moves to the end point. Adds every solve to `res`'s totals. Returns the last
/// stage's problem (at the end point) and sets `summary` to its solve.
StageProblem RunContinuation(const std::vector<ShotMeasurements>& shots,
                             const std::vector<FreeCoefficient>& free,
                             const RangeStructure& structure, const FitOptions& o,
                             RangeBlocks* blocks, ceres::Solver::Summary* summary, FitResult* res);

/// Flies every shot at the fitted parameters (no loss function: the plain
/// normalised residuals): the residual rows, the chi-square, each shot's statistics,
/// the outliers, and which shots could not be evaluated and why. Returns the ids of
/// those shots.
std::vector<std::string> EvaluateAtFit(const std::vector<ShotMeasurements>& shots,
                                       const std::vector<FreeCoefficient>& free,
                                       const RangeBlocks& blocks, const FitOptions& o,
                                       FitResult* res);

/// The estimates without a covariance (the Jacobian at the end point could not be
/// evaluated): the values reached, no sigma, no correlation; `why` says why.
void EstimatesWithoutCovariance(const std::vector<ShotMeasurements>& shots,
                                const std::vector<FreeCoefficient>& free, const RangeBlocks& blocks,
                                FitResult* res);

/// Degrees of freedom, the covariance (Ceres, dense SVD), the aero and state
/// estimates and the aero correlations, from the end point's problem and the
/// analysis of its Jacobian.
void EstimatesWithCovariance(const std::vector<ShotMeasurements>& shots,
                             const std::vector<FreeCoefficient>& free, const RangeBlocks& blocks,
                             const RangeStructure& structure, const Identifiability& analysis,
                             const FitOptions& o, StageProblem& end, FitResult* res);

}  // namespace aerofit::estimation

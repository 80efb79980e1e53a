// The residual block of one range shot (a Ceres functor, as in Ceres' examples/):
// integrate the 6-DOF model from the shot's first station through every measured
// station time and return (measured - simulated) / sigma per channel and station.
//
// Parameter blocks: [0] the shot's state at its first station (dim 13: X_P, Y_P,
// Z_P, u, v, w, p, q, r, e1..e4, see aerofit/dynamics/state.hpp; the Euler parameters live
// on a quaternion manifold), [1..] one block per free aero coefficient (shared by
// all shots: the multiple fit). Missing channels give a zero residual, so the
// residual count is fixed per shot.
#pragma once

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

#include "aerofit/estimation/range/measurements.hpp"
#include "aerofit/estimation/toolkit/free_coefficients.hpp"
#include "aerofit/estimation/toolkit/loss_kind.hpp"
#include "dynamics/equations_of_motion.hpp"
#include "dynamics/propagate.hpp"
#include "estimation/range/shot_flight.hpp"
#include "estimation/toolkit/angle_wrap.hpp"

namespace aerofit::estimation {

/// A robust loss applied residual by residual inside the functor. (A Ceres
/// LossFunction on this block would act on the whole shot's squared norm at once and
/// so reject nothing.) The residual r becomes sign(r) sqrt(rho(r^2)), whose square
/// is rho: Huber rho(s) = s for s <= a^2, 2 a sqrt(s) - a^2 beyond; Cauchy
/// rho(s) = a^2 log(1 + s / a^2). Both have slope 1 at r = 0.
struct RobustLoss {
  LossKind kind = LossKind::kNone;
  double scale = 3.0;  // a, in units of sigma

  template <typename T>
  T Apply(const T& r) const {
    const double rs = dynamics::ScalarPart(r), a = scale;
    const double sign = rs < 0 ? -1.0 : 1.0;
    switch (kind) {
      case LossKind::kNone:
        return r;
      case LossKind::kHuber:
        if (std::abs(rs) <= a) return r;
        return sign * sqrt(2.0 * a * (sign * r) - a * a);
      case LossKind::kCauchy:
        if (std::abs(rs) < 1e-8 * a) return r;  // rho ~ s there; avoids sqrt'(0)
        return sign * a * sqrt(log(1.0 + r * r / (a * a)));
    }
    return r;
  }
};

/// Whether a shot's aerodynamics and inertia are those of a body of revolution,
/// so that its equations in the non-rolling frame do not depend on the roll angle
/// (docs/model.md, "The non-rolling frame"): I_yy = I_zz (to 1e-9) without products
/// of inertia, no motor (its thrust line may be misaligned), the axisymmetric static
/// model, no pure body-rate terms, equal pitch and yaw lengths, and damping terms
/// (if any) with McCoy's aeroballistic rates and the yaw term tied to the pitch term.
inline bool RollInvariant(const dynamics::VehicleModel<double>& model, bool tie_yaw_to_pitch) {
  const dynamics::MassProperties& m = model.body.properties;
  const bool revolution = std::abs(m.iyy_kg_m2 - m.izz_kg_m2) <= 1e-9 * m.iyy_kg_m2 &&
                          m.ixy_kg_m2 == 0.0 && m.ixz_kg_m2 == 0.0 && m.iyz_kg_m2 == 0.0;
  const auto& a = model.aero;
  const bool damping = !a.c_m_q_plus_alpha_dot.IsZero() || !a.c_n_r_minus_beta_dot.IsZero();
  return revolution && !model.motor && a.static_model == dynamics::StaticModel::kAxisymmetric &&
         a.c_mq.IsZero() && a.c_nr.IsZero() && a.pitch_length_m == a.yaw_length_m &&
         (!damping ||
          (a.damping_rates == dynamics::DampingRates::kAeroballistic && tie_yaw_to_pitch));
}

/// Whether a shot is flown in the non-rolling frame (FitOptions::frame): kAuto takes
/// it for a roll-invariant body (RollInvariant) that rolls more than
/// kNonRollingRevolutions between its first and last stations at its starting spin
/// `p0_rad_s`. (For any other body the frame is exact but saves nothing.)
inline bool FliesNonRolling(const ShotMeasurements& shot, double p0_rad_s,
                            dynamics::IntegrationFrame frame, bool tie_yaw_to_pitch) {
  if (frame != dynamics::IntegrationFrame::kAuto)
    return frame == dynamics::IntegrationFrame::kNonRolling;
  if (!RollInvariant(shot.model, tie_yaw_to_pitch) || shot.stations.size() < 2) return false;
  const double arc_s = shot.stations.back().t_s - shot.stations.front().t_s;
  return std::abs(p0_rad_s) * arc_s > 2.0 * M_PI * dynamics::kNonRollingRevolutions;
}

class ShotCostFunction;
struct JacobianMemo;

struct ShotResidual {
  const ShotMeasurements* shot;
  const std::vector<FreeCoefficient>* free;
  bool tie_yaw_to_pitch;
  dynamics::RungeKuttaSettings integration;  // residuals (double)
  int last_station;                          // the arc fitted: stations [0, last_station]
  RobustLoss loss;
  /// The Jacobian's integration (Jet): the derivative needs a few digits, not the
  /// residual's ten, and a looser tolerance means fewer steps under Jets, the cost
  /// of the fit. Unset (rtol 0) = `integration`. See ShotCostFunction.
  dynamics::RungeKuttaSettings jacobian_integration = NoSettings();
  /// Integrate in the non-rolling frame (RangeFitOptions::frame).
  bool non_rolling = false;

  static dynamics::RungeKuttaSettings NoSettings() {
    dynamics::RungeKuttaSettings s;
    s.relative_tolerance = 0.0;
    return s;
  }
  bool SplitTolerance() const { return jacobian_integration.relative_tolerance > 0.0; }

  int NumResiduals() const { return (last_station + 1) * kRangeChannels; }

  /// Simulated states at the stations [0, last_station], in T.
  template <typename T>
  bool Simulate(T const* const* p, std::vector<dynamics::QuaternionState<T>>* states) const {
    dynamics::VehicleModel<T> model = shot->model.template cast<T>();
    for (std::size_t b = 0; b < free->size(); ++b)
      ApplyFreeCoefficient((*free)[b], p[1 + b], &model.aero);
    if (tie_yaw_to_pitch) TieYawToPitch(&model.aero);

    dynamics::QuaternionState<T> x0;
    for (int i = 0; i < dynamics::kQuaternionStateSize; ++i) x0[i] = p[0][i];
    const double t0 = shot->stations[0].t_s;
    dynamics::OutputPlan plan;
    plan.stop_at_ground = false;
    plan.t_end_s = shot->stations[last_station].t_s;
    for (int k = 0; k <= last_station; ++k) plan.times_s.push_back(shot->stations[k].t_s);
    plan.reserve_samples = plan.times_s.size() + 1;  // every station and the end
    const bool jet = !std::is_same_v<T, double>;
    const dynamics::RungeKuttaSettings& settings =
        (jet && SplitTolerance()) ? jacobian_integration : integration;
    const auto traj = FlyShot<T>(model, settings, t0, x0, plan, non_rolling);
    if (traj.status != dynamics::IntegrationStatus::kOk) return false;
    states->clear();
    states->reserve(static_cast<std::size_t>(last_station) + 1);
    for (const auto& s : traj.samples)
      if (s.kind == dynamics::SampleKind::kTime) states->push_back(s.x);
    return static_cast<int>(states->size()) == last_station + 1;
  }

  template <typename T>
  bool operator()(T const* const* p, T* residual) const {
    std::vector<dynamics::QuaternionState<T>> states;
    if (!Simulate(p, &states)) return false;
    for (int k = 0; k <= last_station; ++k) {
      const StationMeasurement& m = shot->stations[k];
      const dynamics::QuaternionState<T>& x = states[k];
      const auto e = dynamics::EulerFromBodyToPlanet<T>(
          dynamics::BodyToPlanet<T, dynamics::kQuaternionStateSize>(x));
      const T sim[kRangeChannels] = {x[0], x[1], x[2], e.phi_rad, e.theta_rad, e.psi_rad};
      for (int c = 0; c < kRangeChannels; ++c) {
        T& r = residual[k * kRangeChannels + c];
        if (!m.present[c]) {
          r = T(0);
          continue;
        }
        T d = T(m.value[c]) - sim[c];
        if (c >= kRangePhi) d = WrappedAngleDifference(d);
        r = loss.Apply(T(d / m.sigma[c]));
      }
    }
    return true;
  }

  /// \param[in] numeric  central finite differences instead of autodiff (for
  ///            comparison only: slower and less accurate).
  /// \param[in] jacobian_integration  the Jet integration's settings (rtol 0: the
  ///            same as `integration`); see ShotCostFunction.
  /// \param[in] lookahead_last_station  with a memo and split tolerances, the last
  ///            station of a longer arc to integrate the Jacobian over (the next
  ///            continuation stage's); -1 or not beyond `last_station`: none.
  static ceres::CostFunction* Create(
      const ShotMeasurements* shot, const std::vector<FreeCoefficient>* free, bool tie_yaw_to_pitch,
      const dynamics::RungeKuttaSettings& integration, int last_station, bool numeric = false,
      RobustLoss loss = {}, const dynamics::RungeKuttaSettings& jacobian_integration = NoSettings(),
      bool non_rolling = false, std::shared_ptr<JacobianMemo> memo = nullptr,
      int lookahead_last_station = -1);
};

/// Where a memo's numbers were evaluated: the parameters, block after block, the
/// arc integrated (its last station) and the integration's relative tolerance. A memo
/// serves a request only at bitwise the same point and tolerance.
struct MemoPoint {
  std::vector<double> at;
  int last_station = -1;
  double relative_tolerance = 0.0;
};

/// The last Jacobian and the last residuals a shot's cost evaluated, and where, both
/// before the robust loss (ShotCostFunction applies it), so that a stage fitted by
/// least squares and the last, robust stage share them. Shared by the cost functions
/// of one shot across the stages' problems; each shot's block is evaluated by one
/// thread at a time, so it needs no lock. Where the range fit asks for the same
/// numbers twice (docs/performance.md, "The default range fit"):
/// - each continuation stage's release analysis and the stage's first iteration (the
///   same arc, the same point), the end point's analysis and the covariance after it;
/// - the Jacobian an early stage ends at and the next stage's first: an early stage
///   integrates its Jacobians over the next stage's arc (ShotCostFunction), and a
///   Jacobian over an arc serves every shorter one at the same point;
/// - a candidate step's cost and, when the step is taken, the Jacobian's residuals at
///   that same point.
struct JacobianMemo {
  MemoPoint jacobian_point;  // last_station: the arc the Jets were integrated over
  /// Per block, row-major: (jacobian_point.last_station + 1) * kRangeChannels rows;
  /// empty where the block's Jacobian is not held.
  std::vector<std::vector<double>> jacobians;
  bool Holds(std::size_t block) const {
    return block < jacobians.size() && !jacobians[block].empty();
  }
  /// The last two residual evaluations, the one used less recently overwritten: a
  /// candidate step's, and that of the point before it, whose Jacobian the end
  /// point's analysis asks for again when the last candidate was not taken.
  std::array<MemoPoint, 2> residual_points;
  std::array<std::vector<double>, 2> residuals;
  int recent = 0;  // the slot used last
};

/// The shot's cost with the residuals and the Jacobian integrated at their own
/// tolerances: the residuals always come from a double integration at
/// ShotResidual::integration; the Jacobian is the autodiff derivative of the same
/// model integrated (in Jets) at ShotResidual::jacobian_integration. The Jacobian is
/// thus the exact derivative of a slightly coarser discretisation, as CVODES'
/// forward sensitivities are of theirs: its relative error is of the order of that
/// tolerance (shot_residual_jacobian_test), which moves an optimum by that fraction
/// of a sigma at most, while the Jet integration, the cost of the fit, takes about
/// half the steps (docs/estimation.md).
///
/// Both are evaluated before the robust loss, which is applied here, residual by
/// residual (RobustLoss: r' = L(r), dr'/dp = L'(r) dr/dp, with r the double
/// integration's). With a memo, numbers asked for again at the same point are copied,
/// not integrated again (JacobianMemo); and with a `lookahead` arc longer than the
/// cost's own (an early continuation stage given the next stage's arc), a Jacobian
/// is integrated over the lookahead arc and its first rows taken, so that the one an
/// early stage ends at is the next stage's first (its analysis's and its first
/// iteration's): the longer Jets cost the arcs' ratio, and the next arc's Jacobian at
/// that point is not integrated again. Where the longer arc cannot be integrated the
/// cost falls back to its own, and stays there.
class ShotCostFunction final : public ceres::CostFunction {
 public:
  /// `residual`: the double residuals on the cost's own arc, without a loss;
  /// `autodiff`: the Jet autodiff over the same arc (of a functor without a loss);
  /// `lookahead`: null, or the same over a longer arc. Takes ownership of all three.
  ShotCostFunction(std::unique_ptr<ShotResidual> residual, ceres::CostFunction* autodiff,
                   ceres::CostFunction* lookahead, RobustLoss loss,
                   std::shared_ptr<JacobianMemo> memo = nullptr);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const std::vector<int32_t>& Sizes() const { return parameter_block_sizes(); }
  bool SamePoint(const MemoPoint& m, double const* const* parameters) const;
  void Keep(double const* const* parameters, int last_station, double relative_tolerance,
            MemoPoint* m) const;
  /// The residuals before the loss, from the memo or integrated (and kept).
  bool RawResiduals(double const* const* parameters, double* raw) const;
  /// The Jacobian's rows before the loss into the requested blocks of `jacobians`.
  bool RawJacobians(double const* const* parameters, double** jacobians) const;
  /// Evaluates `cost` (over its arc) into the memo; every block where that adds no
  /// Jet pass, so that the next stage's analysis (every term free) is served too.
  bool JacobiansIntoMemo(const ceres::CostFunction& cost, int last_station,
                         double const* const* parameters, double** jacobians) const;

  std::unique_ptr<ShotResidual> residual_;
  std::unique_ptr<ceres::CostFunction> autodiff_, lookahead_;
  int lookahead_last_station_ = -1;
  RobustLoss loss_;
  std::shared_ptr<JacobianMemo> memo_;
  mutable bool lookahead_failed_ = false;
};

}  // namespace aerofit::estimation

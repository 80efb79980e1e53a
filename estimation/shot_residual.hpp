// The residual block of one range shot (a Ceres functor, as in Ceres' examples/):
// integrate the 6-DOF model from the shot's first station through every measured
// station time and return (measured - simulated) / sigma per channel and station.
//
// Parameter blocks: [0] the shot's state at its first station (dim 13: X_P, Y_P,
// Z_P, u, v, w, p, q, r, e1..e4, see dynamics/state.hpp; the Euler parameters live
// on a quaternion manifold), [1..] one block per free aero coefficient (shared by
// all shots: the multiple fit). Missing channels give a zero residual, so the
// residual count is fixed per shot.
#pragma once

#include <ceres/ceres.h>

#include <cmath>
#include <memory>
#include <type_traits>
#include <vector>

#include "dynamics/dop853.hpp"
#include "dynamics/equations_of_motion.hpp"
#include "dynamics/propagate.hpp"
#include "estimation/angle_wrap.hpp"
#include "estimation/free_coefficients.hpp"
#include "estimation/loss_kind.hpp"
#include "estimation/measurements.hpp"

namespace aerofit::estimation {

/// Jet width of the dynamic autodiff: one pass for up to 24 parameters per shot
/// (13 state + 11 aero).
inline constexpr int kResidualStride = 24;

template <typename T>
struct ModelRhs {
  const dynamics::VehicleModel<T>* model;
  bool operator()(double t_s, const dynamics::QuaternionState<T>& x,
                  dynamics::QuaternionState<T>* xdot) const {
    return dynamics::EvaluateRhsAt<T, dynamics::kQuaternionStateSize>(*model, t_s, x, xdot);
  }
};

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

class ShotCostFunction;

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
    ModelRhs<T> rhs{&model};
    const bool jet = !std::is_same_v<T, double>;
    const dynamics::RungeKuttaSettings& settings =
        (jet && SplitTolerance()) ? jacobian_integration : integration;
    dynamics::Dop853<T, dynamics::kQuaternionStateSize, ModelRhs<T>> stepper(rhs, settings);
    const auto traj = dynamics::Propagate<T, dynamics::kQuaternionStateSize>(stepper, t0, x0, plan);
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
  static ceres::CostFunction* Create(
      const ShotMeasurements* shot, const std::vector<FreeCoefficient>* free, bool tie_yaw_to_pitch,
      const dynamics::RungeKuttaSettings& integration, int last_station, bool numeric = false,
      RobustLoss loss = {},
      const dynamics::RungeKuttaSettings& jacobian_integration = NoSettings());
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
class ShotCostFunction final : public ceres::CostFunction {
 public:
  /// Takes ownership of `autodiff`, which owns `functor`.
  ShotCostFunction(ceres::CostFunction* autodiff, const ShotResidual* functor)
      : autodiff_(autodiff), functor_(functor) {
    *mutable_parameter_block_sizes() = autodiff->parameter_block_sizes();
    set_num_residuals(autodiff->num_residuals());
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (jacobians != nullptr && !autodiff_->Evaluate(parameters, residuals, jacobians))
      return false;
    return (*functor_)(parameters, residuals);  // overwrites the Jet run's values
  }

 private:
  std::unique_ptr<ceres::CostFunction> autodiff_;
  const ShotResidual* functor_;
};

inline ceres::CostFunction* ShotResidual::Create(
    const ShotMeasurements* shot, const std::vector<FreeCoefficient>* free, bool tie_yaw_to_pitch,
    const dynamics::RungeKuttaSettings& integration, int last_station, bool numeric,
    RobustLoss loss, const dynamics::RungeKuttaSettings& jacobian_integration) {
  auto* functor = new ShotResidual{shot,         free, tie_yaw_to_pitch,    integration,
                                   last_station, loss, jacobian_integration};
  auto setup = [&](auto* cost) {
    cost->AddParameterBlock(dynamics::kQuaternionStateSize);
    for (const auto& f : *free) cost->AddParameterBlock(static_cast<int>(f.terms.size()));
    cost->SetNumResiduals(functor->NumResiduals());
    return cost;
  };
  if (numeric)
    return setup(new ceres::DynamicNumericDiffCostFunction<ShotResidual, ceres::CENTRAL>(functor));
  auto* autodiff =
      setup(new ceres::DynamicAutoDiffCostFunction<ShotResidual, kResidualStride>(functor));
  if (!functor->SplitTolerance()) return autodiff;
  return new ShotCostFunction(autodiff, functor);
}

}  // namespace aerofit::estimation

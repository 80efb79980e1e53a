// A range shot's cost functions (estimation/shot_residual.hpp), out of line: Create
// instantiates the shot's Jet autodiff (ShotResidual in Jet<24>: the residuals of the
// stations' positions and Euler angles, the model cast to Jets; the flight itself is
// shot_flight.hpp's) and ShotCostFunction the double residuals, here once, and not in
// every file of the range fit that holds shots' costs.
#include <algorithm>

#include "estimation/shot_residual.hpp"

namespace aerofit::estimation {

bool ShotCostFunction::Evaluate(double const* const* parameters, double* residuals,
                                double** jacobians) const {
  if (jacobians == nullptr) {
    if (!(*functor_)(parameters, residuals)) return false;
    if (memo_) Keep(parameters, residuals, &memo_->cost_point, &memo_->cost_residuals);
    return true;
  }
  if (memo_ && Recall(parameters, residuals, jacobians)) return true;
  if (!autodiff_->Evaluate(parameters, residuals, jacobians)) return false;
  // Overwrites the Jet run's values with the double run's (those of the cost just
  // evaluated at this point, if it was).
  if (memo_ && SamePoint(memo_->cost_point, parameters)) {
    std::copy(memo_->cost_residuals.begin(), memo_->cost_residuals.end(), residuals);
  } else if (!(*functor_)(parameters, residuals)) {
    return false;
  }
  if (memo_) Remember(parameters, residuals, jacobians);
  return true;
}

bool ShotCostFunction::SamePoint(const MemoPoint& m, double const* const* parameters) const {
  if (m.last_station != functor_->last_station ||
      m.relative_tolerance != functor_->integration.relative_tolerance ||
      m.jacobian_relative_tolerance != functor_->jacobian_integration.relative_tolerance ||
      m.loss != functor_->loss.kind || m.loss_scale != functor_->loss.scale)
    return false;
  std::size_t i = 0;
  for (std::size_t b = 0; b < Sizes().size(); ++b)
    for (int k = 0; k < Sizes()[b]; ++k, ++i)
      if (i >= m.at.size() || m.at[i] != parameters[b][k]) return false;
  return i == m.at.size();
}

void ShotCostFunction::Keep(double const* const* parameters, const double* residuals, MemoPoint* m,
                            std::vector<double>* kept) const {
  m->at.clear();
  for (std::size_t b = 0; b < Sizes().size(); ++b)
    m->at.insert(m->at.end(), parameters[b], parameters[b] + Sizes()[b]);
  m->last_station = functor_->last_station;
  m->relative_tolerance = functor_->integration.relative_tolerance;
  m->jacobian_relative_tolerance = functor_->jacobian_integration.relative_tolerance;
  m->loss = functor_->loss.kind;
  m->loss_scale = functor_->loss.scale;
  kept->assign(residuals, residuals + num_residuals());
}

bool ShotCostFunction::Recall(double const* const* parameters, double* residuals,
                              double** jacobians) const {
  if (!SamePoint(memo_->point, parameters)) return false;
  const JacobianMemo& m = *memo_;
  for (std::size_t b = 0; b < Sizes().size(); ++b)
    if (jacobians[b] != nullptr && !m.held[b]) return false;
  std::copy(m.residuals.begin(), m.residuals.end(), residuals);
  for (std::size_t b = 0; b < Sizes().size(); ++b)
    if (jacobians[b] != nullptr)
      std::copy(m.jacobians[b].begin(), m.jacobians[b].end(), jacobians[b]);
  return true;
}

void ShotCostFunction::Remember(double const* const* parameters, const double* residuals,
                                double* const* jacobians) const {
  JacobianMemo& m = *memo_;
  const std::size_t blocks = Sizes().size();
  const int rows = num_residuals();
  Keep(parameters, residuals, &m.point, &m.residuals);
  m.held.assign(blocks, false);
  m.jacobians.resize(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    m.held[b] = jacobians[b] != nullptr;
    if (m.held[b])
      m.jacobians[b].assign(jacobians[b], jacobians[b] + std::size_t(rows) * Sizes()[b]);
    else
      m.jacobians[b].clear();
  }
}

ceres::CostFunction* ShotResidual::Create(const ShotMeasurements* shot,
                                          const std::vector<FreeCoefficient>* free,
                                          bool tie_yaw_to_pitch,
                                          const dynamics::RungeKuttaSettings& integration,
                                          int last_station, bool numeric, RobustLoss loss,
                                          const dynamics::RungeKuttaSettings& jacobian_integration,
                                          bool non_rolling, std::shared_ptr<JacobianMemo> memo) {
  auto* functor = new ShotResidual{shot,         free, tie_yaw_to_pitch,     integration,
                                   last_station, loss, jacobian_integration, non_rolling};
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
  return new ShotCostFunction(autodiff, functor, std::move(memo));
}

}  // namespace aerofit::estimation

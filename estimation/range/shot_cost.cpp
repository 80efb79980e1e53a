// A range shot's cost functions (estimation/range/shot_residual.hpp), out of line: Create
// instantiates the shot's Jet autodiff (ShotResidual in Jet<24>: the residuals of the
// stations' positions and Euler angles, the model cast to Jets; the flight itself is
// shot_flight.hpp's) and ShotCostFunction the double residuals, here once, and not in
// every file of the range fit that holds shots' costs.
#include <algorithm>

#include "estimation/range/shot_residual.hpp"

namespace aerofit::estimation {

ShotCostFunction::ShotCostFunction(std::unique_ptr<ShotResidual> residual,
                                   ceres::CostFunction* autodiff, ceres::CostFunction* lookahead,
                                   RobustLoss loss, std::shared_ptr<JacobianMemo> memo)
    : residual_(std::move(residual)),
      autodiff_(autodiff),
      lookahead_(lookahead),
      loss_(loss),
      memo_(std::move(memo)) {
  *mutable_parameter_block_sizes() = autodiff->parameter_block_sizes();
  set_num_residuals(autodiff->num_residuals());
  if (lookahead_) lookahead_last_station_ = lookahead_->num_residuals() / kRangeChannels - 1;
}

bool ShotCostFunction::Evaluate(double const* const* parameters, double* residuals,
                                double** jacobians) const {
  const int rows = num_residuals();
  if (!RawResiduals(parameters, residuals)) return false;
  if (jacobians != nullptr && !RawJacobians(parameters, jacobians)) return false;
  if (loss_.kind == LossKind::kNone) return true;
  // r' = L(r) and each Jacobian row times L'(r), the slope taken by a one-lane Jet of
  // the same RobustLoss::Apply that the functor's own path uses.
  for (int i = 0; i < rows; ++i) {
    const ceres::Jet<double, 1> l = loss_.Apply(ceres::Jet<double, 1>(residuals[i], 0));
    residuals[i] = l.a;
    if (jacobians == nullptr || l.v[0] == 1.0) continue;
    for (std::size_t b = 0; b < Sizes().size(); ++b)
      if (jacobians[b] != nullptr)
        for (int k = 0; k < Sizes()[b]; ++k)
          jacobians[b][std::size_t(i) * Sizes()[b] + k] *= l.v[0];
  }
  return true;
}

bool ShotCostFunction::RawResiduals(double const* const* parameters, double* raw) const {
  const double rtol = residual_->integration.relative_tolerance;
  if (memo_) {
    JacobianMemo& m = *memo_;
    for (int slot : {m.recent, 1 - m.recent}) {
      const MemoPoint& at = m.residual_points[slot];
      if (at.last_station == residual_->last_station && at.relative_tolerance == rtol &&
          SamePoint(at, parameters)) {
        std::copy(m.residuals[slot].begin(), m.residuals[slot].end(), raw);
        m.recent = slot;
        return true;
      }
    }
  }
  if (!(*residual_)(parameters, raw)) return false;
  if (memo_) {
    JacobianMemo& m = *memo_;
    m.recent = 1 - m.recent;
    Keep(parameters, residual_->last_station, rtol, &m.residual_points[m.recent]);
    m.residuals[m.recent].assign(raw, raw + num_residuals());
  }
  return true;
}

bool ShotCostFunction::RawJacobians(double const* const* parameters, double** jacobians) const {
  const std::size_t blocks = Sizes().size();
  if (!memo_) {
    std::vector<double> scratch(num_residuals());
    return autodiff_->Evaluate(parameters, scratch.data(), jacobians);
  }
  const JacobianMemo& m = *memo_;
  bool served =
      m.jacobian_point.last_station >= residual_->last_station &&
      m.jacobian_point.relative_tolerance == residual_->jacobian_integration.relative_tolerance &&
      SamePoint(m.jacobian_point, parameters);
  for (std::size_t b = 0; b < blocks && served; ++b) served = jacobians[b] == nullptr || m.Holds(b);
  if (!served) {
    bool ok = false;
    if (lookahead_ && !lookahead_failed_) {
      ok = JacobiansIntoMemo(*lookahead_, lookahead_last_station_, parameters, jacobians);
      lookahead_failed_ = !ok;
    }
    if (!ok && !JacobiansIntoMemo(*autodiff_, residual_->last_station, parameters, jacobians))
      return false;
  }
  // The first rows: those of this cost's own arc.
  const std::size_t rows = static_cast<std::size_t>(num_residuals());
  for (std::size_t b = 0; b < blocks; ++b)
    if (jacobians[b] != nullptr)
      std::copy_n(m.jacobians[b].begin(), rows * Sizes()[b], jacobians[b]);
  return true;
}

bool ShotCostFunction::JacobiansIntoMemo(const ceres::CostFunction& cost, int last_station,
                                         double const* const* parameters,
                                         double** jacobians) const {
  JacobianMemo& m = *memo_;
  const std::size_t blocks = Sizes().size();
  const std::size_t rows = static_cast<std::size_t>(cost.num_residuals());
  // Every block when that takes no more Jet passes than the blocks asked for.
  int asked = 0, all = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    all += Sizes()[b];
    if (jacobians[b] != nullptr) asked += Sizes()[b];
  }
  const auto passes = [](int n) { return (n + kResidualStride - 1) / kResidualStride; };
  const bool every_block = passes(all) == passes(asked);
  m.jacobian_point.last_station = -1;  // invalid until evaluated
  m.jacobians.resize(blocks);
  std::vector<double*> into(blocks, nullptr);
  for (std::size_t b = 0; b < blocks; ++b) {
    if (!every_block && jacobians[b] == nullptr) {
      m.jacobians[b].clear();
      continue;
    }
    m.jacobians[b].resize(rows * Sizes()[b]);
    into[b] = m.jacobians[b].data();
  }
  std::vector<double> scratch(rows);
  if (!cost.Evaluate(parameters, scratch.data(), into.data())) return false;
  Keep(parameters, last_station, residual_->jacobian_integration.relative_tolerance,
       &m.jacobian_point);
  return true;
}

bool ShotCostFunction::SamePoint(const MemoPoint& m, double const* const* parameters) const {
  std::size_t i = 0;
  for (std::size_t b = 0; b < Sizes().size(); ++b)
    for (int k = 0; k < Sizes()[b]; ++k, ++i)
      if (i >= m.at.size() || m.at[i] != parameters[b][k]) return false;
  return i == m.at.size();
}

void ShotCostFunction::Keep(double const* const* parameters, int last_station,
                            double relative_tolerance, MemoPoint* m) const {
  m->at.clear();
  for (std::size_t b = 0; b < Sizes().size(); ++b)
    m->at.insert(m->at.end(), parameters[b], parameters[b] + Sizes()[b]);
  m->last_station = last_station;
  m->relative_tolerance = relative_tolerance;
}

ceres::CostFunction* ShotResidual::Create(
    const ShotMeasurements* shot, const std::vector<FreeCoefficient>* free, bool tie_yaw_to_pitch,
    const dynamics::RungeKuttaSettings& integration, int last_station, bool numeric,
    RobustLoss loss, const dynamics::RungeKuttaSettings& jacobian_integration, bool non_rolling,
    std::shared_ptr<JacobianMemo> memo, int lookahead_last_station) {
  const ShotResidual spec{shot,         free, tie_yaw_to_pitch,     integration,
                          last_station, loss, jacobian_integration, non_rolling};
  const auto setup = [&](auto* cost, const ShotResidual& f) {
    cost->AddParameterBlock(dynamics::kQuaternionStateSize);
    for (const auto& c : *free) cost->AddParameterBlock(static_cast<int>(c.terms.size()));
    cost->SetNumResiduals(f.NumResiduals());
    return cost;
  };
  if (numeric)
    return setup(new ceres::DynamicNumericDiffCostFunction<ShotResidual, ceres::CENTRAL>(
                     new ShotResidual(spec)),
                 spec);
  using Autodiff = ceres::DynamicAutoDiffCostFunction<ShotResidual, kResidualStride>;
  // One cost with the loss inside the functor, the Jacobian's integration that of the
  // residuals.
  if (!spec.SplitTolerance()) return setup(new Autodiff(new ShotResidual(spec)), spec);
  // The split cost: functors without the loss, which ShotCostFunction applies.
  ShotResidual raw = spec;
  raw.loss = RobustLoss{};
  auto* autodiff = setup(new Autodiff(new ShotResidual(raw)), raw);
  Autodiff* lookahead = nullptr;
  const int stations = static_cast<int>(shot->stations.size());
  if (memo && lookahead_last_station > last_station && lookahead_last_station < stations) {
    ShotResidual longer = raw;
    longer.last_station = lookahead_last_station;
    lookahead = setup(new Autodiff(new ShotResidual(longer)), longer);
  }
  return new ShotCostFunction(std::make_unique<ShotResidual>(raw), autodiff, lookahead, loss,
                              std::move(memo));
}

}  // namespace aerofit::estimation

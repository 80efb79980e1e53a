// A prior as a residual row (docs/reconstruct.md, "Priors and holds"): one residual
// (g(x) - value)/sigma in its own residual block, on one parameter block x, where g
// is a component of the block (times a sign: the altitude is -z) or an Euler angle
// of a 13-state's attitude (eqs 29-31 of the lecture, the difference wrapped).
#pragma once

#include <ceres/autodiff_cost_function.h>
#include <ceres/cost_function.h>

#include "aerofit/dynamics/rotation.hpp"
#include "aerofit/dynamics/state.hpp"
#include "estimation/toolkit/angle_wrap.hpp"

namespace aerofit::estimation {

/// (sign x[index] - value)/sigma on a block of `size` doubles; its Jacobian is the
/// constant row sign/sigma at `index`.
class ComponentPrior final : public ceres::CostFunction {
 public:
  ComponentPrior(int size, int index, double sign, double value, double sigma)
      : index_(index), sign_(sign), value_(value), sigma_(sigma) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(size);
  }
  bool Evaluate(double const* const* x, double* residual, double** jacobians) const override {
    residual[0] = (sign_ * x[0][index_] - value_) / sigma_;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      for (int i = 0; i < parameter_block_sizes()[0]; ++i) jacobians[0][i] = 0.0;
      jacobians[0][index_] = sign_ / sigma_;
    }
    return true;
  }

 private:
  int index_;
  double sign_, value_, sigma_;
};

/// (angle - value)/sigma for an Euler angle of T_BP (0 phi, 1 theta, 2 psi) of a
/// 13-state's quaternion, the difference wrapped to [-pi, pi] as the channels' are.
struct EulerAnglePrior {
  int angle;
  double value, sigma;
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    Eigen::Map<const dynamics::QuaternionState<T>> s(x);
    const dynamics::QuaternionState<T> state = s;
    const auto e = dynamics::EulerFromBodyToPlanet<T>(
        dynamics::BodyToPlanet<T, dynamics::kQuaternionStateSize>(state));
    const T a = angle == 0 ? e.phi_rad : angle == 1 ? e.theta_rad : e.psi_rad;
    residual[0] = WrappedAngleDifference<T>(a - T(value)) / T(sigma);
    return true;
  }
  static ceres::CostFunction* Create(int angle, double value, double sigma) {
    return new ceres::AutoDiffCostFunction<EulerAnglePrior, 1, dynamics::kQuaternionStateSize>(
        new EulerAnglePrior{angle, value, sigma});
  }
};

}  // namespace aerofit::estimation

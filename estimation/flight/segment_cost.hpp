// The residuals of one multiple-shooting segment: (measured - read) / sigma for
// every fitted sample and channel, a sensor's scale factor and constant bias applied
// to what the model reads ((1 + s) y + b; gyros: p, q, r; accelerometers: ax, ay,
// az; aerofit/estimation/flight/imu_model.hpp), and, when another segment
// follows, the continuity residuals (x(t_end) - x_next) / sigma_continuity that join
// the segments into one trajectory.
//
// Parameter blocks: those of SegmentModel (segment_model.hpp), then the gyro bias
// (3) and the accelerometer bias (3) when estimated, then the gyro and the
// accelerometer scale factors (3 each) when estimated, then the next segment's state
// (13) when one follows.
//
// Values come from a double integration at SegmentModel::integration; the Jacobian
// of the model's readings from Jets (ceres::DynamicAutoDiffCostFunction) at
// SegmentModel::jacobian_integration (see ShotCostFunction for why); the biases',
// the scale factors' and the next state's columns are exact.
#pragma once

#include <ceres/ceres.h>

#include <cmath>
#include <memory>
#include <vector>

#include "estimation/flight/segment_model.hpp"
#include "estimation/toolkit/angle_wrap.hpp"

namespace aerofit::estimation {

/// Jet width of a segment's autodiff: one pass for up to 40 parameters (13 state,
/// the free aero terms, the density scale).
inline constexpr int kSegmentStride = 40;

/// Continuity sigmas per state component (X_P Y_P Z_P m, u v w m/s, p q r rad/s,
/// e1..e4): a thousandth of what a flight's data determine, so that the joined
/// trajectory is continuous to far below its own uncertainty.
inline constexpr double kContinuitySigma[13] = {1e-1, 1e-1, 1e-1, 1e-3, 1e-3, 1e-3, 1e-5,
                                                1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-5};

class SegmentCost final : public ceres::CostFunction {
 public:
  /// Takes ownership of `model`.
  SegmentCost(SegmentModel* model, bool gyro_bias, bool accel_bias, bool gyro_scale = false,
              bool accel_scale = false);
  ~SegmentCost() override;

  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override;

  const SegmentModel& model() const { return *model_; }

 private:
  double Bias(int c, const double* gyro, const double* accel) const;

  std::unique_ptr<SegmentModel> model_;
  std::unique_ptr<ceres::CostFunction> autodiff_;
  bool gyro_bias_, accel_bias_, gyro_scale_, accel_scale_;
};

}  // namespace aerofit::estimation

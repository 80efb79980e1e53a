// A reconstruction segment's cost (estimation/flight/segment_cost.hpp), out of line: its
// constructor instantiates the segment's Jet autodiff (the 6-DOF model and DOP853 in
// Jet<40>) and its Evaluate the double model, so that the files that only hold or
// read segments (the flight fit's stages, estimates, verdict) do not instantiate the
// model in Jets for nothing: that instantiation was most of their compile time.
#include "estimation/flight/segment_cost.hpp"

#include <algorithm>

#include "estimation/flight/flight_outputs.hpp"

namespace aerofit::estimation {

SegmentCost::SegmentCost(SegmentModel* model, bool gyro_bias, bool accel_bias, bool gyro_scale,
                         bool accel_scale)
    : model_(model),
      gyro_bias_(gyro_bias),
      accel_bias_(accel_bias),
      gyro_scale_(gyro_scale),
      accel_scale_(accel_scale) {
  auto* ad = new ceres::DynamicAutoDiffCostFunction<SegmentModel, kSegmentStride>(
      model, ceres::DO_NOT_TAKE_OWNERSHIP);
  ad->AddParameterBlock(dynamics::kQuaternionStateSize);
  for (const auto& f : *model->free) ad->AddParameterBlock(static_cast<int>(f.terms.size()));
  if (model->density_free) ad->AddParameterBlock(1);
  for (int c = 0; c < model->FreeWindBlocks(); ++c) ad->AddParameterBlock(model->wind_nodes);
  for (int c = 0; c < ImuTimeOffsetBlocks(model->imu); ++c) ad->AddParameterBlock(1);
  if (model->static_k_free) ad->AddParameterBlock(model->static_source.KCount());
  if (model->gnss_latency_free) ad->AddParameterBlock(1);
  ad->SetNumResiduals(model->NumOutputs());
  autodiff_.reset(ad);
  *mutable_parameter_block_sizes() = ad->parameter_block_sizes();
  if (gyro_bias_) mutable_parameter_block_sizes()->push_back(3);
  if (accel_bias_) mutable_parameter_block_sizes()->push_back(3);
  if (gyro_scale_) mutable_parameter_block_sizes()->push_back(3);
  if (accel_scale_) mutable_parameter_block_sizes()->push_back(3);
  if (model->with_end_state) mutable_parameter_block_sizes()->push_back(13);
  set_num_residuals(model->NumOutputs());
}

SegmentCost::~SegmentCost() = default;

bool SegmentCost::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  const SegmentModel& m = *model_;
  const int n_in = m.NumParameterBlocks();
  const int n_out = m.NumOutputs();
  const int n_pairs = static_cast<int>(m.outputs.size());
  const auto& sizes = parameter_block_sizes();
  std::vector<double> y(n_out);
  if (jacobians != nullptr) {
    // Jacobian of the readings (and the end state) from the Jet integration.
    std::vector<double*> jin(n_in, nullptr);
    for (int b = 0; b < n_in; ++b) jin[b] = jacobians[b];
    if (!autodiff_->Evaluate(p, y.data(), jin.data())) return false;
  }
  if (!m(p, y.data())) return false;  // values at the residuals' tolerance
  int block = n_in;
  const double* gyro = gyro_bias_ ? p[block++] : nullptr;
  const double* accel = accel_bias_ ? p[block++] : nullptr;
  const double* gyro_s = gyro_scale_ ? p[block++] : nullptr;
  const double* accel_s = accel_scale_ ? p[block++] : nullptr;
  const double* next = m.with_end_state ? p[block++] : nullptr;

  std::vector<double> scale(n_out);  // d residual / d y
  for (int i = 0; i < n_pairs; ++i) {
    const auto [s, c] = m.outputs[i];
    const FlightSample& smp = m.flight->samples[s];
    const double factor = 1.0 + Bias(c, gyro_s, accel_s);  // (1 + s)
    double d = smp.value[c] - factor * y[i] - Bias(c, gyro, accel);
    if (IsAngleChannel(c)) d = WrappedAngleDifference(d);
    residuals[i] = d / smp.sigma[c];
    scale[i] = -factor / smp.sigma[c];
  }
  for (int j = 0; next && j < dynamics::kQuaternionStateSize; ++j) {
    residuals[n_pairs + j] = (y[n_pairs + j] - next[j]) / kContinuitySigma[j];
    scale[n_pairs + j] = 1.0 / kContinuitySigma[j];
  }
  if (jacobians == nullptr) return true;

  for (int b = 0; b < n_in; ++b) {
    if (jacobians[b] == nullptr) continue;
    for (int r = 0; r < n_out; ++r)
      for (int k = 0; k < sizes[b]; ++k) jacobians[b][r * sizes[b] + k] *= scale[r];
  }
  block = n_in;
  // d residual / d b = -1 / sigma; d residual / d s = -y / sigma.
  auto bias_jacobian = [&](int first_channel, bool times_reading) {
    double* j = jacobians[block++];
    if (j == nullptr) return;
    std::fill(j, j + n_out * 3, 0.0);
    for (int i = 0; i < n_pairs; ++i) {
      const int c = m.outputs[i].second, k = c - first_channel;
      const double per_unit = -1.0 / m.flight->samples[m.outputs[i].first].sigma[c];
      if (k >= 0 && k < 3) j[i * 3 + k] = times_reading ? per_unit * y[i] : per_unit;
    }
  };
  if (gyro_bias_) bias_jacobian(kFlightP, false);
  if (accel_bias_) bias_jacobian(kFlightAx, false);
  if (gyro_scale_) bias_jacobian(kFlightP, true);
  if (accel_scale_) bias_jacobian(kFlightAx, true);
  if (next && jacobians[block] != nullptr) {
    double* j = jacobians[block];
    std::fill(j, j + n_out * 13, 0.0);
    for (int k = 0; k < 13; ++k) j[(n_pairs + k) * 13 + k] = -scale[n_pairs + k];
  }
  return true;
}

double SegmentCost::Bias(int c, const double* gyro, const double* accel) const {
  const int g = c - kFlightP, a = c - kFlightAx;
  if (gyro && g >= 0 && g < 3) return gyro[g];
  if (accel && a >= 0 && a < 3) return accel[a];
  return 0.0;
}

}  // namespace aerofit::estimation

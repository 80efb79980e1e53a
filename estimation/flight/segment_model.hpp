// One multiple-shooting segment of a flight reconstruction as a Ceres functor (the
// style of Ceres' examples): from the segment's initial state, integrate the 6-DOF
// model through the segment's sample times and return what the sensors would read
// (estimation/flight/flight_outputs.hpp), plus the state at the segment's end (for the
// continuity residuals, when a segment follows).
//
// Parameter blocks: [0] the segment's 13-state at t_start, [1..n_free] the free aero
// coefficient blocks (shared by every segment and flight), then the density scale
// factor (1) when it is estimated, then one block per free wind component (north,
// east, down: its node values, `wind_nodes` each) when the wind is estimated, then
// the IMU's free time offsets (gyro, accelerometer: 1 each; aerofit/estimation/flight/imu_model.hpp),
// the static-source K (its Mach nodes' values) when free, then the GNSS latency (1)
// when free.
// Sensor biases, scale factors and the next segment's state enter
// the residuals linearly and are handled by SegmentCost (segment_cost.hpp), so that
// the Jets carry only the parameters the integration depends on.
#pragma once

#include <array>
#include <utility>
#include <vector>

#include "aerofit/estimation/flight/imu_model.hpp"
#include "aerofit/estimation/flight/static_source.hpp"
#include "aerofit/estimation/toolkit/free_coefficients.hpp"
#include "dynamics/dop853.hpp"
#include "dynamics/propagate.hpp"
#include "estimation/flight/flight_outputs.hpp"
#include "estimation/flight/gnss_fix.hpp"
#include "estimation/flight/imu_prediction.hpp"
#include "estimation/flight/static_pressure.hpp"
#include "estimation/range/shot_residual.hpp"

namespace aerofit::estimation {

struct SegmentModel {
  const FlightMeasurements* flight = nullptr;
  const std::vector<FreeCoefficient>* free = nullptr;
  bool tie_yaw_to_pitch = false;
  bool density_free = false;
  /// Free wind components; the flight model's wind is the profile on the estimated
  /// nodes, its held components at their starting values.
  std::array<bool, 3> wind_free{};
  int wind_nodes = 0;
  /// The IMU as mounted; null: the ideal IMU in body axes at the centre of mass
  /// (PredictFlightChannels alone).
  const ImuModel* imu = nullptr;
  /// The static port (p_pa; aerofit/estimation/flight/static_source.hpp): K a parameter block when
  /// static_k_free, else held at static_k_held (static_source.KCount() values).
  StaticSourceModel static_source;
  bool static_k_free = false;
  std::vector<double> static_k_held = {0.0};
  /// The GNSS latency (gnss_*_m; estimation/flight/gnss_fix.hpp), s: a block when free.
  bool gnss_latency_free = false;
  double gnss_latency_held_s = 0.0;
  dynamics::RungeKuttaSettings integration;           // values (double)
  dynamics::RungeKuttaSettings jacobian_integration;  // Jets (rtol 0: `integration`)
  double t_start_s = 0.0;
  double t_end_s = 0.0;         // where the next segment starts (continuity)
  bool with_end_state = false;  // output the 13-state at t_end_s last
  std::vector<int> samples;     // indices into flight->samples, increasing time
  /// The fitted (sample, channel) pairs, grouped by sample in `samples` order.
  std::vector<std::pair<int, int>> outputs;

  int NumOutputs() const {
    return static_cast<int>(outputs.size()) + (with_end_state ? dynamics::kQuaternionStateSize : 0);
  }
  int FreeWindBlocks() const {
    return wind_nodes > 0 ? static_cast<int>(wind_free[0]) + wind_free[1] + wind_free[2] : 0;
  }
  int NumParameterBlocks() const {
    return 1 + static_cast<int>(free->size()) + (density_free ? 1 : 0) + FreeWindBlocks() +
           ImuTimeOffsetBlocks(imu) + (static_k_free ? 1 : 0) + (gnss_latency_free ? 1 : 0);
  }

  template <typename T>
  bool operator()(T const* const* p, T* y) const {
    dynamics::VehicleModel<T> model = flight->model.template cast<T>();
    for (std::size_t b = 0; b < free->size(); ++b)
      ApplyFreeCoefficient((*free)[b], p[1 + b], &model.aero);
    if (tie_yaw_to_pitch) TieYawToPitch(&model.aero);
    std::size_t block = 1 + free->size();
    if (density_free) {
      model.scale_density = true;
      model.density_scale = p[block++][0];
    }
    if (wind_nodes > 0) {
      std::vector<T>* components[3] = {&model.wind.north_m_s, &model.wind.east_m_s,
                                       &model.wind.down_m_s};
      for (int c = 0; c < 3; ++c) {
        if (!wind_free[c]) continue;
        const T* v = p[block++];
        components[c]->assign(v, v + wind_nodes);
      }
    }
    T dt_gyro_s(imu ? imu->gyro_time_offset.value_s : 0.0);
    T dt_accel_s(imu ? imu->accel_time_offset.value_s : 0.0);
    if (imu && imu->gyro_time_offset.free) dt_gyro_s = p[block++][0];
    if (imu && imu->accel_time_offset.free) dt_accel_s = p[block++][0];
    std::vector<T> k_held;
    const T* static_k = nullptr;
    if (static_k_free) {
      static_k = p[block++];
    } else {
      for (double k : static_k_held) k_held.push_back(T(k));
      static_k = k_held.data();
    }
    const T gnss_latency_s = gnss_latency_free ? p[block++][0] : T(gnss_latency_held_s);
    dynamics::QuaternionState<T> x0;
    for (int i = 0; i < dynamics::kQuaternionStateSize; ++i) x0[i] = p[0][i];

    dynamics::OutputPlan plan;
    plan.stop_at_ground = false;
    for (int s : samples) plan.times_s.push_back(flight->samples[s].t_s);
    if (with_end_state) plan.times_s.push_back(t_end_s);
    plan.t_end_s = plan.times_s.empty() ? t_start_s : plan.times_s.back();
    const bool jet = !std::is_same_v<T, double>;
    const dynamics::RungeKuttaSettings& settings =
        (jet && jacobian_integration.relative_tolerance > 0.0) ? jacobian_integration : integration;
    ModelRhs<T> rhs{&model};
    dynamics::Dop853<T, dynamics::kQuaternionStateSize, ModelRhs<T>> stepper(rhs, settings);
    const auto traj =
        dynamics::Propagate<T, dynamics::kQuaternionStateSize>(stepper, t_start_s, x0, plan);
    if (traj.status != dynamics::IntegrationStatus::kOk) return false;
    std::vector<const dynamics::QuaternionState<T>*> at;
    for (const auto& s : traj.samples)
      if (s.kind == dynamics::SampleKind::kTime) at.push_back(&s.x);
    if (at.size() != plan.times_s.size()) return false;

    // Sensor readings, sample by sample (outputs are grouped by sample).
    std::size_t o = 0;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      std::array<bool, kFlightChannels> wanted{};
      std::size_t end = o;
      while (end < outputs.size() && outputs[end].first == samples[k]) {
        wanted[outputs[end].second] = true;
        ++end;
      }
      if (end == o) continue;
      std::array<T, kFlightChannels> reading;
      if (imu == nullptr) {
        PredictFlightChannels<T>(model, *at[k], wanted, &reading, plan.times_s[k]);
      } else {
        PredictMountedImu<T>(model, *at[k], *imu, dt_gyro_s, dt_accel_s, wanted, &reading,
                             plan.times_s[k]);
      }
      if (wanted[kFlightStaticPressure])
        reading[kFlightStaticPressure] =
            PredictStaticPressure<T>(model, *at[k], static_source, static_k);
      if (wanted[kFlightGnssNorth] || wanted[kFlightGnssEast] || wanted[kFlightGnssDown]) {
        const std::array<T, 3> fix = PredictGnssFix<T>(*at[k], gnss_latency_s);
        for (int i = 0; i < 3; ++i) reading[kFlightGnssNorth + i] = fix[i];
      }
      for (; o < end; ++o) y[o] = reading[outputs[o].second];
    }
    if (with_end_state)
      for (int i = 0; i < dynamics::kQuaternionStateSize; ++i) y[o + i] = (*at.back())[i];
    return true;
  }
};

}  // namespace aerofit::estimation

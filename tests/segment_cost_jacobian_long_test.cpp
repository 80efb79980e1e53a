// Labelled long (run in the Release pass, skipped in the sanitizer pass): its central
// differences move by 1e-3 between builds while the autodiff column is
// bit-identical (below, the differences at h and 2h).
// The Jacobian of a reconstruction segment's residuals (estimation::SegmentCost:
// autodiff through DOP853 for the state, aero terms, density scale, static-source K
// and GNSS latency; constant
// columns for the sensor biases and the next segment's state) against central
// differences of the same residuals, on a synthetic entry flight; and again with the
// IMU mounted (aerofit/estimation/flight/imu_model.hpp: rotated, a lever arm, free time offsets as
// Jet lanes, free scale factors as linear columns).
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <random>

#include "estimation/flight/segment_cost.hpp"
#include "tests/flight_data.hpp"

namespace aerofit {
namespace segment_cost_jacobian_long_test {

void CheckAgainstCentralDifferences(bool mounted_imu) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(4);
  testing::FlightSpec spec;
  spec.duration_s = 3.0;
  spec.position_rate_hz = 2.0;
  auto flight = testing::MakeFlight(truth, spec, &rng);
  flight.model.scale_density = true;
  // A static port (every 5th sample) and GNSS fixes (with the position): the
  // static-source K (a Mach table around the flight's Mach 3.3, with a lag) and the
  // GNSS latency are Jet lanes too. Their values do not matter to the Jacobian.
  for (std::size_t s = 0; s < flight.samples.size(); ++s) {
    auto& m = flight.samples[s];
    using enum dynamics::FlightChannel;
    if (s % 5 == 0) {
      m.present[kFlightStaticPressure] = true;
      m.value[kFlightStaticPressure] = 600.0;
      m.sigma[kFlightStaticPressure] = 3.0;
    }
    for (int a = 0; a < 3 && m.present[kFlightX]; ++a) {
      m.present[kFlightGnssNorth + a] = true;
      m.value[kFlightGnssNorth + a] = m.value[kFlightX + a];
      m.sigma[kFlightGnssNorth + a] = 5.0;
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<estimation::FreeCoefficient> free = {
      {estimation::CurveId::kCAT, {5, 6}, {1.5, 1.6}, {-inf, -inf}, {inf, inf}},
      {estimation::CurveId::kCmqPlusAlphaDot, {5, 6}, {-0.1, -0.15}, {-inf, -inf}, {inf, inf}}};
  auto* m = new estimation::SegmentModel;
  m->flight = &flight;
  m->free = &free;
  m->tie_yaw_to_pitch = true;
  m->density_free = true;
  m->static_source = {{2.5, 4.0}, 0.05};
  m->static_k_free = true;
  m->gnss_latency_free = true;
  m->integration.relative_tolerance = 1e-12;  // FD of an adaptive integration needs it
  m->integration.absolute_tolerance = 1e-13;
  m->integration.max_steps = 1000000;
  m->jacobian_integration = m->integration;
  estimation::ImuModel imu;
  if (mounted_imu) {
    imu.body_from_sensor << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // body x = -Y_sensor
    imu.lever_arm_body_m = Eigen::Vector3d(0.35, 0.04, -0.05);
    imu.gyro_scale_free = imu.accel_scale_free = true;
    imu.gyro_time_offset.free = imu.accel_time_offset.free = true;
    m->imu = &imu;
  }
  m->t_start_s = 0.0;
  m->t_end_s = 2.0;
  m->with_end_state = true;
  for (std::size_t s = 0; s < flight.samples.size(); ++s) {
    if (flight.samples[s].t_s >= m->t_end_s) break;
    bool any = false;
    for (int c = 0; c < estimation::kFlightChannels; ++c)
      if (flight.samples[s].present[c]) {
        m->outputs.push_back({static_cast<int>(s), c});
        any = true;
      }
    if (any) m->samples.push_back(static_cast<int>(s));
  }
  estimation::SegmentCost cost(m, true, true, mounted_imu, mounted_imu);

  // Parameters: state (slightly off the truth), aero, density, the static-source
  // K at its two Mach nodes, the GNSS latency, gyro and accel biases, the next state
  // (a guess near the flight at 2 s).
  std::vector<std::vector<double>> p;
  auto x0 = testing::EntryState();
  x0[7] += 0.01;
  p.push_back(std::vector<double>(x0.data(), x0.data() + 13));
  p.push_back(free[0].initial);
  p.push_back(free[1].initial);
  p.push_back({1.05});
  if (mounted_imu) {
    p.push_back({0.004});   // gyro time offset, s
    p.push_back({-0.003});  // accelerometer time offset, s
  }
  p.push_back({0.01, 0.03});
  p.push_back({0.12});
  p.push_back({1e-4, -2e-4, 3e-4});
  p.push_back({0.01, 0.02, -0.01});
  if (mounted_imu) {
    p.push_back({0.01, -0.02, 0.015});  // gyro scale factors
    p.push_back({-0.01, 0.02, 0.005});  // accelerometer scale factors
  }
  std::vector<double> next = p[0];
  next[0] += 800.0;
  next[2] += 400.0;
  p.push_back(next);
  const int n_blocks = static_cast<int>(p.size());
  ASSERT_EQ(static_cast<int>(cost.parameter_block_sizes().size()), n_blocks);
  const int n = cost.num_residuals();
  std::vector<const double*> ptr;
  for (auto& b : p) ptr.push_back(b.data());
  std::vector<double> r(n);
  std::vector<std::vector<double>> j(n_blocks);
  std::vector<double*> jp;
  for (int b = 0; b < n_blocks; ++b) {
    j[b].assign(n * p[b].size(), 0.0);
    jp.push_back(j[b].data());
  }
  ASSERT_TRUE(cost.Evaluate(ptr.data(), r.data(), jp.data()));

  // Central differences, h = 1e-5 max(|p|, 1) (positions: of max(|p|, 1 km), the
  // scale of a flight). Each perturbed run takes its own adaptive step sequence,
  // which moves a residual by far more than rtol alone suggests (measured: h = 1e-6
  // gave differences of 0.8 on the pitch-damping column, h = 1e-5 none); 1e-5
  // balances that noise against the h^2 truncation.
  double plus_jac[12];
  ceres::EigenQuaternionManifold().PlusJacobian(p[0].data() + 9, plus_jac);
  std::vector<std::vector<double>> steps(n_blocks);
  for (int b = 0; b < n_blocks; ++b) {
    const int size = static_cast<int>(p[b].size());
    // Two central differences, at h and 2h: a perturbed run whose adaptive step
    // sequence changes (a step accepted or rejected at another place) moves one of
    // them by far more than its noise allowance; the same entry missed by 1.7-1.8 %
    // in one build and not another (-O1 on 2026-12-16, -ffp-contract=off on
    // 2026-12-17), while the autodiff column is exact. A wrong derivative misses
    // both.
    std::vector<double> fd(n * size), fd2(n * size);
    for (int k = 0; k < size; ++k) {
      const double floor = (b == 0 && k < 3) ? 1e3 : 1.0;
      const double keep = p[b][k], h = 1e-5 * std::max(std::abs(keep), floor);
      steps[b].push_back(h);
      for (const double step : {h, 2 * h}) {
        std::vector<double> rp(n), rm(n);
        p[b][k] = keep + step;
        ASSERT_TRUE(cost.Evaluate(ptr.data(), rp.data(), nullptr));
        p[b][k] = keep - step;
        ASSERT_TRUE(cost.Evaluate(ptr.data(), rm.data(), nullptr));
        p[b][k] = keep;
        std::vector<double>& out = step == h ? fd : fd2;
        for (int i = 0; i < n; ++i) out[i * size + k] = (rp[i] - rm[i]) / (2 * step);
      }
    }
    // The first state's attitude: compare in its tangent space (the integration
    // renormalises the Euler parameters, so the radial direction is not a
    // meaningful derivative; see shot_residual_jacobian_test).
    std::vector<double> ad = j[b];
    if (b == 0)
      for (auto* m2 : {&ad, &fd, &fd2})
        for (int i = 0; i < n; ++i) {
          double t[3] = {0, 0, 0};
          for (int c = 0; c < 3; ++c)
            for (int q = 0; q < 4; ++q) t[c] += (*m2)[i * 13 + 9 + q] * plus_jac[q * 3 + c];
          for (int c = 0; c < 3; ++c) (*m2)[i * 13 + 9 + c] = t[c];
          (*m2)[i * 13 + 12] = 0.0;
        }
    for (int k = 0; k < size; ++k) {
      double scale = 0;
      for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(ad[i * size + k]));
      if (b == 0 && k == 12) continue;
      ASSERT_GT(scale, 0.0) << "block " << b << " column " << k << " has no effect";
      // Allowed: the step-sequence noise, ~1e-9 (1 + |r|) in residual units over h,
      // plus 1e-4 of the column's scale (the truncation of the stiffest rows, the
      // continuity of the rates with sigma 1e-5, where the scale is 1e5).
      // At 2h the truncation allowance is 4 times, the noise allowance half.
      for (int i = 0; i < n; ++i) {
        const double noise = 1e-9 * (1 + std::abs(r[i])) / steps[b][k];
        const bool at_2h =
            std::abs(ad[i * size + k] - fd2[i * size + k]) <= 4e-4 * scale + 0.5 * noise;
        if (at_2h) continue;
        EXPECT_NEAR(ad[i * size + k], fd[i * size + k], 1e-4 * scale + noise)
            << "block " << b << " column " << k << " residual " << i << " channel "
            << (i < static_cast<int>(cost.model().outputs.size())
                    ? estimation::kFlightChannelSiNames[cost.model().outputs[i].second]
                    : "continuity")
            << " (and at 2h: " << fd2[i * size + k] << ")";
      }
    }
  }
}

TEST(SegmentCostJacobian, EqualsCentralDifferences) { CheckAgainstCentralDifferences(false); }

TEST(SegmentCostJacobian, MountedImuEqualsCentralDifferences) {
  CheckAgainstCentralDifferences(true);
}

}  // namespace segment_cost_jacobian_long_test
}  // namespace aerofit

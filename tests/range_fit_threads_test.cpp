// The multiple fit on several threads gives the 1-thread result: Ceres evaluates the
// shots (one residual block each) in parallel and writes each block's Jacobian to
// its own rows, and the starting states are reduced per shot. Only the order of the
// cost's sum may differ, so the estimates agree to 1e-12 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "aerofit/estimation/range/range_fit.hpp"
#include "tests/range_shots.hpp"

namespace aerofit {
namespace range_fit_threads_test {

using estimation::CurveId;
using estimation::FreeCoefficient;

TEST(RangeFitThreads, TwoThreadsGiveTheOneThreadResult) {
  const auto truth = testing::CapsuleModel();
  testing::Noise noise;
  noise.position_m = 0.5e-3;
  noise.angle_rad = 0.1 * M_PI / 180;
  std::mt19937 rng(5);
  std::vector<estimation::ShotMeasurements> shots;
  for (int k = 0; k < 3; ++k) {
    testing::ShotSpec spec;
    spec.range_m = 60.0;
    spec.phi_alpha_t_deg = 40.0 * k;
    shots.push_back(testing::MakeShot(std::to_string(k + 1), truth, spec, noise, &rng));
  }
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<FreeCoefficient> free = {
      {CurveId::kCm0T, {1}, {truth.aero.c_m0_t.coefficients[1] * 1.2}, {-inf}, {inf}},
      {CurveId::kCAT, {0}, {truth.aero.c_a_t.coefficients[0] * 0.8}, {-inf}, {inf}}};
  estimation::FitOptions o;
  o.tie_yaw_to_pitch = true;
  o.threads = 1;
  const auto one = estimation::FitRange(shots, truth.aero, free, o);
  o.threads = 2;
  const auto two = estimation::FitRange(shots, truth.aero, free, o);
  ASSERT_TRUE(one.converged && two.converged) << one.termination << " / " << two.termination;
  EXPECT_EQ(one.iterations, two.iterations);
  EXPECT_NEAR(two.chi_square, one.chi_square, 1e-12 * one.chi_square);
  for (std::size_t i = 0; i < one.aero.size(); ++i) {
    EXPECT_NEAR(two.aero[i].value, one.aero[i].value, 1e-12 * std::abs(one.aero[i].value));
    EXPECT_NEAR(two.aero[i].sigma, one.aero[i].sigma, 1e-9 * one.aero[i].sigma);
  }
  for (std::size_t s = 0; s < shots.size(); ++s)
    for (int k = 0; k < 13; ++k)
      EXPECT_NEAR(two.initial_states[s][k], one.initial_states[s][k],
                  1e-12 * std::max(1.0, std::abs(one.initial_states[s][k])));
}

}  // namespace range_fit_threads_test
}  // namespace aerofit

// Frequentist check of the range fit's 1-sigma intervals: over many noise seeds of the
// same shot, |estimate - truth| <= sigma must hold about 68.3 % of the time, and the
// pulls (estimate - truth) / sigma must look like unit normals. Label "long".
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "aerofit/estimation/range/range_fit.hpp"
#include "tests/range_shots.hpp"

namespace aerofit {
namespace range_fit_coverage_long_test {

using estimation::CurveId;
using estimation::FreeCoefficient;

constexpr double kDeg = M_PI / 180.0;

// 100 seeds: the binomial standard deviation of a 68.3 % fraction is
// sqrt(0.683 * 0.317 / 100) = 4.7 %, so the 55-80 % band of the issue is -2.9 / +2.5
// standard deviations (a false alarm of ~1 % per coefficient; with 50 seeds it would
// be ~6 %).
constexpr int kSeeds = 100;

TEST(RangeFitCoverage, OneSigmaIntervalsCoverTruthAtNominalRate) {
  const auto truth = testing::CapsuleModel();
  const double inf = std::numeric_limits<double>::infinity();
  // Two free terms keep each fit short; both started 35 % off.
  const std::vector<FreeCoefficient> free = {
      {CurveId::kCm0T, {1}, {truth.aero.c_m0_t.coefficients[1] * 1.35}, {-inf}, {inf}},
      {CurveId::kCmqPlusAlphaDot,
       {0},
       {truth.aero.c_m_q_plus_alpha_dot.coefficients[0] * 0.65},
       {-inf},
       {inf}}};
  const double want[2] = {truth.aero.c_m0_t.coefficients[1],
                          truth.aero.c_m_q_plus_alpha_dot.coefficients[0]};
  testing::Noise noise;
  noise.position_m = 0.5e-3;
  noise.angle_rad = 0.1 * kDeg;
  noise.roll_rad = 0.2 * kDeg;
  estimation::FitOptions o;
  o.tie_yaw_to_pitch = true;

  int fits = 0, failed = 0;
  int within1[2] = {0, 0}, within2[2] = {0, 0};
  double sum_pull[2] = {0, 0}, sum_pull2[2] = {0, 0};
  double fit_time = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937 rng(5000 + seed);
    const auto shot = testing::MakeShot("1", truth, {}, noise, &rng);
    const auto r = estimation::FitRange({shot}, truth.aero, free, o);
    fit_time += r.wall_time_s;
    if (!r.converged || !r.usable || r.aero.size() != 2) {
      ++failed;
      ADD_FAILURE() << "seed " << seed << ": " << r.termination;
      continue;
    }
    ++fits;
    for (int i = 0; i < 2; ++i) {
      ASSERT_TRUE(r.aero[i].determined && std::isfinite(r.aero[i].sigma) && r.aero[i].sigma > 0)
          << "seed " << seed << " " << r.aero[i].name;
      const double pull = (r.aero[i].value - want[i]) / r.aero[i].sigma;
      within1[i] += std::abs(pull) <= 1.0 ? 1 : 0;
      within2[i] += std::abs(pull) <= 2.0 ? 1 : 0;
      sum_pull[i] += pull;
      sum_pull2[i] += pull * pull;
    }
    if (seed % 10 == 9)
      std::printf("  %3d fits, %.1f s\n", seed + 1,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::fflush(stdout);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%d seeds: %d converged, %d failed; %.1f s in all, %.2f s per fit\n", kSeeds, fits,
              failed, total, fit_time / kSeeds);
  ASSERT_EQ(failed, 0);
  const char* names[2] = {"C_m0_T[1]", "C_m_q_plus_alpha_dot[0]"};
  for (int i = 0; i < 2; ++i) {
    const double f1 = static_cast<double>(within1[i]) / fits;
    const double f2 = static_cast<double>(within2[i]) / fits;
    const double mean = sum_pull[i] / fits;
    const double rms = std::sqrt(sum_pull2[i] / fits);
    std::printf(
        "%-24s within 1 sigma %.1f %% (nominal 68.3), within 2 sigma %.1f %% (nominal 95.4); "
        "pull mean %+.3f, rms %.3f\n",
        names[i], 100 * f1, 100 * f2, mean, rms);
    EXPECT_GE(f1, 0.55) << names[i];
    EXPECT_LE(f1, 0.80) << names[i];
    // Unit-normal pulls: their mean has a standard deviation of 1/sqrt(n) = 0.1, the mean
    // square one of sqrt(2/n) = 0.14; both within 3 of those (a biased estimator or
    // sigmas off by more than ~20 % fail here).
    EXPECT_LT(std::abs(mean), 3.0 / std::sqrt(fits)) << names[i];
    EXPECT_LT(std::abs(rms * rms - 1.0), 3.0 * std::sqrt(2.0 / fits)) << names[i];
  }
}

}  // namespace range_fit_coverage_long_test
}  // namespace aerofit

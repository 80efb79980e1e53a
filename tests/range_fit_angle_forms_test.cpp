// Roll and yaw as range readers give them: wrapped to (-180, 180], to [0, 360), or
// cumulative (unwrapped). The residuals compare wrapped differences and the initial
// guess unwraps, so one trace given in the three forms must give the same fit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "aerofit/estimation/range/range_fit.hpp"
#include "tests/range_shots.hpp"

namespace aerofit {
namespace range_fit_angle_forms_test {

using estimation::CurveId;
using estimation::FitResult;
using estimation::FreeCoefficient;
using estimation::kRangePhi;
using estimation::kRangePsi;
using estimation::ShotMeasurements;

constexpr double kDeg = M_PI / 180.0;

// The trace in (-pi, pi] (as EulerFromBodyToPlanet gives it) to [0, 2 pi).
ShotMeasurements ZeroTo360(ShotMeasurements s) {
  for (auto& m : s.stations)
    for (int c : {kRangePhi, kRangePsi})
      if (m.value[c] < 0) m.value[c] += 2 * M_PI;
  return s;
}

// The trace made continuous: each value the nearest turn to the one before.
ShotMeasurements Cumulative(ShotMeasurements s) {
  for (int c : {kRangePhi, kRangePsi}) {
    double previous = 0.0;
    bool first = true;
    for (auto& m : s.stations) {
      if (!m.present[c]) continue;
      if (!first) m.value[c] = previous + std::remainder(m.value[c] - previous, 2 * M_PI);
      previous = m.value[c];
      first = false;
    }
  }
  return s;
}

TEST(RangeFitAngleForms, RollThroughHalfATurnFitsTheSameInEveryForm) {
  const auto truth = testing::CapsuleModel();
  testing::ShotSpec spec;
  spec.p_rad_s = 60.0;  // about 3.6 rad over the 60 m arc: roll crosses +-180 deg
  spec.range_m = 60.0;
  spec.phi_alpha_t_deg = 150.0;
  testing::Noise noise;
  noise.position_m = 0.5e-3;
  noise.angle_rad = 0.1 * kDeg;
  noise.roll_rad = 0.5 * kDeg;
  std::mt19937 rng(11);
  // Launched at phi = 0 with 0.5 deg of roll noise: the [0, 360) form also jumps at
  // the start, where noisy readings straddle 0.
  const ShotMeasurements wrapped = testing::MakeShot("1", truth, spec, noise, &rng);
  int jumps = 0, beyond_180 = 0;
  for (std::size_t k = 1; k < wrapped.stations.size(); ++k)
    if (std::fabs(wrapped.stations[k].value[kRangePhi] - wrapped.stations[k - 1].value[kRangePhi]) >
        M_PI)
      ++jumps;
  ASSERT_GE(jumps, 1) << "the trace must cross +-180 deg";
  const ShotMeasurements shifted = ZeroTo360(wrapped);
  const ShotMeasurements unwrapped = Cumulative(wrapped);
  for (const auto& m : unwrapped.stations) beyond_180 += std::fabs(m.value[kRangePhi]) > M_PI;
  ASSERT_GE(beyond_180, 1) << "the cumulative trace must leave (-pi, pi]";

  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<FreeCoefficient> free = {
      {CurveId::kCm0T, {1}, {truth.aero.c_m0_t.coefficients[1] * 1.2}, {-inf}, {inf}},
      {CurveId::kClp, {0}, {truth.aero.c_lp.coefficients[0] * 0.7}, {-inf}, {inf}}};
  estimation::FitOptions o;
  o.tie_yaw_to_pitch = true;
  const FitResult a = estimation::FitRange({wrapped}, truth.aero, free, o);
  const FitResult b = estimation::FitRange({shifted}, truth.aero, free, o);
  const FitResult c = estimation::FitRange({unwrapped}, truth.aero, free, o);
  for (const FitResult* r : {&a, &b, &c}) {
    ASSERT_TRUE(r->converged) << r->termination;
    ASSERT_EQ(r->aero.size(), 2u);
  }
  // The same fit: chi-square to 1e-8 relative, every estimate to 1e-4 of its sigma
  // (the forms differ only in the rounding of the data's 2 pi offsets, 1e-15 rad
  // against a roll sigma of 9e-3 rad; the optimiser stops within its tolerance).
  for (const FitResult* r : {&b, &c}) {
    EXPECT_NEAR(r->chi_square, a.chi_square, 1e-8 * a.chi_square);
    for (std::size_t i = 0; i < a.aero.size(); ++i) {
      EXPECT_NEAR(r->aero[i].value, a.aero[i].value, 1e-4 * a.aero[i].sigma) << a.aero[i].name;
      EXPECT_NEAR(r->aero[i].sigma, a.aero[i].sigma, 1e-6 * a.aero[i].sigma) << a.aero[i].name;
    }
  }
  // And it is the right fit: the estimates within 3 sigma of the truth, chi-square
  // per degree of freedom near 1.
  EXPECT_NEAR(a.aero[0].value, truth.aero.c_m0_t.coefficients[1], 3 * a.aero[0].sigma);
  EXPECT_NEAR(a.aero[1].value, truth.aero.c_lp.coefficients[0], 3 * a.aero[1].sigma);
  EXPECT_LT(a.reduced_chi_square, 1.5);
}

}  // namespace range_fit_angle_forms_test
}  // namespace aerofit

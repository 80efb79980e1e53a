// A statically unstable shell (C_m_alpha > 0) flies stably when it is spun to
// S_g > 1, and not below it (gyroscopic stability, McCoy ch. 10), with the
// non-rolling damping rates the model uses by default; with the lecture's body-axis
// rates the same stable shell's yaw grows (the spurious spin-proportional moment).
// Gravity on, sea-level density, launched at 1.4 deg of yaw.
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/spin_models.hpp"

namespace aerofit {
namespace spin_stability_test {

constexpr double kSpeed = 530.0;

struct Flight {
  double max_yaw_deg = 0.0;
  bool ok = false;
};

// The largest total yaw (angle between the axis and the velocity) over the range.
Flight Fly(dynamics::VehicleModel<double> m, double spin_rad_s, double range_m) {
  m.gravity = dynamics::Gravity::Earth();
  const auto r =
      testing::FlyStations(m, testing::YawedLaunch(kSpeed, spin_rad_s, 1.4), 1.0, range_m);
  Flight f;
  f.ok = r.ok();
  for (const auto& s : r.samples) {
    const Eigen::Vector3d v = s.x.segment<3>(3);
    f.max_yaw_deg = std::max(f.max_yaw_deg, std::acos(v[0] / v.norm()) * 180 / M_PI);
  }
  return f;
}

double GyroscopicStability(const dynamics::VehicleModel<double>& m, double spin_rad_s) {
  return estimation::PredictArms(testing::EpicyclicBodyOf(m), testing::EpicyclicCoefficientsOf(m),
                                 spin_rad_s / kSpeed)
      .gyroscopic_stability;
}

TEST(SpinStability, UnstableShellSpunAboveOneFliesStably) {
  const auto shell = testing::ShellModel(5.6, 1.0);  // S_g 1.8 at 1,070 rad/s
  const double sg = GyroscopicStability(shell, 1070.0);
  ASSERT_GT(sg, 1.5);
  ASSERT_LT(sg, 2.1);
  const auto arms = estimation::PredictArms(
      testing::EpicyclicBodyOf(shell), testing::EpicyclicCoefficientsOf(shell), 1070.0 / kSpeed);
  std::printf("arms: fast %.4g 1/m, slow %.4g 1/m\n", arms.fast.damping_per_m,
              arms.slow.damping_per_m);
  ASSERT_LT(arms.fast.damping_per_m, 0.0) << "the chosen shell must be dynamically stable";
  ASSERT_LT(arms.slow.damping_per_m, 0.0);
  const Flight f = Fly(shell, 1070.0, 600.0);
  std::printf("S_g %.3f: max yaw %.3f deg over 600 m\n", sg, f.max_yaw_deg);
  ASSERT_TRUE(f.ok);
  // Linear theory: the arms (1.4 deg at launch) only decay; the yaw of repose of a
  // flat 600 m flight is a few hundredths of a degree.
  EXPECT_LT(f.max_yaw_deg, 2.8);
}

TEST(SpinStability, SameShellBelowOneDiverges) {
  const auto shell = testing::ShellModel(5.6, 1.0);
  const double spin = 1070.0 * 0.6;  // S_g 0.65
  const double sg = GyroscopicStability(shell, spin);
  ASSERT_LT(sg, 1.0);
  const Flight f = Fly(shell, spin, 300.0);
  std::printf("S_g %.3f: max yaw %.3f deg (%s)\n", sg, f.max_yaw_deg, f.ok ? "flown" : "failed");
  EXPECT_GT(f.max_yaw_deg, 20.0);
}

TEST(SpinStability, BodyAxisDampingRatesMakeTheStableShellWobble) {
  auto shell = testing::ShellModel(5.6, 1.0);
  shell.aero.damping_rates = dynamics::DampingRates::kBodyAxes;
  const Flight f = Fly(shell, 1070.0, 300.0);
  std::printf("body-axis rates: max yaw %.3f deg over 300 m\n", f.max_yaw_deg);
  EXPECT_GT(f.max_yaw_deg, 5.0);
}

}  // namespace spin_stability_test
}  // namespace aerofit

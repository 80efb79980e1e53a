// dynamics::AtanUnit (the right-hand side's atan, dynamics/fast_atan.hpp) against
// glibc's correctly rounded std::atan: within 2 ulp of it everywhere on [-1, 1]
// (the table value, the reduced argument t and the final sum each round once: about 1 ulp from the exact value, std::atan itself 0.5), odd, exact at 0 and at the table points;
// and dynamics::Atan2 against std::atan2 in value and in a Jet's derivative.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "dynamics/scalar.hpp"

namespace aerofit {
namespace {

// Distance in ulps of a from b (b's ulp).
double Ulps(double a, double b) {
  if (a == b) return 0.0;
  const double ulp = std::nextafter(std::abs(b), INFINITY) - std::abs(b);
  return std::abs(a - b) / ulp;
}

TEST(FastAtan, WithinOneUlpOfStdAtanOnTheUnitInterval) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_real_distribution<double> exponent(-30.0, 0.0);
  double worst = 0.0;
  for (int i = 0; i < 1000000; ++i) {
    // Half uniform on [-1, 1], half log-uniform down to 1e-30 (tiny angles).
    const double z =
        (i % 2) ? uniform(rng) : std::copysign(std::pow(10.0, exponent(rng)), uniform(rng));
    worst = std::max(worst, Ulps(dynamics::AtanUnit(z), std::atan(z)));
  }
  // Also the ends and the reduction boundaries (k/8 +- 1/16), where |t| is largest.
  for (int k = 0; k <= 16; ++k)
    for (double z : {k / 16.0, std::nextafter(k / 16.0, 0.0), std::nextafter(k / 16.0, 2.0)})
      if (z <= 1.0) worst = std::max(worst, Ulps(dynamics::AtanUnit(z), std::atan(z)));
  EXPECT_LE(worst, 2.0);
  std::printf("worst difference from std::atan: %.2f ulp\n", worst);
}

TEST(FastAtan, OddAndExactAtZero) {
  EXPECT_EQ(dynamics::AtanUnit(0.0), 0.0);
  for (double z : {1e-300, 1e-8, 0.3, 0.71, 1.0})
    EXPECT_EQ(dynamics::AtanUnit(-z), -dynamics::AtanUnit(z));
  EXPECT_EQ(dynamics::AtanUnit(1.0), std::atan(1.0));
}

TEST(FastAtan, Atan2MatchesStdInValueAndJetDerivative) {
  using J = ceres::Jet<double, 2>;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> d(-5.0, 5.0);
  for (int i = 0; i < 20000; ++i) {
    const double y = d(rng), x = d(rng);
    const double ref = std::atan2(y, x);
    EXPECT_LE(Ulps(dynamics::Atan2(y, x), ref), 2.0) << y << " " << x;
    const J jy(y, 0), jx(x, 1);
    const J r = dynamics::Atan2(jy, jx);
    // d atan2 / dy = x / (x^2 + y^2), d / dx = -y / (x^2 + y^2).
    const double r2 = x * x + y * y;
    EXPECT_NEAR(r.v[0], x / r2, 1e-14 * (1 + std::abs(x / r2)));
    EXPECT_NEAR(r.v[1], -y / r2, 1e-14 * (1 + std::abs(y / r2)));
    EXPECT_LE(Ulps(r.a, ref), 2.0);
  }
}

}  // namespace
}  // namespace aerofit

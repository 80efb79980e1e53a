// The inlined atan2 of the right-hand side (aerofit/dynamics/scalar.hpp, atan_kernel.hpp),
// with y / x or with a given 1 / x, against glibc's atan2, the independent reference:
// within 2 or 3 ulp where the kernel is used, identical elsewhere, and the special
// values passed through.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "aerofit/dynamics/scalar.hpp"

namespace aerofit {
namespace atan_kernel_test {

double UlpsApart(double a, double b) {
  const double ulp = std::nextafter(std::abs(b), INFINITY) - std::abs(b);
  return std::abs(a - b) / ulp;
}

TEST(AtanKernel, WithinTwoUlpOfAtan2WhereUsed) {
  // Random directions within the kernel's range, at magnitudes from 1e-300 to 1e300,
  // and small ratios down to 1e-12, where the relative accuracy of t + t z P / Q
  // matters most.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ratio(-dynamics::kAtanKernelMaxArgument,
                                               dynamics::kAtanKernelMaxArgument);
  std::uniform_real_distribution<double> exponent(-300, 300);
  double worst = 0, worst_inverse = 0;
  for (int i = 0; i < 2'000'000; ++i) {
    double t = ratio(rng);
    if (i % 4 == 1) t *= 1e-4;
    if (i % 4 == 2) t *= 1e-12;
    const double x = std::pow(10.0, exponent(rng) * (i % 2));
    const double y = t * x;
    worst = std::max(worst, UlpsApart(dynamics::Atan2(y, x), std::atan2(y, x)));
    worst_inverse = std::max(
        worst_inverse, UlpsApart(dynamics::Atan2WithInverse(y, x, 1.0 / x), std::atan2(y, x)));
  }
  // 1 ulp from the kernel against atan (measured), up to 1 from rounding y / x.
  EXPECT_LE(worst, 2.0);
  // y * (1 / x) rounds twice: up to one more ulp.
  EXPECT_LE(worst_inverse, 3.0);
  std::printf("worst: %.2f ulp (y / x), %.2f ulp (y * (1 / x))\n", worst, worst_inverse);
}

TEST(AtanKernel, IdenticalToAtan2OutsideItsRange) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  int outside = 0;
  for (int i = 0; i < 200'000; ++i) {
    const double a = angle(rng);
    const double x = std::cos(a), y = std::sin(a);
    if (x > 0 && std::abs(y) <= dynamics::kAtanKernelMaxArgument * x) continue;
    ++outside;
    EXPECT_EQ(dynamics::Atan2(y, x), std::atan2(y, x));
  }
  EXPECT_GT(outside, 100'000);
}

TEST(AtanKernel, SpecialValues) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(dynamics::Atan2(0.0, 1.0), 0.0);
  EXPECT_TRUE(std::signbit(dynamics::Atan2(-0.0, 1.0)));
  EXPECT_EQ(dynamics::Atan2(0.0, -1.0), M_PI);
  EXPECT_EQ(dynamics::Atan2(1.0, 0.0), M_PI / 2);
  EXPECT_EQ(dynamics::Atan2(1.0, inf), 0.0);
  EXPECT_EQ(dynamics::Atan2(inf, 1.0), M_PI / 2);
  EXPECT_TRUE(std::isnan(dynamics::Atan2(nan, 1.0)));
  EXPECT_TRUE(std::isnan(dynamics::Atan2(1.0, nan)));
  // At the edge of the range the kernel and atan2 meet.
  const double edge = dynamics::kAtanKernelMaxArgument;
  EXPECT_LE(UlpsApart(dynamics::Atan2(edge, 1.0), std::atan2(edge, 1.0)), 2.0);
}

}  // namespace atan_kernel_test
}  // namespace aerofit

// estimation/toolkit/angle_wrap.hpp, the one angle wrap of the estimator: the wrapped
// difference lies in [-pi, pi], differs from the difference by whole turns, and a
// Jet keeps the difference's derivative (the turns are a constant of the step).
#include "estimation/toolkit/angle_wrap.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

namespace aerofit::estimation {
namespace angle_wrap_test {

TEST(AngleWrap, WholeTurnsToWithinHalfATurn) {
  for (double d = -50.0; d <= 50.0; d += 0.37) {
    const double w = WrappedAngleDifference(d);
    EXPECT_LE(std::abs(w), M_PI * (1 + 1e-15)) << d;
    const double turns = (d - w) / (2 * M_PI);
    EXPECT_NEAR(turns, std::round(turns), 1e-12) << d;
  }
  // A roll of 180.25 deg against -179.75 deg (the same attitude) differs by nothing.
  EXPECT_NEAR(WrappedAngleDifference((180.25 - -179.75) * M_PI / 180), 0.0, 1e-14);
}

TEST(AngleWrap, JetKeepsTheDerivative) {
  using J = ceres::Jet<double, 2>;
  const J d(7.0, 0);  // 7 rad: one turn off
  const J w = WrappedAngleDifference(d);
  EXPECT_NEAR(w.a, 7.0 - 2 * M_PI, 1e-15);
  EXPECT_EQ(w.v[0], 1.0);
  EXPECT_EQ(w.v[1], 0.0);
}

}  // namespace angle_wrap_test
}  // namespace aerofit::estimation

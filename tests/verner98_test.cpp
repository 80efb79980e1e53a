// Verner 9(8) against analytic solutions: the order of the step (9) and of the
// interpolant (8) measured on a nonlinear, non-autonomous problem, accuracy over many
// oscillator cycles, the interpolant between steps, and derivatives through a Jet.
// The tableau's order conditions were checked in 45-digit arithmetic when it was
// transcribed (dynamics/verner98_tableau.hpp); these tests measure them again in
// double, so a wrong coefficient shows as a lost order.
#include "dynamics/verner98.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace aerofit {
namespace verner98_test {

using Vec2 = Eigen::Matrix<double, 2, 1>;

// y' = y^2, y(0) = 1: y = 1 / (1 - t), with t carried as a second state (t' = 1).
// Nonlinear, so the elementary differentials of the order conditions are present, not
// only those of a linear problem. (The step's order is measured on this one: on
// y' = -2 t y^2 below the leading error term nearly vanishes, and it showed 10.)
struct Quadratic {
  bool operator()(double, const Vec2& x, Vec2* xd) const {
    (*xd)[0] = x[0] * x[0];
    (*xd)[1] = 1.0;
    return true;
  }
};
double QuadraticExact(double t) { return 1.0 / (1.0 - t); }

// y' = -2 t y^2, y(0) = 1: y = 1 / (1 + t^2), t again a state. Its interpolant error
// is in the asymptotic range at steps of 0.4 and 0.2, where y' = y^2 near its pole
// is not yet, and at smaller steps meets rounding (1e-14).
struct Riccati {
  bool operator()(double, const Vec2& x, Vec2* xd) const {
    (*xd)[0] = -2.0 * x[1] * x[0] * x[0];
    (*xd)[1] = 1.0;
    return true;
  }
};
double RiccatiExact(double t) { return 1.0 / (1.0 + t * t); }

template <typename T>
struct Oscillator {
  double omega;
  bool operator()(double, const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 2, 1>* xd) const {
    (*xd)[0] = x[1];
    (*xd)[1] = -omega * omega * x[0];
    return true;
  }
};

// Fixed steps: a tolerance so loose that every step is accepted, and no growth.
dynamics::RungeKuttaSettings FixedStep(double h) {
  dynamics::RungeKuttaSettings s;
  s.relative_tolerance = s.absolute_tolerance = 1e6;
  s.initial_step_s = s.max_step_s = h;
  return s;
}

TEST(Verner98, NinthOrderConvergenceWithFixedSteps) {
  // To t = 0.8 (y = 5) in 8 and 16 steps: errors 8e-9 and 1e-11, far above rounding
  // (1e-15 of y; at half these steps the error meets it and the ratio scatters).
  auto run = [](double h) {
    dynamics::Verner98<double, 2, Quadratic> st(Quadratic{}, FixedStep(h));
    st.Start(0.0, Vec2(1.0, 0.0));
    while (st.t() < 0.8 - 1e-12) EXPECT_EQ(st.Step(0.8), dynamics::IntegrationStatus::kOk);
    return std::abs(st.y()[0] - QuadraticExact(0.8));
  };
  const double e1 = run(0.1), e2 = run(0.05);
  const double order = std::log2(e1 / e2);
  std::printf("Verner 9(8) fixed-step errors %.3g %.3g, observed order %.2f\n", e1, e2, order);
  // Global error ~ h^9 (measured 9.6: the next term of the error still adds to the
  // larger step's). A wrong coefficient drops the order to 8 or below.
  EXPECT_GT(order, 8.5);
  EXPECT_LT(order, 10.0);
}

TEST(Verner98, InterpolantIsEighthOrder) {
  // One step from the exact state at t = 0.3; the interpolant at mid-step has a local
  // error ~ h^9 (order 8), larger than the step's own h^10.
  auto mid_error = [](double h) {
    dynamics::Verner98<double, 2, Riccati> st(Riccati{}, FixedStep(h));
    st.Start(0.3, Vec2(RiccatiExact(0.3), 0.3));
    EXPECT_EQ(st.Step(10.0), dynamics::IntegrationStatus::kOk);
    const double t = 0.3 + 0.5 * h;
    return std::abs(st.Interpolate(t)[0] - RiccatiExact(t));
  };
  const double e1 = mid_error(0.4), e2 = mid_error(0.2);
  const double order = std::log2(e1 / e2) - 1.0;
  std::printf("Verner 9(8) interpolant errors %.3g %.3g, observed order %.2f\n", e1, e2, order);
  EXPECT_GT(order, 7.4);
  EXPECT_LT(order, 8.8);
}

TEST(Verner98, InterpolantMatchesTheStepAtItsEnds) {
  dynamics::Verner98<double, 2, Quadratic> st(Quadratic{}, FixedStep(0.1));
  st.Start(0.0, Vec2(1.0, 0.0));
  st.Step(10.0);
  const double y_first = st.y()[0];
  st.Step(10.0);
  // theta = 0 gives the step's start exactly. theta = 1 gives the 9th-order weights
  // (b_i(1) = b_i to 1e-35 in exact arithmetic), so the step's end; in double the
  // power-basis sum of coefficients up to 1.3e4 in size cancels to about 1e-12 h |f|.
  EXPECT_EQ(st.Interpolate(st.last_step_start())[0], y_first);
  EXPECT_NEAR(st.Interpolate(st.t())[0], st.y()[0], 1e-11);
  EXPECT_FALSE(st.dense_failed());
}

double MaxOscillatorError(double rtol, int checks_per_step, long* evaluations) {
  const double omega = 2 * M_PI * 10;  // 30 cycles in 3 s
  dynamics::RungeKuttaSettings s;
  s.relative_tolerance = s.absolute_tolerance = rtol;
  dynamics::Verner98<double, 2, Oscillator<double>> st(Oscillator<double>{omega}, s);
  EXPECT_EQ(st.Start(0.0, Vec2(1.0, 0.0)), dynamics::IntegrationStatus::kOk);
  double worst = 0;
  while (st.t() < 3.0) {
    const double ta = st.t();
    EXPECT_EQ(st.Step(3.0), dynamics::IntegrationStatus::kOk);
    for (int k = 0; k <= checks_per_step; ++k) {
      const double t = checks_per_step > 0 ? ta + (st.t() - ta) * k / checks_per_step : st.t();
      const Vec2 y = checks_per_step > 0 ? st.Interpolate(t) : st.y();
      worst = std::max(worst, std::abs(y[0] - std::cos(omega * t)));
      worst = std::max(worst, std::abs(y[1] + omega * std::sin(omega * t)) / omega);
    }
  }
  *evaluations = st.evaluations();
  return worst;
}

TEST(Verner98, OscillatorOverThirtyCyclesIsAccurate) {
  long ev = 0;
  // The global error of 30 cycles stays within a small multiple of the tolerance (the
  // phase error accumulating over a few hundred steps), as for DOP853.
  for (double rtol : {1e-7, 1e-9, 1e-11}) {
    EXPECT_LT(MaxOscillatorError(rtol, 0, &ev), 100 * rtol) << rtol;
  }
}

TEST(Verner98, InterpolantBetweenStepsIsAsAccurateAsTheSteps) {
  long ev = 0;
  const double at_steps = MaxOscillatorError(1e-10, 0, &ev);
  const double between = MaxOscillatorError(1e-10, 8, &ev);
  std::printf("Oscillator at rtol 1e-10: %.3g at steps, %.3g between\n", at_steps, between);
  EXPECT_LT(between, 3 * at_steps + 1e-12);
}

TEST(Verner98, JetDerivativeOfTheFinalStateIsExact) {
  // x(T) = x0 cos(w T) + v0 sin(w T) / w: d x(T) / d x0 = cos(w T),
  // d x(T) / d v0 = sin(w T) / w, through the stepper's arithmetic on Jets.
  using J = ceres::Jet<double, 2>;
  using VecJ = Eigen::Matrix<J, 2, 1>;
  const double omega = 3.0, t_end = 5.0;
  dynamics::RungeKuttaSettings s;
  s.relative_tolerance = s.absolute_tolerance = 1e-12;
  dynamics::Verner98<J, 2, Oscillator<J>> st(Oscillator<J>{omega}, s);
  st.Start(0.0, VecJ(J(1.0, 0), J(0.5, 1)));
  while (st.t() < t_end) ASSERT_EQ(st.Step(t_end), dynamics::IntegrationStatus::kOk);
  EXPECT_NEAR(st.y()[0].v[0], std::cos(omega * t_end), 1e-9);
  EXPECT_NEAR(st.y()[0].v[1], std::sin(omega * t_end) / omega, 1e-9);
  const double mid = 0.5 * (st.last_step_start() + t_end);
  EXPECT_NEAR(st.Interpolate(mid)[0].v[0], std::cos(omega * mid), 1e-9);
}

}  // namespace verner98_test
}  // namespace aerofit

// DOP853 against analytic solutions: a harmonic oscillator (step solution and the
// 7th-order dense output between steps) and the order of convergence.
#include "dynamics/dop853.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dynamics/propagate.hpp"

namespace aerofit {
namespace dop853_test {

using Vec2 = Eigen::Matrix<double, 2, 1>;

struct Oscillator {
  double omega;
  bool operator()(double, const Vec2& x, Vec2* xd) const {
    (*xd)[0] = x[1];
    (*xd)[1] = -omega * omega * x[0];
    return true;
  }
};

double MaxErrorOverCycles(double rtol, int samples_per_step_check, long* evaluations) {
  const double omega = 2 * M_PI * 10;  // 10 Hz, 30 cycles in 3 s
  dynamics::RungeKuttaSettings s;
  s.relative_tolerance = rtol;
  s.absolute_tolerance = rtol;
  dynamics::Dop853<double, 2, Oscillator> st(Oscillator{omega}, s);
  Vec2 x0(1.0, 0.0);
  EXPECT_EQ(st.Start(0.0, x0), dynamics::IntegrationStatus::kOk);
  double worst = 0;
  while (st.t() < 3.0) {
    const double ta = st.t();
    EXPECT_EQ(st.Step(3.0), dynamics::IntegrationStatus::kOk);
    const double tb = st.t();
    for (int k = 0; k <= samples_per_step_check; ++k) {
      const double t = ta + (tb - ta) * k / std::max(1, samples_per_step_check);
      const Vec2 y = samples_per_step_check > 0 ? st.Interpolate(t) : st.y();
      const double tt = samples_per_step_check > 0 ? t : tb;
      worst = std::max(worst, std::abs(y[0] - std::cos(omega * tt)));
      worst = std::max(worst, std::abs(y[1] + omega * std::sin(omega * tt)) / omega);
    }
  }
  *evaluations = st.evaluations();
  return worst;
}

TEST(Dop853, HarmonicOscillatorStepsAreAccurate) {
  long ev = 0;
  // Global error of an accurate method on 30 cycles stays within a small multiple
  // (here 100x, the phase error accumulating over ~500 steps) of the tolerance.
  for (double rtol : {1e-7, 1e-9, 1e-11}) EXPECT_LT(MaxErrorOverCycles(rtol, 0, &ev), 100 * rtol);
}

TEST(Dop853, DenseOutputIsAsAccurateAsTheSteps) {
  long ev = 0;
  const double at_steps = MaxErrorOverCycles(1e-10, 0, &ev);
  const double between = MaxErrorOverCycles(1e-10, 8, &ev);
  // The 7th-order interpolant adds an error below the 8th-order step error's order.
  EXPECT_LT(between, 3 * at_steps + 1e-12);
}

TEST(Dop853, EighthOrderConvergenceWithFixedSteps) {
  // Fixed steps (huge tolerance, fixed initial step, no growth) -> error ~ h^8.
  const double omega = 1.0;
  auto run = [&](double h) {
    dynamics::RungeKuttaSettings s;
    s.relative_tolerance = 1e6;
    s.absolute_tolerance = 1e6;
    s.initial_step_s = h;
    s.max_step_s = h;
    dynamics::Dop853<double, 2, Oscillator> st(Oscillator{omega}, s);
    st.Start(0.0, Vec2(1.0, 0.0));
    while (st.t() < 4.0 - 1e-12) st.Step(4.0);
    return std::abs(st.y()[0] - std::cos(4.0));
  };
  const double e1 = run(0.4), e2 = run(0.2);
  const double order = std::log2(e1 / e2);
  std::printf("DOP853 fixed-step errors %.3g %.3g, observed order %.2f\n", e1, e2, order);
  EXPECT_GT(order, 7.3);
  EXPECT_LT(order, 9.0);
}

}  // namespace dop853_test
}  // namespace aerofit

// Coefficient curves and the C1 Hermite interpolant against exact polynomials,
// one-sided derivatives and finite differences.
#include "aerofit/dynamics/curve.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "aerofit/dynamics/hermite.hpp"

namespace aerofit {
namespace curve_test {

using dynamics::Curve;
using dynamics::CurveArgument;
using dynamics::CurvePoint;
using dynamics::HermiteEvaluate;

// Deliberately non-uniform: ratios of neighbouring spacings from 0.25 to 4.
const std::vector<double> kNodes = {-0.7, -0.5, -0.1, 0.0, 0.05, 0.3, 0.9, 1.0};

double Quadratic(double x) { return 0.4 - 1.7 * x + 2.3 * x * x; }
double Smooth(double x) { return std::sin(2.0 * x) + 0.3 * std::exp(x); }

CurvePoint<double> AtAlpha(double alpha) { return {alpha, 0.0, 0.0, 0.0}; }

// The slope at each node is the derivative of the parabola through it and its
// neighbours (one-sided parabola at the ends), which is exact for a quadratic, and
// a cubic Hermite piece with exact end values and slopes reproduces a quadratic.
// So the interpolant equals the quadratic everywhere in [x0, xn], end intervals
// included. Tolerance: a few ulps of values O(5).
TEST(Curve, HermiteReproducesQuadraticOnNonUniformNodes) {
  std::vector<double> y;
  for (double x : kNodes) y.push_back(Quadratic(x));
  for (int k = 0; k <= 1700; ++k) {
    const double x = kNodes.front() + (kNodes.back() - kNodes.front()) * k / 1700.0;
    EXPECT_NEAR(HermiteEvaluate(kNodes, y.data(), x), Quadratic(x), 1e-14) << x;
  }
  // The same through the Curve interface, under both argument kinds used for tables.
  const auto c = Curve<double>::Table(CurveArgument::kAlpha, kNodes, y);
  EXPECT_NEAR(c.Evaluate(AtAlpha(0.123)), Quadratic(0.123), 1e-14);
}

// A cubic is NOT reproduced (the slopes are only second-order), which shows the
// previous test is not passing for a trivial reason such as linear interpolation
// being mistaken for Hermite: here the interpolant must differ from the cubic.
TEST(Curve, HermiteDoesNotReproduceCubic) {
  std::vector<double> y;
  for (double x : kNodes) y.push_back(x * x * x);
  double worst = 0;
  for (int k = 0; k <= 200; ++k) {
    const double x = kNodes.front() + (kNodes.back() - kNodes.front()) * k / 200.0;
    worst = std::max(worst, std::abs(HermiteEvaluate(kNodes, y.data(), x) - x * x * x));
  }
  EXPECT_GT(worst, 1e-4);
}

// Value and first derivative continuous at every interior node, for data that is not
// a polynomial. The derivative comes from a Jet argument, so it is the exact
// derivative of the piece on each side, taken at node -+ 1e-9 (each side's slope
// differs from its value at the node by <= 1e-9 |f''|, |f''| < 1e3 here).
TEST(Curve, HermiteIsC1AtInteriorNodes) {
  using J = ceres::Jet<double, 1>;
  std::vector<double> y;
  for (double x : kNodes) y.push_back(Smooth(x));
  const double d = 1e-9;
  for (std::size_t i = 1; i + 1 < kNodes.size(); ++i) {
    const double x = kNodes[i];
    const J left = HermiteEvaluate(kNodes, y.data(), J(x - d, 0));
    const J right = HermiteEvaluate(kNodes, y.data(), J(x + d, 0));
    EXPECT_NEAR(left.a, y[i], 1e-8) << "node " << i;
    EXPECT_NEAR(right.a, y[i], 1e-8) << "node " << i;
    EXPECT_NEAR(left.v[0], right.v[0], 1e-6) << "node " << i;
    // And the common slope is the 3-point parabola's, eq of HermiteSlope, computed
    // here independently: derivative at x_i of the parabola through i-1, i, i+1.
    const double x0 = kNodes[i - 1], x1 = kNodes[i], x2 = kNodes[i + 1];
    const double parabola_slope = y[i - 1] * (x1 - x2) / ((x0 - x1) * (x0 - x2)) +
                                  y[i] * (2 * x1 - x0 - x2) / ((x1 - x0) * (x1 - x2)) +
                                  y[i + 1] * (x1 - x0) / ((x2 - x0) * (x2 - x1));
    EXPECT_NEAR(right.v[0], parabola_slope, 1e-6) << "node " << i;
  }
}

// Documented policy: outside the node range the end value is held (no
// extrapolation), with zero slope.
TEST(Curve, HermiteHoldsEndValuesOutsideRange) {
  using J = ceres::Jet<double, 1>;
  std::vector<double> y;
  for (double x : kNodes) y.push_back(Smooth(x));
  for (double x : {-5.0, -0.7000001, -0.7}) {
    EXPECT_EQ(HermiteEvaluate(kNodes, y.data(), x), y.front()) << x;
    EXPECT_EQ(HermiteEvaluate(kNodes, y.data(), J(x, 0)).v[0], 0.0) << x;
  }
  for (double x : {1.0, 1.0000001, 30.0}) {
    EXPECT_EQ(HermiteEvaluate(kNodes, y.data(), x), y.back()) << x;
    EXPECT_EQ(HermiteEvaluate(kNodes, y.data(), J(x, 0)).v[0], 0.0) << x;
  }
}

// Polynomial: Horner's evaluation equals the power sum sum_k c_k x^k, for each
// argument kind. Tolerance: relative round-off of a degree-4 sum.
TEST(Curve, PolynomialEqualsPowerSum) {
  const std::vector<double> c = {0.3, -1.1, 0.0, 2.5, -0.75};
  const CurvePoint<double> p{0.21, -0.13, 0.37, 2.7};
  for (auto arg : {CurveArgument::kAlpha, CurveArgument::kBeta, CurveArgument::kAlphaTotal,
                   CurveArgument::kMach}) {
    const auto curve = Curve<double>::Polynomial(arg, c);
    const double x = Curve<double>::ArgumentValue(arg, p);
    double sum = 0, mag = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
      sum += c[k] * std::pow(x, static_cast<double>(k));
      mag += std::abs(c[k] * std::pow(x, static_cast<double>(k)));
    }
    EXPECT_NEAR(curve.Evaluate(p), sum, 1e-15 * mag) << static_cast<int>(arg);
  }
  EXPECT_EQ(Curve<double>::Constant(0.42).Evaluate(p), 0.42);
}

// A (Mach, angle) table: tensor-product Hermite. Each 1-D pass reproduces
// quadratics, and the operator is linear in the values, so any f = g(M) h(a) with
// g, h quadratic, and sums of such, are reproduced; in particular a function
// linear in both Mach and angle (bilinear) and one quadratic in both.
TEST(Curve, MachTableReproducesTensorQuadratics) {
  const std::vector<double> angles = {0.0, 0.05, 0.15, 0.2, 0.4, 0.7};
  const std::vector<double> machs = {0.8, 1.1, 1.5, 2.5, 4.0};
  auto bilinear = [](double m, double a) { return 0.2 + 0.3 * m - 1.2 * a + 0.7 * m * a; };
  auto biquadratic = [](double m, double a) {
    return (1 + 0.2 * m - 0.05 * m * m) * (0.3 - a + 2 * a * a) + 0.1 * m * m;
  };
  for (auto f : {std::function<double(double, double)>(bilinear),
                 std::function<double(double, double)>(biquadratic)}) {
    Curve<double> c;
    c.form = Curve<double>::Form::kTableMach;
    c.argument = CurveArgument::kAlphaTotal;
    c.nodes = angles;
    c.mach_nodes = machs;
    for (double m : machs)
      for (double a : angles) c.values.push_back(f(m, a));
    std::string error;
    ASSERT_TRUE(c.IsValid(&error)) << error;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> um(0.8, 4.0), ua(0.0, 0.7);
    for (int k = 0; k < 200; ++k) {
      const double m = um(rng), a = ua(rng);
      // Values O(1): a few ulps per pass.
      EXPECT_NEAR(c.Evaluate(CurvePoint<double>{0.0, 0.0, a, m}), f(m, a), 1e-13);
    }
  }
}

// Jet derivatives with respect to the table's node values, the way a fit sees
// them, against central differences of the double curve. The interpolant is
// linear in the values, so the central difference has no truncation error; only
// round-off, ~1e-16 / 1e-4 = 1e-12.
TEST(Curve, JetDerivativeWithRespectToNodeValuesEqualsFiniteDifference) {
  constexpr int kN = 8;
  using J = ceres::Jet<double, kN>;
  ASSERT_EQ(kNodes.size(), static_cast<std::size_t>(kN));
  std::vector<double> y;
  for (double x : kNodes) y.push_back(Smooth(x));
  const auto curve = Curve<double>::Table(CurveArgument::kAlpha, kNodes, y);
  Curve<J> cj = curve.cast<J>();
  for (int i = 0; i < kN; ++i) cj.values[i].v[i] = 1.0;
  for (double alpha : {-0.69, -0.3, -0.05, 0.01, 0.2, 0.6, 0.95}) {
    const J v = cj.Evaluate(AtAlpha(alpha));
    EXPECT_NEAR(v.a, curve.Evaluate(AtAlpha(alpha)), 1e-15);
    for (int i = 0; i < kN; ++i) {
      const double h = 1e-4;
      Curve<double> plus = curve, minus = curve;
      plus.values[i] += h;
      minus.values[i] -= h;
      const double fd = (plus.Evaluate(AtAlpha(alpha)) - minus.Evaluate(AtAlpha(alpha))) / (2 * h);
      EXPECT_NEAR(v.v[i], fd, 1e-10) << "alpha " << alpha << " node " << i;
    }
  }
}

// Jet derivative with respect to the argument (a Jet state through a fixed
// table, and through a polynomial) against a central difference with step 1e-6:
// truncation h^2/6 |f'''| < 1e-12 * 1e3, round-off 1e-16 / 1e-6 = 1e-10.
TEST(Curve, JetDerivativeWithRespectToArgumentEqualsFiniteDifference) {
  using J = ceres::Jet<double, 1>;
  std::vector<double> y;
  for (double x : kNodes) y.push_back(Smooth(x));
  const auto table = Curve<double>::Table(CurveArgument::kAlpha, kNodes, y);
  const auto poly = Curve<double>::Polynomial(CurveArgument::kAlpha, {0.3, -1.1, 0.0, 2.5});
  const auto table_j = table.cast<J>();
  const auto poly_j = poly.cast<J>();
  const double h = 1e-6;
  for (double alpha : {-0.6, -0.33, -0.02, 0.11, 0.5, 0.97}) {
    const CurvePoint<J> pj{J(alpha, 0), J(0.0), J(0.0), J(0.0)};
    for (const auto& [c, cj] : {std::pair{&table, &table_j}, std::pair{&poly, &poly_j}}) {
      const double fd =
          (c->Evaluate(AtAlpha(alpha + h)) - c->Evaluate(AtAlpha(alpha - h))) / (2 * h);
      EXPECT_NEAR(cj->Evaluate(pj).v[0], fd, 1e-8) << alpha;
    }
    // A fixed (double) table at a Jet argument, straight through HermiteEvaluate.
    const J direct = HermiteEvaluate(kNodes, y.data(), J(alpha, 0));
    EXPECT_NEAR(direct.v[0], table_j.Evaluate(pj).v[0], 1e-12);  // same formula
  }
}

TEST(Curve, IsValidCatchesBadShapes) {
  std::string error;
  EXPECT_TRUE(Curve<double>::Table(CurveArgument::kAlpha, {0, 1, 2}, {1, 2, 3}).IsValid(&error));
  EXPECT_FALSE(Curve<double>::Table(CurveArgument::kAlpha, {0, 2, 1}, {1, 2, 3}).IsValid(&error))
      << "non-monotonic nodes accepted";
  EXPECT_FALSE(Curve<double>::Table(CurveArgument::kAlpha, {0, 1, 1}, {1, 2, 3}).IsValid(&error))
      << "repeated node accepted";
  EXPECT_FALSE(Curve<double>::Table(CurveArgument::kAlpha, {0, 1, 2}, {1, 2}).IsValid(&error))
      << "size mismatch accepted";
  EXPECT_FALSE(Curve<double>::Table(CurveArgument::kAlpha, {0}, {1}).IsValid(&error))
      << "one node accepted";
  EXPECT_FALSE(Curve<double>::Polynomial(CurveArgument::kAlpha, {}).IsValid(&error))
      << "empty polynomial accepted";
  EXPECT_FALSE(Curve<double>::Polynomial(CurveArgument::kNone, {1, 2}).IsValid(&error))
      << "polynomial without argument accepted";
  Curve<double> m;
  m.form = Curve<double>::Form::kTableMach;
  m.argument = CurveArgument::kAlphaTotal;
  m.nodes = {0, 0.1, 0.2};
  m.mach_nodes = {1, 2};
  m.values = {1, 2, 3, 4, 5, 6};
  EXPECT_TRUE(m.IsValid(&error)) << error;
  m.values.pop_back();
  EXPECT_FALSE(m.IsValid(&error)) << "incomplete (Mach, angle) grid accepted";
  m.values.push_back(6);
  m.mach_nodes = {2, 1};
  EXPECT_FALSE(m.IsValid(&error)) << "decreasing Mach nodes accepted";
}

// Mach derivatives within a group (C_XM, C_maM): each coefficient moves by its slope
// times (M - M_ref); the derivative with respect to a slope is (M - M_ref) times the
// coefficient's basis function, and the curve is unchanged at M_ref.
TEST(Curve, MachSlopesMoveEachCoefficientLinearlyInMach) {
  auto c = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.3, 0.0, 2.0});
  c.mach_slopes = {-0.2, 0.0, 0.5};
  c.mach_reference = 2.4;
  std::string error;
  ASSERT_TRUE(c.IsValid(&error)) << error;
  const double at = 0.05, mach = 2.7, dm = mach - 2.4;
  const dynamics::CurvePoint<double> p{at, 0.0, at, mach};
  EXPECT_NEAR(c.Evaluate(p), (0.3 - 0.2 * dm) + (2.0 + 0.5 * dm) * at * at, 1e-15);
  const dynamics::CurvePoint<double> ref{at, 0.0, at, 2.4};
  EXPECT_NEAR(c.Evaluate(ref), 0.3 + 2.0 * at * at, 1e-15);
  // A Jet slope: d value / d slope_2 = dm at^2.
  using J = ceres::Jet<double, 1>;
  Curve<J> cj = c.cast<J>();
  cj.mach_slopes[2] = J(0.5, 0);
  const dynamics::CurvePoint<double> pj{at, 0.0, at, mach};
  EXPECT_NEAR(cj.Evaluate(pj).v[0], dm * at * at, 1e-15);
  // A constant with a slope; a slope count that does not match is refused.
  auto k = Curve<double>::Constant(-18.9);
  k.mach_slopes = {19.24};
  k.mach_reference = 2.375;
  EXPECT_NEAR(k.Evaluate(p), -18.9 + 19.24 * (2.7 - 2.375), 1e-13);
  EXPECT_FALSE(k.IsZero());
  k.mach_slopes = {1.0, 2.0};
  EXPECT_FALSE(k.IsValid(&error));
}

// A campaign's shared Mach table: each coefficient of the polynomial in alpha_T is a
// C1 table in Mach. The interpolant reproduces a quadratic exactly, so coefficients
// that vary quadratically in Mach give the polynomial of those quadratics at every
// Mach (the analytic truth), whatever the node count; outside the nodes the end row
// is held; and a node's derivative (Jet) matches a central difference.
TEST(Curve, MachTableOfCoefficientsInterpolatesEachCoefficient) {
  auto coef = [](int j, double m) {  // c_j(M), quadratic in M
    const double a[3] = {0.4, -2.0, 5.0}, b[3] = {-0.1, 0.7, -1.5}, d[3] = {0.02, -0.05, 0.3};
    return a[j] + b[j] * m + d[j] * m * m;
  };
  for (const std::vector<double>& machs :
       {std::vector<double>{1.1, 1.3, 1.8, 2.4, 2.7, 3.1, 3.7, 4.3},
        std::vector<double>{1.5, 2.0, 3.5}, std::vector<double>{2.0, 2.6, 2.9, 3.0}}) {
    Curve<double> c;
    c.form = Curve<double>::Form::kPolynomialMach;
    c.argument = CurveArgument::kAlphaTotal;
    c.mach_nodes = machs;
    c.coefficients.clear();
    for (double m : machs)
      for (int j = 0; j < 3; ++j) c.coefficients.push_back(coef(j, m));
    std::string error;
    ASSERT_TRUE(c.IsValid(&error)) << error;
    EXPECT_EQ(c.CoefficientsPerMach(), 3u);
    const double at = 0.07;
    for (int i = 0; i <= 40; ++i) {
      const double m = machs.front() + (machs.back() - machs.front()) * i / 40.0;
      const double truth = coef(0, m) + coef(1, m) * at + coef(2, m) * at * at;
      EXPECT_NEAR(c.Evaluate(CurvePoint<double>{0.0, 0.0, at, m}), truth, 1e-12) << "M " << m;
    }
    const double below =
        coef(0, machs.front()) + coef(1, machs.front()) * at + coef(2, machs.front()) * at * at;
    EXPECT_NEAR(c.Evaluate(CurvePoint<double>{0.0, 0.0, at, machs.front() - 0.5}), below, 1e-14);
    const double above =
        coef(0, machs.back()) + coef(1, machs.back()) * at + coef(2, machs.back()) * at * at;
    EXPECT_NEAR(c.Evaluate(CurvePoint<double>{0.0, 0.0, at, machs.back() + 2.0}), above, 1e-14);

    // d value / d (coefficient 2 at node 1) by Jet against a central difference.
    using J = ceres::Jet<double, 1>;
    const double m = 0.6 * machs[1] + 0.4 * machs[2];
    Curve<J> cj = c.cast<J>();
    const std::size_t t = 1 * 3 + 2;
    cj.coefficients[t] = J(c.coefficients[t], 0);
    const double dj = cj.Evaluate(CurvePoint<double>{0.0, 0.0, at, m}).v[0];
    const double h = 1e-6;
    Curve<double> up = c, down = c;
    up.coefficients[t] += h;
    down.coefficients[t] -= h;
    const CurvePoint<double> p{0.0, 0.0, at, m};
    EXPECT_NEAR(dj, (up.Evaluate(p) - down.Evaluate(p)) / (2 * h), 1e-8);
  }
  // A constant of Mach: argument none, one coefficient per node.
  Curve<double> k;
  k.form = Curve<double>::Form::kPolynomialMach;
  k.argument = CurveArgument::kNone;
  k.mach_nodes = {1.0, 2.0};
  k.coefficients = {-20.0, -18.0};
  std::string error;
  ASSERT_TRUE(k.IsValid(&error)) << error;
  EXPECT_NEAR(k.Evaluate(CurvePoint<double>{0.3, 0.0, 0.3, 1.25}), -19.5, 1e-14);
  k.coefficients = {-20.0, -18.0, 1.0};
  EXPECT_FALSE(k.IsValid(&error)) << "rows of unequal length accepted";
  k.coefficients = {-20.0, -18.0, 1.0, 2.0};
  EXPECT_FALSE(k.IsValid(&error)) << "two coefficients per node without an argument accepted";
  k.mach_nodes = {2.0, 1.0};
  k.argument = CurveArgument::kAlpha;
  EXPECT_FALSE(k.IsValid(&error)) << "decreasing Mach nodes accepted";
}

}  // namespace curve_test
}  // namespace aerofit

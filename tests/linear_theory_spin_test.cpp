// Spin and Magnus against linear theory.
//
// The 6-DOF model (dynamics/, non-rolling damping rates, McCoy's Magnus signs) is
// flown at small yaw; the complex yaw of the axis relative to the velocity in the
// fixed frame is sampled every 0.5 m and its two arms are recovered by complex
// linear prediction (Prony: for xi_k = K_F z_F^k + K_S z_S^k exactly,
// xi_{k+2} = c1 xi_{k+1} + c0 xi_k, and z_F, z_S are the roots of z^2 - c1 z - c0).
// The arms' turning rates and damping exponents are compared with the linearised
// equations' eigenvalues (estimation/epicyclic, derived by hand in
// docs/linear-theory.md), which are in turn compared with McCoy's closed forms
// (Modern Exterior Ballistics, eqs 10.x: phi'_F,S = (P +- sqrt(P^2 - 4M))/2,
// lambda_F,S = -(H -+ P (2T - H)/sqrt(P^2 - 4M))/2), an independent first-order
// theory.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>

#include "aerofit/estimation/linear/epicyclic.hpp"
#include "tests/spin_models.hpp"

namespace aerofit {
namespace linear_theory_spin_test {

using estimation::Arm;
using estimation::Complex;
using estimation::EpicyclicArms;
using estimation::EpicyclicBody;
using estimation::EpicyclicCoefficients;

constexpr double kSpeed = 530.0, kSpin = 1070.0;  // m/s, rad/s

// McCoy's first-order arms, converted to per metre and to the database's rate
// divisor k (his C_Mq + C_Ma_dot and C_Mpa are per q d/V and p d/V: ours / k).
EpicyclicArms McCoyArms(const EpicyclicBody& b, const EpicyclicCoefficients& c, double nu) {
  const double rs = b.density_kg_m3 * b.area_m2, d = b.length_m, k = b.rate_divisor;
  const double k_l = rs * (c.c_n_alpha - c.c_drag) / (2 * b.mass_kg);  // C_L_alpha
  const double k_d = rs * c.c_drag / (2 * b.mass_kg);
  const double p = b.ixx_kg_m2 / b.iyy_kg_m2 * nu;
  const double m = rs * d * c.c_m_alpha / (2 * b.iyy_kg_m2);
  const double h = k_l - k_d - rs * d * d * c.c_mq_alpha_dot / (2 * k * b.iyy_kg_m2);
  const double t = k_l + rs * d * d * c.c_n_p_alpha / (2 * k * b.ixx_kg_m2);
  const double root = std::sqrt(p * p - 4 * m);
  EpicyclicArms a;
  a.fast = {-0.5 * (h - p * (2 * t - h) / root), 0.5 * (p + root)};
  a.slow = {-0.5 * (h + p * (2 * t - h) / root), 0.5 * (p - root)};
  a.gyroscopic_stability = p * p / (4 * m);
  return a;
}

// The two arms of a sampled complex signal by complex Prony, fast first.
EpicyclicArms PronyArms(const std::vector<Complex>& xi, double ds) {
  const int n = static_cast<int>(xi.size());
  Eigen::MatrixXcd a(n - 2, 2);
  Eigen::VectorXcd y(n - 2);
  for (int k = 0; k + 2 < n; ++k) {
    a(k, 0) = xi[k + 1];
    a(k, 1) = xi[k];
    y(k) = xi[k + 2];
  }
  const Eigen::Vector2cd c = a.colPivHouseholderQr().solve(y);
  const Complex disc = std::sqrt(c[0] * c[0] + 4.0 * c[1]);
  Complex e[2] = {std::log((c[0] + disc) / 2.0) / ds, std::log((c[0] - disc) / 2.0) / ds};
  if (std::abs(e[0].imag()) < std::abs(e[1].imag())) std::swap(e[0], e[1]);
  EpicyclicArms arms;
  arms.fast = {e[0].real(), e[0].imag()};
  arms.slow = {e[1].real(), e[1].imag()};
  return arms;
}

// The shell with its roll damping set so that p/V stays constant along the flight
// (C_lp's spin decay equal to the drag's speed decay, K_lp = -k_a), as linear theory
// with constant coefficients assumes.
dynamics::VehicleModel<double> ConstantSpinShell(double c_n_p_alpha) {
  auto m = testing::ShellModel(4.0, c_n_p_alpha);
  const auto& a = m.aero;
  const double rs = m.atmosphere.density_kg_m3 * a.reference_area_m2;
  const double k_a = rs * a.c_a_t.coefficients[0] / (2 * m.body.properties.mass_kg);
  const double d = a.reference_length_m;
  m.aero.c_lp = dynamics::Curve<double>::Constant(-k_a * 2 * a.RateDivisor() *
                                                  m.body.properties.ixx_kg_m2 / (rs * d * d));
  return m;
}

EpicyclicArms FlownArms(const dynamics::VehicleModel<double>& m, double yaw_deg, double range_m) {
  const double ds = 0.5;
  const auto r = testing::FlyStations(m, testing::YawedLaunch(kSpeed, kSpin, yaw_deg), ds, range_m);
  EXPECT_TRUE(r.ok()) << r.termination;
  std::vector<Complex> xi;
  for (const auto& s : r.samples)
    if (s.kind == dynamics::SampleKind::kStation) xi.push_back(testing::FixedFrameYaw(s.x));
  return PronyArms(xi, ds);
}

void Print(const char* label, const EpicyclicArms& a) {
  std::printf("%-22s fast %+.6e %+.6e  slow %+.6e %+.6e  (lambda 1/m, omega rad/m)\n", label,
              a.fast.damping_per_m, a.fast.turning_rate_rad_per_m, a.slow.damping_per_m,
              a.slow.turning_rate_rad_per_m);
}

// The shell at S_g ~ 2.5, gyroscopically and (with these Magnus values) dynamically
// stable: both arms decay.
struct MagnusCase {
  double c_n_p_alpha;
};

class SpinArms : public ::testing::TestWithParam<MagnusCase> {};

TEST_P(SpinArms, LinearisedEquationsAgreeWithMcCoysClosedForm) {
  const auto m = testing::ShellModel(4.0, GetParam().c_n_p_alpha);
  const auto b = testing::EpicyclicBodyOf(m);
  const auto c = testing::EpicyclicCoefficientsOf(m);
  const double nu = kSpin / kSpeed;
  const EpicyclicArms exact = estimation::PredictArms(b, c, nu);
  const EpicyclicArms mccoy = McCoyArms(b, c, nu);
  Print("linearised", exact);
  Print("McCoy", mccoy);
  EXPECT_NEAR(exact.gyroscopic_stability, mccoy.gyroscopic_stability, 1e-12);
  // McCoy drops products of the small aerodynamic groups (k_l/P ~ 1e-2): agreement
  // to 2 % of each turning rate, and of each damping exponent to 2 % of the larger.
  const double scale =
      std::max(std::abs(mccoy.fast.damping_per_m), std::abs(mccoy.slow.damping_per_m));
  for (auto [e, mc] : {std::pair{exact.fast, mccoy.fast}, std::pair{exact.slow, mccoy.slow}}) {
    EXPECT_NEAR(std::abs(e.turning_rate_rad_per_m), std::abs(mc.turning_rate_rad_per_m),
                0.02 * std::abs(mc.turning_rate_rad_per_m));
    EXPECT_NEAR(e.damping_per_m, mc.damping_per_m, 0.02 * scale);
  }
}

TEST_P(SpinArms, FlownShellMatchesLinearTheory) {
  const auto m = ConstantSpinShell(GetParam().c_n_p_alpha);
  const EpicyclicArms theory = estimation::PredictArms(
      testing::EpicyclicBodyOf(m), testing::EpicyclicCoefficientsOf(m), kSpin / kSpeed);
  const EpicyclicArms flown = FlownArms(m, 0.5, 600.0);
  Print("theory", theory);
  Print("flown", flown);
  // Linearisation (0.5 deg of yaw: O(1e-4)) is all that separates them: the damping
  // exponents agree to 1 % of the larger, the turning rates to 0.1 %, the signs
  // exactly (measured: 2e-4 and 3e-5).
  const double scale =
      std::max(std::abs(theory.fast.damping_per_m), std::abs(theory.slow.damping_per_m));
  for (auto [t, f] : {std::pair{theory.fast, flown.fast}, std::pair{theory.slow, flown.slow}}) {
    EXPECT_NEAR(f.turning_rate_rad_per_m, t.turning_rate_rad_per_m,
                0.001 * std::abs(t.turning_rate_rad_per_m));
    EXPECT_NEAR(f.damping_per_m, t.damping_per_m, 0.01 * scale);
    EXPECT_EQ(f.damping_per_m > 0, t.damping_per_m > 0);
  }
}

// Magnus moment of both signs, and none: a positive C_n_p_alpha undamps the fast arm
// and damps the slow one relative to no Magnus, a negative one the reverse.
INSTANTIATE_TEST_SUITE_P(Magnus, SpinArms,
                         ::testing::Values(MagnusCase{0.0}, MagnusCase{0.6}, MagnusCase{-0.6}));

TEST(SpinArms, MagnusMomentMovesTheArmsDampingInOppositeSenses) {
  const double nu = kSpin / kSpeed;
  auto arms = [&](double cnpa) {
    const auto m = testing::ShellModel(4.0, cnpa);
    return estimation::PredictArms(testing::EpicyclicBodyOf(m), testing::EpicyclicCoefficientsOf(m),
                                   nu);
  };
  const EpicyclicArms none = arms(0.0), plus = arms(0.6), minus = arms(-0.6);
  EXPECT_GT(plus.fast.damping_per_m, none.fast.damping_per_m);
  EXPECT_LT(plus.slow.damping_per_m, none.slow.damping_per_m);
  EXPECT_LT(minus.fast.damping_per_m, none.fast.damping_per_m);
  EXPECT_GT(minus.slow.damping_per_m, none.slow.damping_per_m);
  // The sum of the exponents (-H) does not depend on the Magnus moment.
  EXPECT_NEAR(plus.fast.damping_per_m + plus.slow.damping_per_m,
              none.fast.damping_per_m + none.slow.damping_per_m, 1e-12);
}

// With the lecture's body-axis damping rates the flown arms follow the linear theory
// of that form, not the non-rolling one: the setting is what the model integrates.
TEST(SpinArms, BodyAxisDampingRatesFollowTheirOwnTheory) {
  auto m = ConstantSpinShell(0.0);
  m.aero.damping_rates = dynamics::DampingRates::kBodyAxes;
  auto c = testing::EpicyclicCoefficientsOf(m);
  c.body_axes_damping_rates = true;
  const double nu = kSpin / kSpeed;
  const auto b = testing::EpicyclicBodyOf(m);
  const EpicyclicArms theory = estimation::PredictArms(b, c, nu);
  c.body_axes_damping_rates = false;
  const EpicyclicArms non_rolling = estimation::PredictArms(b, c, nu);
  // The fast arm grows by e^(0.031 s): 100 m from 0.2 deg stays below 5 deg.
  const EpicyclicArms flown = FlownArms(m, 0.2, 100.0);
  Print("body-axis theory", theory);
  Print("non-rolling theory", non_rolling);
  Print("body-axis flown", flown);
  // The body-axis form undamps the fast arm of a shell: the spurious -p beta moment.
  EXPECT_GT(theory.fast.damping_per_m, 0.0);
  EXPECT_LT(non_rolling.fast.damping_per_m, 0.0);
  const double scale = std::abs(theory.fast.damping_per_m);
  EXPECT_NEAR(flown.fast.damping_per_m, theory.fast.damping_per_m, 0.01 * scale);
  EXPECT_NEAR(flown.slow.damping_per_m, theory.slow.damping_per_m, 0.01 * scale);
}

// Round trip of the inverse problem: the moment coefficients from the predicted arms
// are the ones the arms were predicted from.
TEST(SpinArms, MomentCoefficientsFromTheArmsRoundTrip) {
  const auto m = testing::ShellModel(4.0, 0.6);
  const auto b = testing::EpicyclicBodyOf(m);
  const auto c = testing::EpicyclicCoefficientsOf(m);
  const double nu = kSpin / kSpeed;
  const EpicyclicArms a = estimation::PredictArms(b, c, nu);
  EpicyclicCoefficients known = c, out;
  known.c_m_alpha = known.c_mq_alpha_dot = known.c_n_p_alpha = 0.0;
  ASSERT_TRUE(estimation::EstimateMomentCoefficients(b, known, nu, a.fast.Exponent(),
                                                     a.slow.Exponent(), {}, &out));
  EXPECT_NEAR(out.c_m_alpha, c.c_m_alpha, 1e-9 * std::abs(c.c_m_alpha));
  EXPECT_NEAR(out.c_mq_alpha_dot, c.c_mq_alpha_dot, 1e-9 * std::abs(c.c_mq_alpha_dot));
  EXPECT_NEAR(out.c_n_p_alpha, c.c_n_p_alpha, 1e-9 * std::abs(c.c_n_p_alpha));
}

}  // namespace linear_theory_spin_test
}  // namespace aerofit

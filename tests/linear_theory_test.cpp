// Pitch motion of a non-rolling axisymmetric body at small angles against linearised
// (epicyclic) theory.
//
// Derivation (independent of the code): with p = 0, beta = r = 0, no gravity, constant
// density and constant C_A, C_N_alpha, C_m_alpha, C_m(q+alpha_dot) = C_mqa, to first
// order in alpha and with u ~ V:
//   V'      = -k_A V^2,                  k_A = rho S C_A / (2m)
//   alpha'  = q - a alpha,               a = k_N V, k_N = rho S (C_N_alpha - C_A) / (2m)
//   q'      = m_a V^2 alpha + m_d V (q + alpha'),
//             m_a = rho S D C_m_alpha / (2 I),  m_d = rho S D^2 C_mqa / (8 I)
// (the last from eq (62): q S D C_mqa ((q + alpha')/2)(D / 2V) / I). With distance s
// as the variable (d/dt = V d/ds) the coefficients become constant:
//   alpha_ss + B alpha_s - C alpha = 0,
//   B = k_N - 2 m_d - k_A,  C = m_a + m_d k_N + k_N k_A,
// so alpha(s) = A exp(lambda s) cos(omega s + phi) with lambda = -B/2 and
// omega = sqrt(-C - B^2/4). The 6-DOF run is sampled uniformly in s at range
// stations and lambda, omega are recovered by linear prediction (Prony): for such a
// signal alpha_{k+1} = c1 alpha_k + c2 alpha_{k-1} exactly, with
// c1 = 2 exp(lambda ds) cos(omega ds), c2 = -exp(2 lambda ds).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>

#include "dynamics/propagate.hpp"
#include "dynamics/runge_kutta.hpp"
#include "tests/test_models.hpp"

namespace aerofit {
namespace linear_theory_test {

using dynamics::Curve;
using dynamics::CurveArgument;

struct LinearCase {
  double c_a, c_n_alpha, c_m_alpha, c_mqa, alpha0_deg;
};

void CheckAgainstTheory(const LinearCase& lc) {
  auto model = testing::CapsuleModel();
  model.gravity.g_m_s2 = 0.0;
  model.r_cm_m.setZero();
  auto& a = model.aero;
  a.c_a_t = Curve<double>::Constant(lc.c_a);
  a.c_n_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.0, lc.c_n_alpha});
  a.c_m0_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.0, lc.c_m_alpha});
  a.c_lp = Curve<double>::Constant(0.0);
  a.c_m_q_plus_alpha_dot = Curve<double>::Constant(lc.c_mqa);
  a.c_n_r_minus_beta_dot = Curve<double>::Constant(lc.c_mqa);

  const double rho = model.atmosphere.density_kg_m3;
  const double s_ref = a.reference_area_m2, d = a.reference_length_m;
  const double m = model.body.properties.mass_kg, iyy = model.body.properties.iyy_kg_m2;
  const double k_a = rho * s_ref * lc.c_a / (2 * m);
  const double k_n = rho * s_ref * (lc.c_n_alpha - lc.c_a) / (2 * m);
  const double m_a = rho * s_ref * d * lc.c_m_alpha / (2 * iyy);
  const double m_d = rho * s_ref * d * d * lc.c_mqa / (8 * iyy);
  const double b = k_n - 2 * m_d - k_a;
  const double c = m_a + m_d * k_n + k_n * k_a;
  const double lambda_theory = -b / 2;                    // 1/m
  const double omega_theory = std::sqrt(-c - b * b / 4);  // rad/m

  // Non-rolling planar motion; alpha stays below 2 deg throughout, so the neglected
  // terms are O(alpha^2) ~ 1e-3 relative.
  const double alpha0 = lc.alpha0_deg * M_PI / 180;
  auto x0 =
      testing::InitialState(1000 * std::cos(alpha0), 0, 1000 * std::sin(alpha0), 0, 0, 0, 0, 0, 0);
  x0[0] = 0.0;
  dynamics::OutputPlan plan;
  plan.t_end_s = 1.0;
  plan.stop_at_ground = false;
  plan.stop_after_last_station = true;
  const double ds = 0.25;  // m, ~0.2 rad of phase per sample
  for (int k = 1; k <= 800; ++k) plan.stations_x_m.push_back(k * ds);
  dynamics::RungeKuttaSettings rk;
  rk.relative_tolerance = 1e-11;
  rk.absolute_tolerance = 1e-13;
  testing::RhsOf<double, 13> rhs{&model};
  dynamics::DormandPrince<double, 13, testing::RhsOf<double, 13>> dp(rhs, rk);
  const auto traj = dynamics::Propagate<double, 13>(dp, 0.0, x0, plan);
  ASSERT_EQ(traj.status, dynamics::IntegrationStatus::kOk)
      << traj.termination << " at t = " << traj.t_final_s;
  ASSERT_EQ(traj.samples.size(), 800u);

  // X_P is the distance flown only to O(alpha^2) (the path turns slightly); the
  // same order as the linearisation.
  std::vector<double> alpha;
  for (const auto& smp : traj.samples) alpha.push_back(std::atan2(smp.x[5], smp.x[3]));
  const int n = static_cast<int>(alpha.size());
  Eigen::MatrixXd lhs(n - 2, 2);
  Eigen::VectorXd rhs_vec(n - 2);
  for (int k = 1; k + 1 < n; ++k) {
    lhs(k - 1, 0) = alpha[k];
    lhs(k - 1, 1) = alpha[k - 1];
    rhs_vec(k - 1) = alpha[k + 1];
  }
  const Eigen::Vector2d coef = lhs.colPivHouseholderQr().solve(rhs_vec);
  const double rho_z = std::sqrt(-coef[1]);  // exp(lambda ds)
  const double lambda_meas = std::log(rho_z) / ds;
  const double omega_meas = std::acos(coef[0] / (2 * rho_z)) / ds;

  std::printf("lambda theory %.6g measured %.6g 1/m; omega theory %.6g measured %.6g rad/m\n",
              lambda_theory, lambda_meas, omega_theory, omega_meas);
  SCOPED_TRACE(::testing::Message()
               << "lambda theory " << lambda_theory << " measured " << lambda_meas
               << "; omega theory " << omega_theory << " measured " << omega_meas);
  // 1 % as the issue asks; the linearisation error is ~1e-3.
  EXPECT_NEAR(omega_meas, omega_theory, 0.01 * omega_theory);
  EXPECT_NEAR(lambda_meas, lambda_theory, 0.01 * std::abs(lambda_theory));
  double alpha_max = 0;
  for (double al : alpha) alpha_max = std::max(alpha_max, std::abs(al));
  EXPECT_LT(alpha_max, 2.0 * M_PI / 180) << "left the small-angle regime";
}

TEST(LinearTheory, DampedPitchOscillationMatchesEpicyclicTheory) {
  CheckAgainstTheory({1.5, 0.1, -0.4, -2.0, 1.5});
}

TEST(LinearTheory, GrowingOscillationWithDestabilisingPitchDamping) {
  // C_m(q+alpha_dot) > 0, as blunt capsules have near alpha = 0: the oscillation
  // grows (lambda > 0) by about 3.5x over the 200 m, from 0.5 deg.
  CheckAgainstTheory({1.2, 1.5, -0.6, 0.5, 0.5});
}

}  // namespace linear_theory_test
}  // namespace aerofit

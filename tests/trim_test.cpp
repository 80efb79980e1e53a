// Trim: a centre of mass off the axis of an axisymmetric body (zeta_CM > 0) makes
// the body settle where the pitching moment about the CM, eq (86), vanishes.
//
// With xi = eta = 0, eq (87) gives C_n = -C_m0T sin(phi_aT), zero only at phi_aT = 0
// or pi, and eq (86) at phi_aT = 0 gives C_m0T(aT) + C_A(aT) zeta/D = 0. That root is
// found here by bisection on the coefficient curves alone (independent of the
// integrator); the 6-DOF run with strong pitch damping must end there.
#include <gtest/gtest.h>

#include "dynamics/propagate.hpp"
#include "dynamics/runge_kutta.hpp"
#include "dynamics/wind_angles.hpp"
#include "tests/test_models.hpp"

namespace aerofit {
namespace trim_test {

using dynamics::Curve;
using dynamics::CurveArgument;

TEST(Trim, SettlesWherePitchingMomentVanishes) {
  auto model = testing::CapsuleModel();
  model.gravity.g_m_s2 = 0.0;  // gravity would turn the path and bias the trim
  auto& a = model.aero;
  a.c_m_q_plus_alpha_dot = Curve<double>::Constant(-5.0);  // strongly damped
  a.c_n_r_minus_beta_dot = Curve<double>::Constant(-5.0);
  a.c_lp = Curve<double>::Constant(-0.5);
  const double zeta_over_d = model.r_cm_m[2] / a.reference_length_m;

  auto cm_at = [&](double at) {
    dynamics::CurvePoint<double> pt{at, 0.0, at, 2.0};
    return a.c_m0_t.Evaluate(pt) + a.c_a_t.Evaluate(pt) * zeta_over_d;  // eq (86), phi_aT = 0
  };
  double lo = 0.0, hi = 0.3;
  ASSERT_GT(cm_at(lo), 0.0);
  ASSERT_LT(cm_at(hi), 0.0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cm_at(mid) > 0 ? lo : hi) = mid;
  }
  const double alpha_t_trim = 0.5 * (lo + hi);

  // Start at 8 deg in another plane with some roll and yaw rate.
  const double at0 = 8 * M_PI / 180, phi0 = 2.0;
  double alpha, beta;
  dynamics::AlphaBetaFromTotal(at0, phi0, &alpha, &beta);
  const Eigen::Vector3d v0 = dynamics::VelocityFromAlphaBeta(1000.0, alpha, beta);
  auto x0 = testing::InitialState(v0[0], v0[1], v0[2], 5.0, 0.0, 10.0, 0, 0, 0);
  dynamics::OutputPlan plan;
  plan.t_end_s = 2.0;
  plan.stop_at_ground = false;
  plan.stations_x_m = {400.0};  // decay exp(lambda s) with lambda ~ -0.05/m: e^-20
  plan.stop_after_last_station = true;
  dynamics::RungeKuttaSettings rk;
  rk.relative_tolerance = 1e-10;
  testing::RhsOf<double, 13> rhs{&model};
  dynamics::DormandPrince<double, 13, testing::RhsOf<double, 13>> dp(rhs, rk);
  const auto traj = dynamics::Propagate<double, 13>(dp, 0.0, x0, plan);
  ASSERT_EQ(traj.status, dynamics::IntegrationStatus::kOk) << traj.termination;
  ASSERT_EQ(traj.samples.size(), 1u);
  const auto w = dynamics::ComputeWindAngles<double>(traj.samples[0].x.segment<3>(3));
  // The residual oscillation has decayed by e^-20; the path turns by the lift at a
  // rate q ~ rho S C_N V / (2m), whose damping moment shifts the trim by about
  // C_mqa q D / (4 V C_m_alpha) ~ 1e-5 rad. 2e-4 rad (0.01 deg) covers both.
  EXPECT_NEAR(w.alpha_total_rad, alpha_t_trim, 2e-4)
      << "trim alpha_T " << alpha_t_trim * 180 / M_PI << " deg";
  EXPECT_NEAR(std::remainder(w.phi_alpha_total_rad, 2 * M_PI), 0.0, 1e-2);
}

}  // namespace trim_test
}  // namespace aerofit

// The non-rolling frame (dynamics/non_rolling.hpp) against the body-axis equations:
// the same flight, integrated in two formulations, agrees to the integrators'
// tolerance (the independent path is the body-axis integration, a different set of
// equations with the same physics), for a shell and for a body whose inertia is not
// one of revolution (where the formulation is exact but no faster); and the shell's
// flight takes a small fraction of the body axes' steps.
#include "dynamics/non_rolling.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dynamics/dop853.hpp"
#include "dynamics/equations_of_motion.hpp"
#include "dynamics/propagate.hpp"
#include "estimation/range/shot_residual.hpp"
#include "tests/spin_models.hpp"

namespace aerofit {
namespace non_rolling_test {

using dynamics::QuaternionState;

/// Counts the body-axis right-hand sides.
struct CountingRhs {
  const dynamics::VehicleModel<double>* model;
  long* count;
  bool operator()(double t, const QuaternionState<double>& x, QuaternionState<double>* xdot) const {
    ++*count;
    return dynamics::EvaluateRhsAt<double, 13>(*model, t, x, xdot);
  }
};

dynamics::RungeKuttaSettings Tight() {
  dynamics::RungeKuttaSettings s;
  s.relative_tolerance = 1e-11;
  s.absolute_tolerance = 1e-14;
  return s;
}

dynamics::OutputPlan Plan(double t_end_s, int samples) {
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;
  plan.t_end_s = t_end_s;
  for (int k = 1; k <= samples; ++k) plan.times_s.push_back(t_end_s * k / samples);
  return plan;
}

struct Flights {
  dynamics::Trajectory<double, 13> body, non_rolling;
  long body_rhs = 0, non_rolling_rhs = 0;
};

Flights FlyBoth(const dynamics::VehicleModel<double>& m, const QuaternionState<double>& x0,
                double t_end_s) {
  Flights f;
  const dynamics::OutputPlan plan = Plan(t_end_s, 20);
  CountingRhs rb{&m, &f.body_rhs}, rn{&m, &f.non_rolling_rhs};
  dynamics::Dop853<double, 13, CountingRhs> stepper(rb, Tight());
  f.body = dynamics::Propagate<double, 13>(stepper, 0.0, x0, plan);
  f.non_rolling =
      dynamics::PropagateNonRolling<dynamics::Dop853, double>(rn, Tight(), 0.0, x0, plan);
  return f;
}

/// Largest difference of the samples' positions (m), velocities and rates (in the
/// body axes, relative to the speed and the spin) and attitude matrices.
void ExpectSameFlight(const Flights& f, double position_m, double relative, double attitude) {
  ASSERT_EQ(f.body.status, dynamics::IntegrationStatus::kOk);
  ASSERT_EQ(f.non_rolling.status, dynamics::IntegrationStatus::kOk);
  ASSERT_EQ(f.body.samples.size(), f.non_rolling.samples.size());
  for (std::size_t k = 0; k < f.body.samples.size(); ++k) {
    const auto& a = f.body.samples[k].x;
    const auto& b = f.non_rolling.samples[k].x;
    SCOPED_TRACE("sample " + std::to_string(k));
    EXPECT_LT((a.head<3>() - b.head<3>()).norm(), position_m);
    EXPECT_LT((a.segment<3>(3) - b.segment<3>(3)).norm(), relative * a.segment<3>(3).norm());
    EXPECT_LT((a.segment<3>(6) - b.segment<3>(6)).norm(), relative * a.segment<3>(6).norm());
    const Eigen::Matrix3d ta = dynamics::BodyToPlanet<double, 13>(a);
    const Eigen::Matrix3d tb = dynamics::BodyToPlanet<double, 13>(b);
    EXPECT_LT((ta - tb).cwiseAbs().maxCoeff(), attitude);
  }
}

TEST(NonRolling, BodyAttitudeIsTheFramesRolledByPhi) {
  // [T_BP] = [T_NP] C(phi_r): the body axes are N's turned by phi_r about x.
  QuaternionState<double> x = testing::InitialState(300, 5, -7, 900, 2, -3, 0.3, -0.2, 0.1);
  dynamics::NonRollingState<double> y = dynamics::NonRollingFromBody<double>(x);
  const double phi = 2.1;
  y[dynamics::kNonRollingRollIndex] = phi;
  const QuaternionState<double> xb = dynamics::BodyFromNonRolling<double>(y);
  Eigen::Matrix3d c;
  c << 1, 0, 0, 0, std::cos(phi), -std::sin(phi), 0, std::sin(phi), std::cos(phi);
  const Eigen::Matrix3d expected = dynamics::BodyToPlanet<double, 13>(x) * c;
  EXPECT_LT((dynamics::BodyToPlanet<double, 13>(xb) - expected).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NEAR(xb.segment<4>(9).norm(), 1.0, 1e-15);
  // The velocity and the rates are the same vectors in either frame.
  EXPECT_LT((expected * xb.segment<3>(3) - dynamics::BodyToPlanet<double, 13>(x) * x.segment<3>(3))
                .norm(),
            1e-12);
  EXPECT_DOUBLE_EQ(xb[6], x[6]);  // the spin is about the common x axis
}

/// The 155 mm shell with McCoy's aeroballistic damping rates.
dynamics::VehicleModel<double> AeroballisticShell(double c_m_alpha) {
  auto m = testing::ShellModel(c_m_alpha, 0.5, 0.02);
  m.aero.damping_rates = dynamics::DampingRates::kAeroballistic;
  return m;
}

/// The right-hand side in N at the state `y` turned to the roll angle phi_r.
dynamics::NonRollingState<double> RhsInNAtRoll(const dynamics::VehicleModel<double>& m,
                                               dynamics::NonRollingState<double> y, double phi) {
  y[dynamics::kNonRollingRollIndex] = phi;
  estimation::ModelRhs<double> body{&m};
  dynamics::NonRollingRhs<double, estimation::ModelRhs<double>> rhs{body};
  dynamics::NonRollingState<double> ydot;
  EXPECT_TRUE(rhs(0.0, y, &ydot));
  return ydot;
}

TEST(NonRolling, AeroballisticRatesMakeTheShellsEquationsIndependentOfRoll) {
  // A body of revolution turned about its axis is the same body: its equations in N
  // must not depend on phi_r. With McCoy's aeroballistic rates they do not (to
  // round-off); with the default non-rolling rates (alpha = atan(w/u), beta =
  // asin(v/V), not the components of one vector) the pitch and yaw moments carry
  // a ripple at 2 phi_r of the order of the yaw squared (5e-4 of the rate's rate at
  // 3 degrees), which the integrator must then follow at the roll's step.
  const auto x0 = testing::YawedLaunch(530.0, 1070.0, 3.0);
  dynamics::NonRollingState<double> y = dynamics::NonRollingFromBody<double>(x0);
  y[7] = 0.4;  // a pitch rate as well
  y[8] = -0.3;
  auto spread = [&](const dynamics::VehicleModel<double>& m) {
    const auto at0 = RhsInNAtRoll(m, y, 0.0);
    double worst = 0.0;
    for (int k = 1; k < 24; ++k) {
      const auto at = RhsInNAtRoll(m, y, 0.27 * k);
      worst = std::max(worst, (at.segment<6>(3) - at0.segment<6>(3)).cwiseAbs().maxCoeff());
    }
    return worst / at0.segment<2>(7).norm();
  };
  EXPECT_LT(spread(AeroballisticShell(4.0)), 1e-12);
  EXPECT_GT(spread(testing::ShellModel(4.0, 0.5, 0.02)), 1e-5);
}

TEST(NonRolling, AeroballisticRatesAreTheNonRollingOnesToFirstOrderInYaw) {
  // The damping moment is first order in the yaw (and the rates); the two forms
  // differ at third order: halving the yaw halves the moment and divides their
  // difference by 8. (At 3 degrees and 1,070 rad/s the difference is 5 % of the net
  // moment, which is a near-cancellation of q + alpha_dot and p beta, 0.4 against
  // 56 rad/s; it is 0.2 % of the p beta term.)
  auto moments = [](double yaw_deg) {
    QuaternionState<double> x = testing::YawedLaunch(530.0, 1070.0, yaw_deg);
    const double scale = yaw_deg / 3.0;
    x[7] = 0.4 * scale;
    x[8] = -0.3 * scale;
    auto moment = [&](dynamics::DampingRates rates) {
      auto m = testing::ShellModel(4.0, 0.0, 0.0);
      m.aero.c_m0_t = dynamics::Curve<double>::Constant(0.0);  // the damping alone
      m.aero.damping_rates = rates;
      QuaternionState<double> xdot;
      dynamics::RhsWorkspace<double> ws;
      const bool ok = dynamics::EvaluateRhs<double, 13>(m, x, &xdot, &ws);
      EXPECT_TRUE(ok);
      return Eigen::Vector2d(ws.moment_aero_body_n_m.segment<2>(1));
    };
    return std::pair{moment(dynamics::DampingRates::kAeroballistic),
                     moment(dynamics::DampingRates::kNonRolling)};
  };
  const auto [a1, n1] = moments(1.0);
  const auto [a2, n2] = moments(2.0);
  EXPECT_NEAR(n2.norm() / n1.norm(), 2.0, 0.05);  // 2.027: the net is a near-cancellation
  EXPECT_NEAR((a2 - n2).norm() / (a1 - n1).norm(), 8.0, 0.2);
  EXPECT_LT((a1 - n1).norm(), 0.02 * n1.norm());
}

TEST(NonRolling, SpinningShellFliesTheSameInAFewOfTheSteps) {
  // The 155 mm shell at 1,070 rad/s (S_g about 2) with 3 degrees of yaw, 0.8 s:
  // 140 roll revolutions, about 11 cycles of its fast arm.
  const auto m = AeroballisticShell(4.0);
  const auto x0 = testing::YawedLaunch(530.0, 1070.0, 3.0);
  const Flights f = FlyBoth(m, x0, 0.8);
  ExpectSameFlight(f, 1e-6, 1e-8, 1e-8);
  // The body axes follow the roll; N follows the yaw: the roll is 8 times the fast
  // arm's frequency here, and the steps fall by as much (40,022 to 3,998 right-hand
  // sides when written).
  EXPECT_LT(6 * f.non_rolling_rhs, f.body_rhs)
      << f.non_rolling_rhs << " against " << f.body_rhs << " right-hand sides";
}

TEST(NonRolling, DefaultRatesFlyTheSameButGainLittle) {
  // The same shell with the default non-rolling rates: still the same flight (the
  // formulation is exact), but the roll-angle ripple keeps the steps short.
  const auto m = testing::ShellModel(4.0, 0.5, 0.02);
  const Flights f = FlyBoth(m, testing::YawedLaunch(530.0, 1070.0, 3.0), 0.8);
  ExpectSameFlight(f, 1e-6, 1e-8, 1e-8);
  EXPECT_GT(2 * f.non_rolling_rhs, f.body_rhs);
}

TEST(NonRolling, ExactForABodyThatIsNotOfRevolution) {
  // Unequal transverse inertias and products of inertia: the equations in N depend
  // on the roll angle, which the formulation carries: the same flight, no faster.
  auto m = testing::ShellModel(-3.0, 0.5, 0.02);
  dynamics::MassProperties p = m.body.properties;
  p.iyy_kg_m2 = 1.17;
  p.izz_kg_m2 = 1.40;
  p.ixy_kg_m2 = 0.01;
  p.ixz_kg_m2 = -0.02;
  p.iyz_kg_m2 = 0.015;
  m.body = dynamics::RigidBody(p);
  m.r_cm_m = Eigen::Vector3d(0.0, 0.002, -0.001);  // an offset centre of mass as well
  const auto x0 = testing::YawedLaunch(530.0, 300.0, 4.0);
  const Flights f = FlyBoth(m, x0, 0.6);
  ExpectSameFlight(f, 1e-6, 1e-8, 1e-8);
}

TEST(NonRolling, JacobianOfTheFlightIsTheSame) {
  // The derivatives of the last state by the initial spin and pitch rate: the fit's
  // Jacobian flows through either formulation (Jets through DOP853).
  using J = ceres::Jet<double, 2>;
  const auto m = AeroballisticShell(4.0);
  const dynamics::VehicleModel<J> mj = m.cast<J>();
  QuaternionState<J> x0 = testing::YawedLaunch(530.0, 1070.0, 3.0).cast<J>();
  x0[6].v[0] = 1.0;  // d/dp0
  x0[7].v[1] = 1.0;  // d/dq0
  const dynamics::OutputPlan plan = Plan(0.5, 1);
  estimation::ModelRhs<J> rhs{&mj};
  dynamics::Dop853<J, 13, estimation::ModelRhs<J>> stepper(rhs, Tight());
  const auto a = dynamics::Propagate<J, 13>(stepper, 0.0, x0, plan);
  const auto b = dynamics::PropagateNonRolling<dynamics::Dop853, J>(rhs, Tight(), 0.0, x0, plan);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  const auto& xa = a.samples.back().x;
  const auto& xb = b.samples.back().x;
  for (int i = 0; i < 6; ++i)
    for (int d = 0; d < 2; ++d) {
      const double scale = std::max(1e-6, std::abs(xa[i].v[d]));
      EXPECT_NEAR(xa[i].v[d], xb[i].v[d], 1e-6 * scale) << "component " << i << " by " << d;
    }
}

TEST(NonRolling, AutoTakesItForASpinningShellOfRevolutionOnly) {
  estimation::ShotMeasurements shot;
  shot.model = AeroballisticShell(4.0);
  shot.stations.resize(2);
  shot.stations[0].t_s = 0.0;
  shot.stations[1].t_s = 0.4;
  using dynamics::IntegrationFrame;
  using estimation::FliesNonRolling;
  // 1,070 rad/s over 0.4 s: 68 revolutions.
  EXPECT_TRUE(FliesNonRolling(shot, 1070.0, IntegrationFrame::kAuto, true));
  EXPECT_TRUE(FliesNonRolling(shot, -1070.0, IntegrationFrame::kAuto, true));
  // 20 rad/s: one revolution and a quarter.
  EXPECT_FALSE(FliesNonRolling(shot, 20.0, IntegrationFrame::kAuto, true));
  // C_n(r - beta_dot) free of C_m(q + alpha_dot): the moment is not one of revolution.
  EXPECT_FALSE(FliesNonRolling(shot, 1070.0, IntegrationFrame::kAuto, false));
  EXPECT_FALSE(FliesNonRolling(shot, 1070.0, IntegrationFrame::kBody, true));
  EXPECT_TRUE(FliesNonRolling(shot, 20.0, IntegrationFrame::kNonRolling, false));
  estimation::ShotMeasurements other = shot;
  other.model.aero.damping_rates = dynamics::DampingRates::kNonRolling;
  EXPECT_FALSE(FliesNonRolling(other, 1070.0, IntegrationFrame::kAuto, true));
  other = shot;
  dynamics::MassProperties p = other.model.body.properties;
  p.izz_kg_m2 *= 1.1;
  other.model.body = dynamics::RigidBody(p);
  EXPECT_FALSE(FliesNonRolling(other, 1070.0, IntegrationFrame::kAuto, true));
}

}  // namespace non_rolling_test
}  // namespace aerofit

// The motor in the 6-DOF equations of motion (aerofit/dynamics/motor.hpp, EvaluateRhsAt)
// against independent truth:
//  - Tsiolkovsky: in vacuum, straight up, a body that burns its propellant in
//    proportion to the impulse delivered gains dv = (I / m_p) ln(m_0 / m_b) - g t_b
//    whatever the thrust's shape (dm = -(m_p / I) dI, so dv = dI / m integrates in
//    closed form); a triangle of thrust is flown.
//  - the misalignment's moment about the moving centre: from rest, torque free but
//    for the thrust, q(t) is the quadrature of (x_n - x_cm(t)) s T sin(delta) /
//    I_yy(t), with the centre and inertia of the burning grain written out here by
//    hand (the parallel-axis theorem), apart from dynamics::MassAt;
//  - tanks as point masses: the centre and the inertia by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "aerofit/dynamics/simulate.hpp"
#include "dynamics/derived.hpp"
#include "dynamics/equations_of_motion.hpp"
#include "tests/test_models.hpp"

namespace aerofit {
namespace motor_dynamics_test {

std::shared_ptr<dynamics::Motor> TriangleMotor(double peak_n, double burn_s, double m_p) {
  auto m = std::make_shared<dynamics::Motor>();
  m->time_s = {0.0, 0.3 * burn_s, burn_s};
  m->thrust_n = {0.0, peak_n, 0.0};
  m->propellant_mass_kg = m_p;
  m->Prepare();
  return m;
}

dynamics::SimulationSettings Tight() {
  dynamics::SimulationSettings s;
  s.relative_tolerance = 1e-12;
  s.absolute_tolerance = 1e-12;
  s.max_step_s = 0.01;  // the table's corners are found by the step control anyway
  return s;
}

TEST(MotorDynamics, ImpulseBurnFliesTsiolkovskyUpwards) {
  auto model = testing::TorqueFreeBody();
  model.body = dynamics::RigidBody([] {
    dynamics::MassProperties p;
    p.mass_kg = 20.0;
    p.ixx_kg_m2 = 0.05;
    p.iyy_kg_m2 = p.izz_kg_m2 = 4.0;
    return p;
  }());
  model.gravity.g_m_s2 = 9.80665;
  const double m_p = 6.0, burn_s = 4.0, peak_n = 2400.0;
  model.motor = TriangleMotor(peak_n, burn_s, m_p);
  model.ignition_s = 1.0;  // the table's zero one second into the flight
  model.thrust_scale = 1.05;
  // Straight up (theta = 90 deg) at 10 m/s along body x: the half second before
  // ignition takes 4.9 m/s of it.
  auto x0 = testing::InitialState(10.0, 0, 0, 0, 0, 0, 0.0, M_PI / 2, 0.0);
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;
  plan.times_s = {0.5, 1.0 + burn_s + 0.5};
  plan.t_end_s = 1.0 + burn_s + 0.5;
  const auto r = dynamics::Simulate(model, 0.0, x0, plan, Tight());
  ASSERT_TRUE(r.ok()) << r.termination;
  const double impulse = 1.05 * 0.5 * peak_n * burn_s;  // the scaled triangle
  const double m0 = 20.0 + m_p, mb = 20.0;
  // Velocity up (-Z_P) at the end: 10 - g t_end + (I / m_p) ln(m0 / mb).
  const double v_up = 10.0 - 9.80665 * plan.t_end_s + impulse / m_p * std::log(m0 / mb);
  const auto& end = r.samples.back().x;
  const Eigen::Vector3d v_planet = dynamics::BodyToPlanet<double, 13>(end) * end.segment<3>(3);
  // rtol 1e-12 over a few hundred steps: 1e-8 of the 400 m/s is far above its error.
  EXPECT_NEAR(-v_planet[2], v_up, 1e-8 * 400.0);
  EXPECT_NEAR(v_planet[0], 0.0, 1e-9);
  // Before ignition: no thrust, the burnout body plus its full load falling freely.
  const auto& early = r.samples.front();
  EXPECT_DOUBLE_EQ(early.t_s, 0.5);
  const Eigen::Vector3d v_early =
      dynamics::BodyToPlanet<double, 13>(early.x) * early.x.segment<3>(3);
  EXPECT_NEAR(-v_early[2], 10.0 - 9.80665 * 0.5, 1e-9);
  // The derived quantities carry the thrust and the mass.
  const auto f = dynamics::ComputeFlightQuantities(model, early.x, early.t_s);
  EXPECT_DOUBLE_EQ(f.mass_kg, m0);
  EXPECT_EQ(f.force_thrust_body_n.norm(), 0.0);
  const auto g = dynamics::ComputeFlightQuantities(model, early.x, 1.0 + 0.3 * burn_s);
  EXPECT_NEAR(g.force_thrust_body_n[0], 1.05 * peak_n, 1e-9);
  // At the peak 30 % of the impulse is delivered, so 30 % of the propellant burned.
  EXPECT_NEAR(g.mass_kg, mb + 0.7 * m_p, 1e-12);
}

// The grain's centre and inertia over the burn, by hand: burnout body m_b at x_b with
// I_b about it, grain m_g(t) at x_g with its own I_g0 m_g / m_p.
struct HandGrain {
  double m_b, x_b, iyy_b, m_p, x_g, iyy_g0;
  double XCm(double m_g) const { return (m_b * x_b + m_g * x_g) / (m_b + m_g); }
  double Iyy(double m_g) const {
    const double c = XCm(m_g);
    return iyy_b + m_b * (x_b - c) * (x_b - c) + m_g * (x_g - c) * (x_g - c) + iyy_g0 * m_g / m_p;
  }
};

// In vacuum, no gravity: 12 kg at burnout, its centre 1.1 m behind O.
dynamics::VehicleModel<double> BurnoutBody() {
  auto model = testing::TorqueFreeBody();
  dynamics::MassProperties p;
  p.mass_kg = 12.0;
  p.ixx_kg_m2 = 0.04;
  p.iyy_kg_m2 = p.izz_kg_m2 = 3.0;
  model.body = dynamics::RigidBody(p);
  model.r_cm_m = Eigen::Vector3d(-1.1, 0, 0);
  return model;
}

TEST(MotorDynamics, MisalignedThrustTurnsTheBurningBodyAboutItsMovingCentre) {
  auto model = BurnoutBody();
  const double m_p = 4.0, burn_s = 3.0, thrust_n = 800.0, delta = 0.2e-3;
  auto motor = std::make_shared<dynamics::Motor>();
  motor->time_s = {0.0, burn_s};
  motor->thrust_n = {thrust_n, thrust_n};  // constant: the burned fraction is t / t_b
  motor->propellant_mass_kg = m_p;
  motor->grain_x_m = -1.8;
  motor->propellant_iyy_full_kg_m2 = 0.5;
  motor->propellant_ixx_full_kg_m2 = 0.01;
  motor->nozzle_x_m = -2.3;
  motor->misalignment_pitch_rad = delta;
  motor->Prepare();
  model.motor = motor;
  auto x0 = testing::InitialState(0, 0, 0, 0, 0, 0, 0.0, 0.0, 0.0);
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;
  for (int k = 1; k <= 10; ++k) plan.times_s.push_back(0.29 * k);
  plan.t_end_s = plan.times_s.back();
  const auto r = dynamics::Simulate(model, 0.0, x0, plan, Tight());
  ASSERT_TRUE(r.ok()) << r.termination;
  const HandGrain h{12.0, -1.1, 3.0, m_p, -1.8, 0.5};
  // M_y = -(x_n - x_cm) F_z with F_z = -s T sin(delta): the nozzle behind the centre
  // and the thrust tipped towards -z turn the nose down (q < 0); the jet damps it,
  // -m' (x_n - x_cm)^2 q. So I_yy(t) q' = arm(t) T sin(delta) - m' arm(t)^2 q, a
  // scalar linear equation integrated here by RK4 at 1e-4 s (error ~1e-16 of q).
  const double burn_rate = m_p / burn_s;
  auto q_dot = [&](double t, double q) {
    const double m_g = m_p * (1.0 - t / burn_s);
    const double arm = -2.3 - h.XCm(m_g);
    return (arm * thrust_n * std::sin(delta) - burn_rate * arm * arm * q) / h.Iyy(m_g);
  };
  double t_q = 0.0, q_hand = 0.0;
  auto q_at = [&](double t_end) {
    const double step = 1e-4;
    while (t_q < t_end - 1e-12) {
      const double dt = std::min(step, t_end - t_q);
      const double k1 = q_dot(t_q, q_hand), k2 = q_dot(t_q + dt / 2, q_hand + dt / 2 * k1);
      const double k3 = q_dot(t_q + dt / 2, q_hand + dt / 2 * k2);
      const double k4 = q_dot(t_q + dt, q_hand + dt * k3);
      q_hand += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      t_q += dt;
    }
    return q_hand;
  };
  for (const auto& smp : r.samples) {
    if (smp.kind != dynamics::SampleKind::kTime) continue;
    const double q_exact = q_at(smp.t_s);
    // q is about -1e-3 rad/s; p and r stay zero (no products of inertia, no roll).
    // The tolerance: the integrator's 1e-12 over the quantities' scale (and, to
    // second order, the body's turning through ~1e-3 rad, which leaves M_y as it is:
    // the moment is in body axes and the thrust fixed in them).
    EXPECT_NEAR(smp.x[7], q_exact, 1e-10 + 1e-8 * std::abs(q_exact)) << smp.t_s;
    EXPECT_NEAR(smp.x[6], 0.0, 1e-12);
    EXPECT_NEAR(smp.x[8], 0.0, 1e-12);
    EXPECT_LT(smp.x[7], 0.0);
    // The mass properties of this instant, by hand.
    const double m_g = m_p * (1.0 - std::min(smp.t_s, burn_s) / burn_s);
    const dynamics::MassNow now =
        dynamics::MassAt(*motor, 12.0, model.r_cm_m, model.body.inertia, smp.t_s);
    EXPECT_NEAR(now.mass_kg, 12.0 + m_g, 1e-12);
    EXPECT_NEAR(now.r_cm_m[0], h.XCm(m_g), 1e-12);
    EXPECT_NEAR(now.inertia(1, 1), h.Iyy(m_g), 1e-12);
    EXPECT_NEAR(now.inertia(0, 0), 0.04 + 0.01 * m_g / m_p, 1e-12);
  }
}

TEST(MotorDynamics, TheJetDampsThePitchRateAsItsAngularMomentumLeaves) {
  // No misalignment: a pitch rate q0 decays as q0 exp(-int m' l_e(t)^2 / I_yy(t) dt)
  // (Simpson's rule here), l_e the nozzle's distance from the moving centre.
  auto model = BurnoutBody();
  const double m_p = 4.0, burn_s = 3.0;
  auto motor = std::make_shared<dynamics::Motor>();
  motor->time_s = {0.0, burn_s};
  motor->thrust_n = {800.0, 800.0};
  motor->propellant_mass_kg = m_p;
  motor->constant_flow = true;
  motor->grain_x_m = -1.8;
  motor->nozzle_x_m = -2.3;
  motor->Prepare();
  model.motor = motor;
  const double q0 = 0.5;
  auto x0 = testing::InitialState(0, 0, 0, 0, q0, 0, 0.0, 0.0, 0.0);
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;
  plan.times_s = {1.0, 2.0, 2.9, 3.5};
  plan.t_end_s = 3.5;
  const auto r = dynamics::Simulate(model, 0.0, x0, plan, Tight());
  ASSERT_TRUE(r.ok()) << r.termination;
  const HandGrain h{12.0, -1.1, 3.0, m_p, -1.8, 0.0};
  auto decay = [&](double t) {
    if (t >= burn_s) return 0.0;
    const double m_g = m_p * (1.0 - t / burn_s);
    const double arm = -2.3 - h.XCm(m_g);
    return (m_p / burn_s) * arm * arm / h.Iyy(m_g);
  };
  for (const auto& smp : r.samples) {
    if (smp.kind != dynamics::SampleKind::kTime) continue;
    const double t = std::min(smp.t_s, burn_s);
    const int n = 2000;
    double sum = decay(0) + decay(t - 1e-12);
    for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * decay(i * t / n);
    const double q_exact = q0 * std::exp(-sum * t / n / 3.0);
    EXPECT_NEAR(smp.x[7], q_exact, 1e-9) << smp.t_s;
    EXPECT_LT(smp.x[7], 0.8 * q0);  // a visible decay: the test can fail
  }
}

TEST(MotorDynamics, TanksArePointMassesAtTheirPlacesDrainingAtTheirFlows) {
  dynamics::Motor motor;
  motor.time_s = {0.0, 10.0};
  motor.thrust_n = {500.0, 500.0};
  motor.propellant_mass_kg = 5.0;
  motor.tanks = {{-0.5, 3.0, 0.5}, {-1.5, 2.0, 0.25}};  // empty at 6 s and at 8 s
  motor.Prepare();
  const Eigen::Matrix3d i_b = Eigen::Vector3d(0.1, 2.0, 2.0).asDiagonal();
  const Eigen::Vector3d r_b(-1.0, 0, 0);
  for (double t : {0.0, 2.0, 7.0, 9.0}) {
    const double m1 = std::max(0.0, 3.0 - 0.5 * t), m2 = std::max(0.0, 2.0 - 0.25 * t);
    const double m = 10.0 + m1 + m2;
    const double c = (10.0 * -1.0 + m1 * -0.5 + m2 * -1.5) / m;
    const double iyy = 2.0 + 10.0 * (c + 1.0) * (c + 1.0) + m1 * (c + 0.5) * (c + 0.5) +
                       m2 * (c + 1.5) * (c + 1.5);
    const dynamics::MassNow now = dynamics::MassAt(motor, 10.0, r_b, i_b, t);
    EXPECT_NEAR(now.mass_kg, m, 1e-12) << t;
    EXPECT_NEAR(now.r_cm_m[0], c, 1e-12) << t;
    EXPECT_NEAR(now.inertia(1, 1), iyy, 1e-12) << t;
    EXPECT_NEAR(now.inertia(2, 2), iyy, 1e-12) << t;
    EXPECT_NEAR(now.inertia(0, 0), 0.1, 1e-12) << t;  // point masses on the axis
    EXPECT_NEAR(now.inertia_inverse(1, 1), 1.0 / iyy, 1e-12) << t;
  }
}

TEST(MotorDynamics, AModelWithAMotorRefusesToBeEvaluatedWithoutTheTime) {
  auto model = testing::TorqueFreeBody();
  model.motor = TriangleMotor(100.0, 1.0, 0.5);
  const auto x = testing::InitialState(10, 0, 0, 0, 0, 0, 0, 0, 0);
  dynamics::QuaternionState<double> xdot;
  EXPECT_THROW((dynamics::EvaluateRhs<double, 13>(model, x, &xdot)), std::logic_error);
  EXPECT_TRUE((dynamics::EvaluateRhsAt<double, 13>(model, 0.3, x, &xdot)));
}

}  // namespace motor_dynamics_test
}  // namespace aerofit

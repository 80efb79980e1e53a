// The integrators and formulations behind Simulate(), each against an independent
// reference: a tight-tolerance Dormand-Prince run, an analytic solution, or the
// lecture's claim (the pseudo-explicit form is a first-order approximation).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <string>

#include "aerofit/dynamics/simulate.hpp"
#include "dynamics/runge_kutta.hpp"
#include "tests/test_models.hpp"

namespace aerofit {
namespace integrators_test {

using dynamics::AttitudeForm;
using dynamics::Formulation;
using dynamics::IntegrationStatus;
using dynamics::IntegratorKind;
using dynamics::OutputPlan;
using dynamics::QuaternionState;
using dynamics::SampleKind;
using dynamics::SimulationResult;
using dynamics::SimulationSettings;

constexpr double kDeg = M_PI / 180.0;

// Capsule at 1000 m/s, total angle of attack 10 deg (phi_alphaT = 30 deg), rolling
// and coning: about 25 pitch oscillations (omega ~ 800 rad/s) in 0.2 s.
QuaternionState<double> CapsuleStart() {
  const double speed = 1000.0, alpha_t = 10 * kDeg, phi_at = 30 * kDeg;
  return testing::InitialState(
      speed * std::cos(alpha_t), speed * std::sin(alpha_t) * std::sin(phi_at),
      speed * std::sin(alpha_t) * std::cos(phi_at), 30.0, 5.0, -8.0, 0.02, 0.05, 0.1);
}

OutputPlan CapsulePlan() {
  OutputPlan plan;
  plan.t_end_s = 0.2;
  plan.stop_at_ground = false;
  for (int i = 1; i < 20; ++i) plan.times_s.push_back(0.01 * i);
  return plan;
}

SimulationSettings Settings(Formulation f, IntegratorKind k, double rtol, double atol,
                            double h = 1e-5) {
  SimulationSettings s;
  s.formulation = f;
  s.integrator = k;
  s.relative_tolerance = rtol;
  s.absolute_tolerance = atol;
  s.fixed_step_s = h;
  return s;
}

// Largest difference over all samples, each group of states scaled by its own size:
// position by the distance flown (first to last sample), velocity by the initial
// speed, body rates by the largest rate of the reference, Euler parameters (unit
// norm) by 1, up to their sign (q and -q are the same attitude; eqs 32-36 pick
// e4 >= 0, the integrated ones are continuous).
std::array<double, 4> GroupErrors(const SimulationResult& a, const SimulationResult& ref) {
  EXPECT_EQ(a.samples.size(), ref.samples.size());
  const auto& r0 = ref.samples.front().x;
  const double distance = (ref.samples.back().x.head<3>() - r0.head<3>()).norm();
  double rate_scale = 0.0;
  for (const auto& s : ref.samples) rate_scale = std::max(rate_scale, s.x.segment<3>(6).norm());
  const double scale[4] = {distance, r0.segment<3>(3).norm(), rate_scale, 1.0};
  std::array<double, 4> worst{0, 0, 0, 0};
  for (std::size_t i = 0; i < std::min(a.samples.size(), ref.samples.size()); ++i) {
    EXPECT_EQ(a.samples[i].t_s, ref.samples[i].t_s);
    const auto& x = a.samples[i].x;
    const auto& y = ref.samples[i].x;
    const double e[4] = {(x.head<3>() - y.head<3>()).norm(),
                         (x.segment<3>(3) - y.segment<3>(3)).norm(),
                         (x.segment<3>(6) - y.segment<3>(6)).norm(),
                         std::min((x.segment<4>(9) - y.segment<4>(9)).norm(),
                                  (x.segment<4>(9) + y.segment<4>(9)).norm())};
    for (int g = 0; g < 4; ++g) worst[g] = std::max(worst[g], e[g] / scale[g]);
  }
  return worst;
}

double ScaledError(const SimulationResult& a, const SimulationResult& ref) {
  const auto e = GroupErrors(a, ref);
  return *std::max_element(e.begin(), e.end());
}

SimulationResult Reference() {
  // rtol 1e-13: its own error is some 1e-11, far below every bound checked here.
  return dynamics::Simulate(
      testing::CapsuleModel(), 0.0, CapsuleStart(), CapsulePlan(),
      Settings(Formulation::kExact, IntegratorKind::kDormandPrince, 1e-13, 1e-15));
}

// (a) Every exact-model integrator, and the implicit formulation, against the
// reference, at rtol = 1e-8.
//
// Bound. Each adaptive integrator keeps its local error per step below rtol |y| (in
// its weighted norm). The global error is the sum of those local errors carried
// forward by the flow; over these ~25 pitch periods the flow is close to neutrally
// stable (errors in phase persist, they neither grow nor decay much), so, without
// counting on any cancellation, global <= n_steps x rtol, with n_steps the run's own
// step count (1,500-5,000 here). Measured errors lie 2.5x (BDF) to 50x (DOPRI5)
// inside it: BDF's error estimate is the least sharp.
// Convergence. Tightening rtol by 100 must cut the error by at least 20x (ideal
// tolerance proportionality gives 100; variable-order BDF/Adams give ~50), which
// shows each one converges to the reference rather than just lying near it.
// RK4 (fixed h = 1e-5 s, not tolerance-driven): its phase error per step is about
// (h omega)^5 / 120 ~ 3e-13 at omega ~ 800 rad/s, over 20,000 steps ~5e-9; bound
// 2e-8.
TEST(Integrators, AllAgreeWithTightDormandPrince) {
  const auto model = testing::CapsuleModel();
  const SimulationResult ref = Reference();
  ASSERT_TRUE(ref.ok()) << ref.termination;
  const double rtol = 1e-8, atol = 1e-10;
  struct Case {
    const char* name;
    SimulationSettings s;
  };
  SimulationSettings euler =
      Settings(Formulation::kExact, IntegratorKind::kDormandPrince, rtol, atol);
  euler.attitude = AttitudeForm::kEuler;
  const Case cases[] = {
      {"cvodes-bdf", Settings(Formulation::kExact, IntegratorKind::kCvodesBdf, rtol, atol)},
      {"cvodes-adams", Settings(Formulation::kExact, IntegratorKind::kCvodesAdams, rtol, atol)},
      {"idas (x' - f(x))", Settings(Formulation::kExact, IntegratorKind::kIdas, rtol, atol)},
      {"idas (implicit)", Settings(Formulation::kImplicit, IntegratorKind::kIdas, rtol, atol)},
      {"dormand-prince", Settings(Formulation::kExact, IntegratorKind::kDormandPrince, rtol, atol)},
      {"dormand-prince, Euler form", euler},
      {"dop853", Settings(Formulation::kExact, IntegratorKind::kDop853, rtol, atol)},
      {"vern9", Settings(Formulation::kExact, IntegratorKind::kVerner98, rtol, atol)},
      {"rk4 h = 1e-5", Settings(Formulation::kExact, IntegratorKind::kRk4, rtol, atol, 1e-5)},
  };
  for (const Case& c : cases) {
    std::string why;
    ASSERT_TRUE(c.s.IsValid(&why)) << c.name << ": " << why;
    const SimulationResult r = dynamics::Simulate(model, 0.0, CapsuleStart(), CapsulePlan(), c.s);
    ASSERT_TRUE(r.ok()) << c.name << ": " << r.termination;
    EXPECT_EQ(r.termination, "end time") << c.name;
    EXPECT_EQ(r.samples.back().t_s, 0.2) << c.name;  // never past the end
    EXPECT_GT(r.steps, 0) << c.name;
    EXPECT_GT(r.rhs_evaluations, r.steps) << c.name;
    const auto g = GroupErrors(r, ref);
    const double e = ScaledError(r, ref);
    std::cout << "  " << c.name << ": " << e << " (position " << g[0] << ", velocity " << g[1]
              << ", rates " << g[2] << ", attitude " << g[3] << "), " << r.steps << " steps, "
              << r.rhs_evaluations << " evaluations\n";
    if (c.s.integrator == IntegratorKind::kRk4) {
      EXPECT_LT(e, 2e-8) << c.name;
      continue;
    }
    EXPECT_LT(e, r.steps * rtol) << c.name;
    SimulationSettings tight = c.s;
    tight.relative_tolerance *= 0.01;
    tight.absolute_tolerance *= 0.01;
    const double e_tight =
        ScaledError(dynamics::Simulate(model, 0.0, CapsuleStart(), CapsulePlan(), tight), ref);
    std::cout << "    at rtol/100: " << e_tight << " (" << e / e_tight << "x smaller)\n";
    EXPECT_LT(e_tight, e / 20) << c.name;
  }
}

// (b) The pseudo-explicit form (alpha_dot, beta_dot by backward differences, held
// over each step) converges to the exact model at first order: its rates lag the
// true ones by about one step. The RK4 truncation error at these h is below 1e-6
// and the first-order term some 1e-3..1e-2, so the ratio is clean.
TEST(Integrators, PseudoExplicitConvergesAtFirstOrder) {
  const auto model = testing::CapsuleModel();
  const SimulationResult ref = Reference();
  ASSERT_TRUE(ref.ok());
  double previous = 0.0;
  for (double h : {4e-5, 2e-5, 1e-5, 5e-6}) {
    const SimulationResult r =
        dynamics::Simulate(model, 0.0, CapsuleStart(), CapsulePlan(),
                           Settings(Formulation::kPseudoExplicit, IntegratorKind::kRk4, 0, 0, h));
    ASSERT_TRUE(r.ok()) << r.termination;
    const double e = ScaledError(r, ref);
    std::cout << "  pseudo-explicit h = " << h << ": scaled error " << e << "\n";
    EXPECT_GT(e, 1e-6);  // an approximation, visibly so
    if (previous > 0) {
      const double ratio = previous / e;
      EXPECT_GT(ratio, 1.7) << "h = " << h;
      EXPECT_LT(ratio, 2.3) << "h = " << h;
    }
    previous = e;
  }
}

// (c) DOPRI5's dense output (Shampine's 4th-order continuous extension) on the
// harmonic oscillator x'' = -w^2 x. With the step fixed (max_step = initial step,
// a tolerance that never rejects), its error at mid-step against the exact flow
// from the step's own start is local, O(h^5): halving h divides it by ~2^5 = 32.
TEST(Integrators, DormandPrinceDenseOutputIsFourthOrder) {
  const double w = 3.0;
  using Vec2 = Eigen::Vector2d;
  const auto rhs = [w](double, const Vec2& y, Vec2* yd) {
    *yd << y[1], -w * w * y[0];
    return true;
  };
  const auto flow = [w](double s, const Vec2& y) {  // exact solution map over time s
    return Vec2(std::cos(w * s) * y[0] + std::sin(w * s) / w * y[1],
                -w * std::sin(w * s) * y[0] + std::cos(w * s) * y[1]);
  };
  double previous = 0.0;
  for (double h : {0.1, 0.05, 0.025}) {
    dynamics::RungeKuttaSettings s;
    s.relative_tolerance = s.absolute_tolerance = 1e6;  // accept every step
    s.initial_step_s = s.max_step_s = h;
    dynamics::DormandPrince<double, 2, decltype(rhs)> dp(rhs, s);
    ASSERT_EQ(dp.Start(0.0, Vec2(1.0, 0.0)), IntegrationStatus::kOk);
    double worst = 0.0;
    while (dp.t() < 2.0 - 1e-12) {
      const Vec2 y0 = dp.y();
      ASSERT_EQ(dp.Step(2.0), IntegrationStatus::kOk);
      const double t0 = dp.last_step_start(), hh = dp.t() - t0;
      for (double frac : {0.25, 0.5, 0.75})
        worst = std::max(worst, (dp.Interpolate(t0 + frac * hh) - flow(frac * hh, y0)).norm());
    }
    std::cout << "  dense output h = " << h << ": local error " << worst << "\n";
    if (previous > 0) {
      EXPECT_GT(previous / worst, 24.0) << "h = " << h;
      EXPECT_LT(previous / worst, 40.0) << "h = " << h;
    }
    previous = worst;
  }
  // And adaptively, against the analytic solution: global error near the tolerance.
  dynamics::RungeKuttaSettings s;
  s.relative_tolerance = 1e-10;
  s.absolute_tolerance = 1e-12;
  dynamics::DormandPrince<double, 2, decltype(rhs)> dp(rhs, s);
  ASSERT_EQ(dp.Start(0.0, Vec2(1.0, 0.0)), IntegrationStatus::kOk);
  double worst = 0.0;
  while (dp.t() < 10.0) {
    ASSERT_EQ(dp.Step(10.0), IntegrationStatus::kOk);
    const double t0 = dp.last_step_start(), t = t0 + 0.5 * (dp.t() - t0);
    worst = std::max(worst, (dp.Interpolate(t) - flow(t, Vec2(1.0, 0.0))).norm());
  }
  EXPECT_LT(worst, 1e-8);  // ~5 periods: 100 x rtol, as in (a)
}

// A body in vacuum (density 1e-30, no aero coefficients) under gravity, no rotation.
dynamics::VehicleModel<double> VacuumUnderGravity() {
  dynamics::VehicleModel<double> m = testing::TorqueFreeBody();
  m.gravity = dynamics::Gravity::Earth();
  return m;
}

// (d) Stations and the ground on a vacuum parabola: X_P = u0 t, Z_P = Z0 + w0 t +
// g t^2 / 2 (level attitude, body axes = planet axes). DOPRI5 and its dense output
// are exact for quadratics, so the located times are right to round-off.
TEST(Integrators, EventsOnVacuumParabola) {
  const double u0 = 100.0, w0 = -20.0, z0 = -50.0, g = 9.80665;
  QuaternionState<double> x0 = testing::InitialState(u0, 0, w0, 0, 0, 0, 0, 0, 0);
  x0[2] = z0;
  OutputPlan plan;
  plan.t_end_s = 20.0;
  plan.stations_x_m = {10.0, 20.0, 30.0};
  plan.stop_at_ground = true;
  const double t_ground = (-w0 + std::sqrt(w0 * w0 - 2 * g * z0)) / g;  // root of Z_P(t) = 0
  struct Case {
    IntegratorKind kind;
    double tolerance;  // on the event times
  };
  // CVODES BDF is not exact for a quadratic (it starts at order 1): its event times
  // carry its global error, ~100 x rtol of t as in (a).
  for (const Case c :
       {Case{IntegratorKind::kDormandPrince, 1e-10}, Case{IntegratorKind::kCvodesBdf, 1e-7}}) {
    const SimulationResult r = dynamics::Simulate(
        VacuumUnderGravity(), 0.0, x0, plan, Settings(Formulation::kExact, c.kind, 1e-10, 1e-12));
    ASSERT_TRUE(r.ok()) << r.termination;
    EXPECT_EQ(r.termination, "ground");
    int stations = 0;
    for (const auto& s : r.samples) {
      if (s.kind == SampleKind::kStation) {
        const double x = plan.stations_x_m[s.index];
        EXPECT_NEAR(s.t_s, x / u0, c.tolerance) << ToString(c.kind) << " station " << x;
        EXPECT_NEAR(s.x[0], x, 1e-9);
        ++stations;
      }
    }
    EXPECT_EQ(stations, 3);
    ASSERT_EQ(r.samples.back().kind, SampleKind::kGround);
    EXPECT_NEAR(r.samples.back().t_s, t_ground, c.tolerance * t_ground) << ToString(c.kind);
    EXPECT_NEAR(r.t_final_s, t_ground, c.tolerance * t_ground);
    EXPECT_NEAR(r.samples.back().x[2], 0.0, 1e-8);
  }
}

// (e) A body pitching at q = 1 rad/s from theta = 80 deg (principal axes, no aero,
// no gravity, so q stays 1): theta = 80 deg + t, through 90 deg at t = pi/18 s. The
// Euler form must stop there and say why, with every integrator; the quaternion
// form runs through. (With phi = 0 the numerators of eqs 19 and 21 vanish too, so
// only the chart check in Simulate, not a blow-up, can catch the crossing: the
// hardest case for it.)
TEST(Integrators, EulerSingularityReportedQuaternionRunsThrough) {
  dynamics::VehicleModel<double> model = testing::TorqueFreeBody();
  dynamics::MassProperties p = model.body.properties;
  p.ixy_kg_m2 = p.ixz_kg_m2 = p.iyz_kg_m2 = 0.0;
  model.body = dynamics::RigidBody(p);
  const QuaternionState<double> x0 = testing::InitialState(0, 0, 0, 0, 1.0, 0, 0, 80 * kDeg, 0);
  OutputPlan plan;
  plan.t_end_s = 0.5;
  plan.stop_at_ground = false;
  plan.times_s = {0.1, 0.3};
  const double t_singular = 10 * kDeg;
  const auto attitude_error = [](const dynamics::TrajectorySample<double, 13>& s) {
    const Eigen::Matrix3d expected = dynamics::BodyToPlanetFromEuler(0.0, 80 * kDeg + s.t_s, 0.0);
    return (dynamics::BodyToPlanet<double, 13>(s.x) - expected).norm();
  };

  const SimulationResult q = dynamics::Simulate(
      model, 0.0, x0, plan,
      Settings(Formulation::kExact, IntegratorKind::kDormandPrince, 1e-10, 1e-12));
  ASSERT_TRUE(q.ok()) << q.termination;
  for (const auto& s : q.samples) EXPECT_LT(attitude_error(s), 1e-9) << "t = " << s.t_s;

  for (const IntegratorKind kind :
       {IntegratorKind::kDormandPrince, IntegratorKind::kRk4, IntegratorKind::kCvodesBdf,
        IntegratorKind::kCvodesAdams, IntegratorKind::kIdas}) {
    SimulationSettings s = Settings(Formulation::kExact, kind, 1e-10, 1e-12, 1e-3);
    s.attitude = AttitudeForm::kEuler;
    const SimulationResult e = dynamics::Simulate(model, 0.0, x0, plan, s);
    EXPECT_EQ(e.status, IntegrationStatus::kRhsFailed) << ToString(kind);
    EXPECT_NE(e.termination.find("Euler-angle singularity (theta = +-90 deg) at t = "),
              std::string::npos)
        << ToString(kind) << ": " << e.termination;
    std::cout << "  " << ToString(kind) << ": " << e.termination << " (" << e.steps << " steps)\n";
    const std::size_t at = e.termination.find("at t = ");
    ASSERT_NE(at, std::string::npos);
    EXPECT_NEAR(std::stod(e.termination.substr(at + 7)), t_singular, 1e-4) << ToString(kind);
    EXPECT_LE(e.t_final_s, t_singular) << ToString(kind);
    EXPECT_LT(e.steps, 100000) << ToString(kind);  // gave up, did not creep
    // What came before is right: the sample at 0.1 s.
    ASSERT_FALSE(e.samples.empty()) << ToString(kind);
    EXPECT_EQ(e.samples.front().t_s, 0.1);
    EXPECT_LT(attitude_error(e.samples.front()), 1e-8) << ToString(kind);
    for (const auto& smp : e.samples) EXPECT_LT(smp.t_s, t_singular);
  }
}

TEST(Integrators, SettingsValidation) {
  std::string why;
  EXPECT_TRUE(SimulationSettings{}.IsValid(&why)) << why;
  EXPECT_FALSE(
      Settings(Formulation::kImplicit, IntegratorKind::kDormandPrince, 1e-8, 1e-10).IsValid(&why));
  EXPECT_NE(why.find("idas"), std::string::npos) << why;
  EXPECT_FALSE(Settings(Formulation::kPseudoExplicit, IntegratorKind::kCvodesBdf, 1e-8, 1e-10)
                   .IsValid(&why));
  EXPECT_NE(why.find("rk4"), std::string::npos) << why;
  EXPECT_FALSE(
      Settings(Formulation::kExact, IntegratorKind::kCvodesAdams, -1, 1e-10).IsValid(&why));
  EXPECT_FALSE(Settings(Formulation::kExact, IntegratorKind::kRk4, 1e-8, 1e-10, 0.0).IsValid(&why));
  const SimulationResult r =
      dynamics::Simulate(testing::CapsuleModel(), 0.0, CapsuleStart(), CapsulePlan(),
                         Settings(Formulation::kImplicit, IntegratorKind::kRk4, 1e-8, 1e-10));
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.termination.find("invalid simulation settings"), std::string::npos);
}

}  // namespace integrators_test
}  // namespace aerofit

// Vacuum flight against the analytic parabola. The body tumbles (non-zero p, q, r
// with products of inertia), so the body-axis velocity changes all the time through
// the -Omega x V terms of eqs (6)-(8) and gravity enters in body axes through
// eqs (51)-(53); only if all of that and eq (22) are right does the centre of mass
// fly X(t) = X0 + V0 t + g t^2 / 2 k_P in the planet frame.
#include <gtest/gtest.h>

#include "aerofit/dynamics/simulate.hpp"
#include "tests/test_models.hpp"

namespace aerofit {
namespace vacuum_flight_test {

TEST(VacuumFlight, TumblingBodyFliesTheAnalyticParabola) {
  auto model = testing::TorqueFreeBody();  // no aero (density 1e-30)
  model.gravity = dynamics::Gravity::Mars();
  const double g = model.gravity.g_m_s2;
  auto x0 = testing::InitialState(40.0, -7.0, 12.0, 3.0, -2.0, 5.0, 0.4, 0.3, -0.7);
  x0[0] = 10.0;
  x0[1] = -5.0;
  x0[2] = -2000.0;
  const Eigen::Vector3d p0 = x0.segment<3>(0);
  const Eigen::Vector3d v0 = dynamics::BodyToPlanet<double, 13>(x0) * x0.segment<3>(3);
  dynamics::OutputPlan plan;
  plan.t_end_s = 20.0;
  plan.stop_at_ground = false;
  for (int k = 1; k <= 100; ++k) plan.times_s.push_back(0.2 * k);
  for (auto kind :
       {dynamics::IntegratorKind::kDop853, dynamics::IntegratorKind::kVerner98,
        dynamics::IntegratorKind::kDormandPrince, dynamics::IntegratorKind::kCvodesAdams}) {
    dynamics::SimulationSettings s;
    s.integrator = kind;
    s.relative_tolerance = 1e-12;
    s.absolute_tolerance = 1e-12;
    const auto r = dynamics::Simulate(model, 0.0, x0, plan, s);
    ASSERT_TRUE(r.ok()) << r.termination;
    double worst_p = 0, worst_v = 0;
    for (const auto& smp : r.samples) {
      const double t = smp.t_s;
      const Eigen::Vector3d p_exact = p0 + v0 * t + Eigen::Vector3d(0, 0, 0.5 * g * t * t);
      const Eigen::Vector3d v_exact = v0 + Eigen::Vector3d(0, 0, g * t);
      const Eigen::Vector3d v_planet =
          dynamics::BodyToPlanet<double, 13>(smp.x) * smp.x.segment<3>(3);
      worst_p = std::max(worst_p, (smp.x.segment<3>(0) - p_exact).norm());
      worst_v = std::max(worst_v, (v_planet - v_exact).norm());
    }
    // Positions reach ~1 km and speeds ~80 m/s; at rtol 1e-12 over ~several
    // thousand steps of a tumbling body the global error stays below 1e-9 relative.
    EXPECT_LT(worst_p, 1e-6) << dynamics::ToString(kind);
    EXPECT_LT(worst_v, 1e-7) << dynamics::ToString(kind);
  }
}

}  // namespace vacuum_flight_test
}  // namespace aerofit

// The 13-state quaternion form and the 12-state Euler form are two integrations of
// the same motion: away from theta = +-90 deg they must agree to the integration
// accuracy.
#include <gtest/gtest.h>

#include "dynamics/propagate.hpp"
#include "dynamics/runge_kutta.hpp"
#include "tests/test_models.hpp"

namespace aerofit {
namespace attitude_forms_test {

template <int N>
using Rhs = testing::RhsOf<double, N>;

TEST(AttitudeForms, QuaternionAndEulerAgree) {
  const auto model = testing::CapsuleModel();
  const auto xq0 = testing::InitialState(990.0, 60.0, 140.0, 20.0, 30.0, -40.0, 0.2, 0.15, 0.3);
  const auto xe0 = dynamics::ToEulerState<double>(xq0);
  dynamics::OutputPlan plan;
  plan.t_end_s = 0.2;  // ~25 pitch cycles
  plan.stop_at_ground = false;
  for (int k = 1; k <= 100; ++k) plan.times_s.push_back(0.002 * k);
  dynamics::RungeKuttaSettings rk;
  rk.relative_tolerance = 1e-13;
  rk.absolute_tolerance = 1e-14;
  Rhs<13> rq{&model};
  Rhs<12> re{&model};
  dynamics::DormandPrince<double, 13, Rhs<13>> dq(rq, rk);
  dynamics::DormandPrince<double, 12, Rhs<12>> de(re, rk);
  const auto tq = dynamics::Propagate<double, 13>(dq, 0.0, xq0, plan);
  const auto te = dynamics::Propagate<double, 12>(de, 0.0, xe0, plan);
  ASSERT_EQ(tq.status, dynamics::IntegrationStatus::kOk);
  ASSERT_EQ(te.status, dynamics::IntegrationStatus::kOk);
  ASSERT_EQ(tq.samples.size(), te.samples.size());
  double worst_angle = 0, worst_rel = 0, max_theta = 0;
  for (std::size_t k = 0; k < tq.samples.size(); ++k) {
    const auto xq_as_e = dynamics::ToEulerState<double>(tq.samples[k].x);
    const auto& xe = te.samples[k].x;
    for (int i = 0; i < 9; ++i)
      worst_rel = std::max(worst_rel, std::abs(xq_as_e[i] - xe[i]) / (1.0 + std::abs(xe[i])));
    for (int i = 9; i < 12; ++i)
      worst_angle = std::max(worst_angle, std::abs(std::remainder(xq_as_e[i] - xe[i], 2 * M_PI)));
    max_theta = std::max(max_theta, std::abs(xe[10]));
  }
  EXPECT_LT(worst_rel, 1e-9);
  EXPECT_LT(worst_angle, 1e-9);
  EXPECT_LT(max_theta, 1.2) << "the check is meant away from theta = 90 deg";
}

}  // namespace attitude_forms_test
}  // namespace aerofit

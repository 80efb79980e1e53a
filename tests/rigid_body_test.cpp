// Rotational dynamics against conservation laws and against the vector form of
// Euler's equations.
#include <gtest/gtest.h>

#include <random>

#include "dynamics/propagate.hpp"
#include "dynamics/runge_kutta.hpp"
#include "tests/test_models.hpp"

namespace aerofit {
namespace rigid_body_test {

using dynamics::QuaternionState;

// [B] of eq (91) times (p^2, q^2, r^2, pq, pr, qr) must equal Omega x ([A] Omega),
// which is eq (14) written directly. Catches any sign slip in (91).
TEST(RigidBody, GyroscopicMatrixEqualsOmegaCrossL) {
  const auto model = testing::TorqueFreeBody();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d w(u(rng), u(rng), u(rng));
    Eigen::Matrix<double, 6, 1> quad;
    quad << w[0] * w[0], w[1] * w[1], w[2] * w[2], w[0] * w[1], w[0] * w[2], w[1] * w[2];
    const Eigen::Vector3d expected = w.cross(model.body.inertia * w);
    EXPECT_LT((model.body.gyroscopic * quad - expected).norm(), 1e-12 * (1 + expected.norm()));
  }
}

// Torque-free asymmetric body with products of inertia: the angular momentum in the
// planet frame, T_BP [A] Omega, and the rotational energy are constants of motion.
TEST(RigidBody, TorqueFreeConservesMomentumAndEnergy) {
  const auto model = testing::TorqueFreeBody();
  QuaternionState<double> x0 = testing::InitialState(10, 0, 0, 2.0, 7.0, 1.0, 0.3, -0.2, 0.5);
  const Eigen::Vector3d w0 = x0.segment<3>(6);
  const double energy0 = 0.5 * w0.dot(model.body.inertia * w0);
  const Eigen::Vector3d h0 = dynamics::BodyToPlanet<double, 13>(x0) * (model.body.inertia * w0);
  // About 100 periods of the fastest rotation (|Omega| ~ 7.4 rad/s -> T ~ 0.85 s).
  const double t_end = 100 * 2 * M_PI / w0.norm();
  dynamics::RungeKuttaSettings s;
  s.relative_tolerance = 1e-13;
  s.absolute_tolerance = 1e-15;
  testing::RhsOf<double, 13> rhs{&model};
  dynamics::DormandPrince<double, 13, testing::RhsOf<double, 13>> dp(rhs, s);
  dynamics::OutputPlan plan;
  plan.t_end_s = t_end;
  plan.stop_at_ground = false;
  for (int i = 1; i <= 200; ++i) plan.times_s.push_back(t_end * i / 200.0);
  const auto traj = dynamics::Propagate<double, 13>(dp, 0.0, x0, plan);
  ASSERT_EQ(traj.status, dynamics::IntegrationStatus::kOk);
  ASSERT_GE(traj.samples.size(), 200u);
  double worst_h = 0, worst_e = 0;
  for (const auto& smp : traj.samples) {
    const Eigen::Vector3d w = smp.x.segment<3>(6);
    const Eigen::Vector3d h = dynamics::BodyToPlanet<double, 13>(smp.x) * (model.body.inertia * w);
    worst_h = std::max(worst_h, (h - h0).norm() / h0.norm());
    worst_e = std::max(worst_e, std::abs(0.5 * w.dot(model.body.inertia * w) - energy0) / energy0);
  }
  EXPECT_LT(worst_h, 1e-9);
  EXPECT_LT(worst_e, 1e-9);
}

}  // namespace rigid_body_test
}  // namespace aerofit

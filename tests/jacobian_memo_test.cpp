// The range fit's Jacobian memo (estimation/shot_residual.hpp, JacobianMemo): a
// Jacobian asked for again at the same point is the memo's, and anything else (another
// point, another arc, a block the memo does not hold) is integrated afresh and equals
// what a cost function without a memo gives.
#include <gtest/gtest.h>

#include <memory>

#include "estimation/shot_residual.hpp"
#include "tests/range_shots.hpp"

namespace aerofit {
namespace {

struct Evaluation {
  std::vector<double> residuals;
  std::vector<std::vector<double>> jacobians;  // empty where not asked for
};

class JacobianMemoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(11);
    spec_.range_m = 30.0;
    shot_ = testing::MakeShot("1", testing::CapsuleModel(), spec_, {0.5e-3, 0.1 * M_PI / 180, true},
                              &rng);
    const double inf = std::numeric_limits<double>::infinity();
    free_ = {{estimation::CurveId::kCm0T, {1, 3}, {-0.42, 0.45}, {-inf, -inf}, {inf, inf}},
             {estimation::CurveId::kCmqPlusAlphaDot, {0}, {0.28}, {-inf}, {inf}}};
    x_ = testing::LevelLaunch(spec_);
    x_[7] += 2.0;
    a0_ = free_[0].initial;
    a1_ = free_[1].initial;
  }

  /// The fit's split-tolerance cost (residuals at 1e-9, the Jacobian at 1e-6).
  std::unique_ptr<ceres::CostFunction> Cost(int last,
                                            std::shared_ptr<estimation::JacobianMemo> memo) {
    dynamics::RungeKuttaSettings rk, loose;
    loose.relative_tolerance = 1e-6;
    loose.absolute_tolerance = 1e-9;
    return std::unique_ptr<ceres::CostFunction>(estimation::ShotResidual::Create(
        &shot_, &free_, true, rk, last, false, {}, loose, false, std::move(memo)));
  }

  /// The cost alone (no Jacobian), as Ceres evaluates a candidate step.
  std::vector<double> Residuals(const ceres::CostFunction& cost) {
    const double* params[3] = {x_.data(), a0_.data(), a1_.data()};
    std::vector<double> r(cost.num_residuals());
    EXPECT_TRUE(cost.Evaluate(params, r.data(), nullptr));
    return r;
  }

  Evaluation Evaluate(const ceres::CostFunction& cost, std::vector<bool> wanted) {
    const double* params[3] = {x_.data(), a0_.data(), a1_.data()};
    const int n = cost.num_residuals();
    Evaluation e;
    e.residuals.resize(n);
    e.jacobians.resize(3);
    double* jac[3] = {nullptr, nullptr, nullptr};
    for (int b = 0; b < 3; ++b)
      if (wanted[b]) {
        e.jacobians[b].resize(std::size_t(n) * cost.parameter_block_sizes()[b]);
        jac[b] = e.jacobians[b].data();
      }
    EXPECT_TRUE(cost.Evaluate(params, e.residuals.data(), jac));
    return e;
  }

  int Last() const { return static_cast<int>(shot_.stations.size()) - 1; }

  testing::ShotSpec spec_;
  estimation::ShotMeasurements shot_;
  std::vector<estimation::FreeCoefficient> free_;
  dynamics::QuaternionState<double> x_;
  std::vector<double> a0_, a1_;
};

TEST_F(JacobianMemoTest, SamePointIsServedFromTheMemo) {
  auto memo = std::make_shared<estimation::JacobianMemo>();
  const auto cost = Cost(Last(), memo);
  const Evaluation first = Evaluate(*cost, {true, true, true});
  // Marked, so that a served copy is told apart from a second integration.
  memo->residuals[0] += 1.0;
  memo->jacobians[1][0] += 1.0;
  const Evaluation again = Evaluate(*cost, {true, false, true});
  EXPECT_EQ(again.residuals[0], first.residuals[0] + 1.0);
  EXPECT_EQ(again.jacobians[0], first.jacobians[0]);
  EXPECT_EQ(again.jacobians[2], first.jacobians[2]);
  // Another cost function of the same shot and arc (the next stage's problem) too.
  const auto next = Cost(Last(), memo);
  const Evaluation other = Evaluate(*next, {true, true, false});
  EXPECT_EQ(other.jacobians[1][0], first.jacobians[1][0] + 1.0);
}

TEST_F(JacobianMemoTest, AnythingElseIsIntegratedAndEqualsTheCostWithoutAMemo) {
  auto memo = std::make_shared<estimation::JacobianMemo>();
  const auto cost = Cost(Last(), memo);
  const auto plain = Cost(Last(), nullptr);
  // Held for blocks 0 and 2 only: a request for block 1 is integrated afresh.
  Evaluate(*cost, {true, false, true});
  memo->residuals[0] += 1.0;
  const Evaluation all = Evaluate(*cost, {true, true, true});
  const Evaluation truth = Evaluate(*plain, {true, true, true});
  EXPECT_EQ(all.residuals, truth.residuals);
  for (int b = 0; b < 3; ++b) EXPECT_EQ(all.jacobians[b], truth.jacobians[b]) << b;
  // Another point.
  x_[8] += 0.5;
  memo->residuals[0] += 1.0;
  EXPECT_EQ(Evaluate(*cost, {true, true, true}).residuals,
            Evaluate(*plain, {true, true, true}).residuals);
  // Another arc sharing the memo (an earlier stage's problem).
  memo->residuals[0] += 1.0;
  const auto shorter = Cost(Last() / 2, memo);
  const auto shorter_plain = Cost(Last() / 2, nullptr);
  const Evaluation s = Evaluate(*shorter, {true, true, true});
  const Evaluation t = Evaluate(*shorter_plain, {true, true, true});
  EXPECT_EQ(s.residuals, t.residuals);
  EXPECT_EQ(s.jacobians[0], t.jacobians[0]);
}

TEST_F(JacobianMemoTest, JacobianAtTheCostsPointTakesTheCostsResiduals) {
  auto memo = std::make_shared<estimation::JacobianMemo>();
  const auto cost = Cost(Last(), memo);
  const auto plain = Cost(Last(), nullptr);
  const std::vector<double> candidate = Residuals(*cost);
  EXPECT_EQ(candidate, Residuals(*plain));
  // Marked: the Jacobian's evaluation at the same point copies them.
  memo->cost_residuals[0] += 1.0;
  const Evaluation taken = Evaluate(*cost, {true, true, true});
  const Evaluation truth = Evaluate(*plain, {true, true, true});
  EXPECT_EQ(taken.residuals[0], truth.residuals[0] + 1.0);
  for (int b = 0; b < 3; ++b) EXPECT_EQ(taken.jacobians[b], truth.jacobians[b]) << b;
  // Another point, or another arc: integrated again.
  Residuals(*cost);
  memo->cost_residuals[0] += 1.0;
  x_[9] += 0.25;
  EXPECT_EQ(Evaluate(*cost, {true, true, true}).residuals,
            Evaluate(*plain, {true, true, true}).residuals);
  x_[9] -= 0.5;
  Residuals(*cost);
  memo->cost_residuals[0] += 1.0;
  const auto shorter = Cost(Last() / 2, memo);
  const auto shorter_plain = Cost(Last() / 2, nullptr);
  EXPECT_EQ(Evaluate(*shorter, {true, true, true}).residuals,
            Evaluate(*shorter_plain, {true, true, true}).residuals);
}

}  // namespace
}  // namespace aerofit

// The range fit's Jacobian memo (estimation/range/shot_residual.hpp, JacobianMemo): a
// Jacobian asked for again at the same point is the memo's, and anything else (another
// point, another arc) is integrated afresh and equals what a cost function without a
// memo gives; a Jacobian integrated over a longer arc (the next stage's) serves the
// shorter and equals its own to the Jet integration's tolerance; the robust loss
// applied outside the functor is the chain rule of the one inside it.
#include <gtest/gtest.h>

#include <memory>

#include "estimation/range/shot_residual.hpp"
#include "tests/range_shots.hpp"

namespace aerofit {
namespace jacobian_memo_test {

/// Marks every residual slot the memo holds, so that a served copy is told apart.
void MarkResiduals(estimation::JacobianMemo* memo) {
  for (auto& r : memo->residuals)
    if (!r.empty()) r[0] += 1.0;
}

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
                                            std::shared_ptr<estimation::JacobianMemo> memo,
                                            int lookahead = -1, estimation::RobustLoss loss = {}) {
    dynamics::RungeKuttaSettings rk, loose;
    loose.relative_tolerance = 1e-6;
    loose.absolute_tolerance = 1e-9;
    return std::unique_ptr<ceres::CostFunction>(estimation::ShotResidual::Create(
        &shot_, &free_, true, rk, last, false, loss, loose, false, std::move(memo), lookahead));
  }

  /// The cost with the loss inside the functor and one integration, that of the split
  /// cost's residuals (rtol 1e-9), for the residuals and the Jacobian: the reference
  /// of its chain rule. (The Jets at rtol 1e-6 are no reference for the loss: their
  /// own residuals are up to 0.4 sigma off the tight ones over a 30 m arc, which moves
  /// the loss's slope.)
  std::unique_ptr<ceres::CostFunction> OneIntegration(int last, estimation::RobustLoss loss) {
    dynamics::RungeKuttaSettings rk;
    return std::unique_ptr<ceres::CostFunction>(
        estimation::ShotResidual::Create(&shot_, &free_, true, rk, last, false, loss));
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
  memo->residuals[memo->recent][0] += 1.0;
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
  // Asked for blocks 0 and 2 only, the memo holds every block: all fit in one Jet pass.
  Evaluate(*cost, {true, false, true});
  for (std::size_t b = 0; b < 3; ++b) EXPECT_TRUE(memo->Holds(b)) << b;
  const Evaluation all = Evaluate(*cost, {true, true, true});
  const Evaluation truth = Evaluate(*plain, {true, true, true});
  EXPECT_EQ(all.residuals, truth.residuals);
  for (int b = 0; b < 3; ++b) EXPECT_EQ(all.jacobians[b], truth.jacobians[b]) << b;
  // Another point.
  x_[8] += 0.5;
  MarkResiduals(memo.get());
  memo->jacobians[0][0] += 1.0;
  const Evaluation moved = Evaluate(*cost, {true, true, true});
  const Evaluation moved_truth = Evaluate(*plain, {true, true, true});
  EXPECT_EQ(moved.residuals, moved_truth.residuals);
  EXPECT_EQ(moved.jacobians[0], moved_truth.jacobians[0]);
  // Another arc sharing the memo: a longer one is integrated afresh (the memo's rows
  // do not reach it), a shorter one is served by the longer's first rows.
  const auto shorter = Cost(Last() / 2, memo);
  const auto shorter_plain = Cost(Last() / 2, nullptr);
  const Evaluation s = Evaluate(*shorter, {true, true, true});
  const Evaluation t = Evaluate(*shorter_plain, {true, true, true});
  EXPECT_EQ(s.residuals, t.residuals);
  const std::size_t rows = s.residuals.size();
  EXPECT_TRUE(
      std::equal(s.jacobians[0].begin(), s.jacobians[0].end(), moved_truth.jacobians[0].begin()));
  EXPECT_EQ(s.jacobians[0].size(), rows * 13);
  memo->jacobians[0][0] += 1.0;
  const Evaluation again = Evaluate(*cost, {true, true, true});
  EXPECT_EQ(again.jacobians[0][0], moved_truth.jacobians[0][0] + 1.0);
}

TEST_F(JacobianMemoTest, LookaheadJacobianServesTheNextArcAndMatchesItsOwn) {
  auto memo = std::make_shared<estimation::JacobianMemo>();
  const int half = Last() / 2;
  const auto early = Cost(half, memo, Last());
  const auto own = Cost(half, nullptr);
  const Evaluation e = Evaluate(*early, {true, false, true});
  EXPECT_EQ(memo->jacobian_point.last_station, Last());
  // The residuals are the arc's own, bitwise; the Jacobian is integrated over the
  // longer arc, whose steps differ from the shorter's at its end: equal to the Jet
  // integration's tolerance (rtol 1e-6), judged against each column's largest entry.
  const Evaluation o = Evaluate(*own, {true, false, true});
  EXPECT_EQ(e.residuals, o.residuals);
  for (int b : {0, 2}) {
    const int cols = early->parameter_block_sizes()[b];
    for (int k = 0; k < cols; ++k) {
      double scale = 0, worst = 0;
      for (std::size_t i = 0; i < e.residuals.size(); ++i) {
        scale = std::max(scale, std::abs(o.jacobians[b][i * cols + k]));
        worst =
            std::max(worst, std::abs(e.jacobians[b][i * cols + k] - o.jacobians[b][i * cols + k]));
      }
      EXPECT_LE(worst, 1e-5 * scale) << "block " << b << " column " << k;
    }
  }
  // The next stage's cost at the same point (its analysis: every block) is served.
  memo->jacobians[1][0] += 1.0;
  const auto next = Cost(Last(), memo);
  const Evaluation n = Evaluate(*next, {true, true, true});
  const Evaluation n_truth = Evaluate(*Cost(Last(), nullptr), {true, true, true});
  EXPECT_EQ(n.jacobians[1][0], n_truth.jacobians[1][0] + 1.0);
  EXPECT_EQ(n.jacobians[0], n_truth.jacobians[0]);
  EXPECT_EQ(n.residuals, n_truth.residuals);
}

TEST_F(JacobianMemoTest, LossOutsideTheFunctorIsTheChainRuleOfTheLossInside) {
  // Residuals tens of sigmas out (the rate 2 rad/s off, SetUp), past Huber's and
  // Cauchy's knees at 1 sigma.
  const auto raw_cost = Cost(Last(), nullptr);
  const std::vector<double> raw = Residuals(*raw_cost);
  for (estimation::LossKind kind : {estimation::LossKind::kHuber, estimation::LossKind::kCauchy}) {
    estimation::RobustLoss loss;
    loss.kind = kind;
    loss.scale = 1.0;
    const auto split = Cost(Last(), std::make_shared<estimation::JacobianMemo>(), -1, loss);
    const auto inside = OneIntegration(Last(), loss);
    const Evaluation a = Evaluate(*split, {true, true, true});
    const Evaluation b = Evaluate(*inside, {true, true, true});
    // The residuals: the loss of the double integration's (rtol 1e-9) residuals.
    int beyond = 0;
    for (std::size_t i = 0; i < a.residuals.size(); ++i) {
      EXPECT_EQ(a.residuals[i], loss.Apply(raw[i])) << i;
      EXPECT_NEAR(a.residuals[i], b.residuals[i], 1e-9 * (1 + std::abs(b.residuals[i]))) << i;
      beyond += std::abs(raw[i]) > 1.0 ? 1 : 0;
    }
    EXPECT_GT(beyond, 20);
    // The Jacobian: the split cost's Jets at rtol 1e-6 against the reference's at 1e-9,
    // both with the loss's slope at the same tight residuals. Without a loss the two
    // Jacobians differ by up to 1e-4 of a column's largest entry (the Jet integration's
    // own error; shot_residual_jacobian_test): 3e-4 leaves room for the slope's
    // weighting of the rows, and a slope taken anywhere else is off by far more.
    for (int blk = 0; blk < 3; ++blk) {
      const int cols = split->parameter_block_sizes()[blk];
      for (int k = 0; k < cols; ++k) {
        double scale = 0, worst = 0;
        for (std::size_t i = 0; i < a.residuals.size(); ++i) {
          const double x = a.jacobians[blk][i * cols + k], y = b.jacobians[blk][i * cols + k];
          scale = std::max(scale, std::abs(y));
          worst = std::max(worst, std::abs(x - y));
        }
        EXPECT_LE(worst, 3e-4 * scale) << "block " << blk << " column " << k;
      }
    }
  }
}

TEST_F(JacobianMemoTest, JacobianAtTheCostsPointTakesTheCostsResiduals) {
  auto memo = std::make_shared<estimation::JacobianMemo>();
  const auto cost = Cost(Last(), memo);
  const auto plain = Cost(Last(), nullptr);
  const std::vector<double> candidate = Residuals(*cost);
  EXPECT_EQ(candidate, Residuals(*plain));
  // Marked: the Jacobian's evaluation at the same point copies them.
  memo->residuals[memo->recent][0] += 1.0;
  const Evaluation taken = Evaluate(*cost, {true, true, true});
  const Evaluation truth = Evaluate(*plain, {true, true, true});
  EXPECT_EQ(taken.residuals[0], truth.residuals[0] + 1.0);
  for (int b = 0; b < 3; ++b) EXPECT_EQ(taken.jacobians[b], truth.jacobians[b]) << b;
  // A candidate that is not taken leaves the point before it in the memo (the end
  // point's analysis asks for it again).
  const double taken_x9 = x_[9];
  x_[9] += 0.25;
  Residuals(*cost);
  x_[9] = taken_x9;
  EXPECT_EQ(Evaluate(*cost, {true, true, true}).residuals[0], truth.residuals[0] + 1.0);
  // Another point, or another arc: integrated again.
  x_[9] += 0.25;
  MarkResiduals(memo.get());
  x_[9] += 0.25;
  EXPECT_EQ(Evaluate(*cost, {true, true, true}).residuals,
            Evaluate(*plain, {true, true, true}).residuals);
  const auto shorter = Cost(Last() / 2, memo);
  const auto shorter_plain = Cost(Last() / 2, nullptr);
  EXPECT_EQ(Evaluate(*shorter, {true, true, true}).residuals,
            Evaluate(*shorter_plain, {true, true, true}).residuals);
}

}  // namespace jacobian_memo_test
}  // namespace aerofit

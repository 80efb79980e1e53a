// The estimation toolkit shared by the range fit and the reconstruction, against
// linear algebra and sums done independently:
//  - the identifiability analysis (estimation/toolkit/identifiability.hpp): the inverse of
//    J^T J for a full-rank Jacobian, the null space of a Jacobian with two equal
//    columns, a data-only residual selection;
//  - the estimate and correlation rules (estimation/toolkit/parameter_estimates.hpp);
//  - the one residual-statistics type (aerofit/estimation/toolkit/residual_statistics.hpp) and the
//    shot statistics of the fit, the replay and the validation (ShotStatisticsOf).
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "aerofit/estimation/range/range_fit.hpp"
#include "aerofit/estimation/toolkit/residual_statistics.hpp"
#include "estimation/toolkit/identifiability.hpp"
#include "estimation/toolkit/parameter_estimates.hpp"

namespace aerofit::estimation {
namespace estimation_toolkit_test {

/// r = J x - b, three unknowns, rows of J given.
struct LinearResiduals {
  Eigen::MatrixXd j;
  template <typename T>
  bool operator()(const T* const* parameters, T* r) const {
    const T* x = parameters[0];
    for (int i = 0; i < j.rows(); ++i) {
      r[i] = T(-1.0);
      for (int k = 0; k < 3; ++k) r[i] += j(i, k) * x[k];
    }
    return true;
  }
};

ceres::ResidualBlockId AddRows(ceres::Problem* p, const Eigen::MatrixXd& j, double* x) {
  auto* cost = new ceres::DynamicAutoDiffCostFunction<LinearResiduals>(new LinearResiduals{j});
  cost->AddParameterBlock(3);
  cost->SetNumResiduals(static_cast<int>(j.rows()));
  return p->AddResidualBlock(cost, nullptr, x);
}

TEST(Identifiability, FullRankGivesTheInverseOfTheNormalMatrix) {
  Eigen::MatrixXd j(4, 3);
  j << 1.0, 0.5, 0.0,  //
      0.0, 2.0, 1.0,   //
      3.0, 0.0, 0.2,   //
      0.1, 0.1, 40.0;  // columns of very different scale: the analysis scales them
  double x[3] = {0.3, -0.2, 0.1};
  ceres::Problem p;
  AddRows(&p, j, x);
  const Identifiability a = AnalyseJacobian(p, {x}, nullptr, true);
  ASSERT_TRUE(a.ok);
  const Eigen::MatrixXd truth = (j.transpose() * j).inverse();
  for (int c = 0; c < 3; ++c) {
    EXPECT_FALSE(a.null[c]) << c;
    EXPECT_NEAR(a.sigma[c], std::sqrt(truth(c, c)), 1e-12 * std::sqrt(truth(c, c))) << c;
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(a.covariance(c, k), truth(c, k), 1e-12 * std::sqrt(truth(c, c) * truth(k, k)));
  }
}

TEST(Identifiability, EqualColumnsAreNamedAndTheRestKeepsItsSigma) {
  Eigen::MatrixXd j(3, 3);
  j << 1.0, 1.0, 0.0,  // x0 and x1 enter only as their sum
      2.0, 2.0, 0.0,   //
      0.0, 0.0, 4.0;
  double x[3] = {0.0, 0.0, 0.0};
  ceres::Problem p;
  AddRows(&p, j, x);
  const Identifiability a = AnalyseJacobian(p, {x}, nullptr, true);
  ASSERT_TRUE(a.ok);
  EXPECT_TRUE(a.null[0]);
  EXPECT_TRUE(a.null[1]);
  EXPECT_FALSE(a.null[2]);
  EXPECT_TRUE(std::isinf(a.sigma[0]));
  EXPECT_NEAR(a.sigma[2], 0.25, 1e-14);  // 1 / |column 2|
  // The pseudo-inverse: the sum x0 + x1 has variance 1 / |(1, 2)|^2 = 0.2.
  const double var_sum = a.covariance(0, 0) + a.covariance(1, 1) + 2.0 * a.covariance(0, 1);
  EXPECT_NEAR(var_sum, 0.2, 1e-12);
}

TEST(Identifiability, ResidualBlocksSelectTheData) {
  // The data alone cannot see x2; a second block (a regularisation, say) can.
  Eigen::MatrixXd data(3, 3), prior(1, 3);
  data << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0;
  prior << 0.0, 0.0, 1.0;
  double x[3] = {0.0, 0.0, 0.0};
  ceres::Problem p;
  const ceres::ResidualBlockId d = AddRows(&p, data, x);
  AddRows(&p, prior, x);
  const std::vector<ceres::ResidualBlockId> data_only = {d};
  const Identifiability all = AnalyseJacobian(p, {x}, nullptr, false);
  const Identifiability alone = AnalyseJacobian(p, {x}, &data_only, false);
  ASSERT_TRUE(all.ok && alone.ok);
  EXPECT_FALSE(all.null[2]);
  EXPECT_TRUE(alone.null[2]);
  EXPECT_FALSE(alone.null[0]);
}

// The reconstruction's one evaluation for both analyses (the data blocks' rows first)
// against the two separate evaluations.
TEST(Identifiability, BothAnalysesFromOneJacobianAreTheSeparateOnes) {
  Eigen::MatrixXd data(3, 3), prior(1, 3);
  data << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0;
  prior << 0.0, 0.0, 2.0;
  double x[3] = {0.0, 0.0, 0.0};
  ceres::Problem p;
  AddRows(&p, prior, x);  // added first: the data must still be the leading rows
  const ceres::ResidualBlockId d = AddRows(&p, data, x);
  const std::vector<ceres::ResidualBlockId> data_only = {d};
  const Identifiability all = AnalyseJacobian(p, {x}, nullptr, true);
  const Identifiability alone = AnalyseJacobian(p, {x}, &data_only, false);
  const WithAndWithoutSmoothing both = AnalyseJacobianWithAndWithoutSmoothing(p, {x}, data_only, 2);
  ASSERT_TRUE(both.with_smoothing.ok && both.data_alone.ok);
  EXPECT_EQ(both.with_smoothing.null, all.null);
  EXPECT_EQ(both.data_alone.null, alone.null);
  EXPECT_TRUE(both.data_alone.null[2]);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(both.with_smoothing.sigma[c], all.sigma[c], 1e-12 * all.sigma[c]) << c;
    for (int r = 0; r < 3; ++r)
      EXPECT_NEAR(both.with_smoothing.covariance(r, c), all.covariance(r, c), 1e-12) << r << c;
  }
}

TEST(Identifiability, NonFiniteJacobianIsNotAnalysed) {
  Eigen::MatrixXd j(1, 3);
  j << 1.0, std::nan(""), 0.0;
  double x[3] = {0.0, 0.0, 0.0};
  ceres::Problem p;
  AddRows(&p, j, x);
  EXPECT_FALSE(AnalyseJacobian(p, {x}, nullptr, false).ok);
}

TEST(ParameterEstimates, SigmaOnlyWhereDeterminedAtAUsableCovariance) {
  const ParameterEstimate ok = MakeParameterEstimate("C_mq", -20.0, 2.0, true, true);
  EXPECT_EQ(ok.sigma, 2.0);
  EXPECT_FALSE(ok.poorly_determined);
  // Weak, but kept with its number (issue 11): flagged only.
  const ParameterEstimate weak = MakeParameterEstimate("C_lp", -0.009, 0.009, true, true);
  EXPECT_EQ(weak.value, -0.009);
  EXPECT_EQ(weak.sigma, 0.009);
  EXPECT_TRUE(weak.poorly_determined);
  EXPECT_TRUE(std::isnan(MakeParameterEstimate("a", 1.0, 0.1, false, true).sigma));
  EXPECT_TRUE(std::isnan(MakeParameterEstimate("a", 1.0, 0.1, true, false).sigma));
  EXPECT_FALSE(MakeParameterEstimate("a", 1.0, 0.9, true, false).poorly_determined);
}

TEST(ParameterEstimates, CorrelationOnlyBetweenDeterminedParameters) {
  Eigen::MatrixXd c(3, 3);
  c << 4.0, -2.0, 1.0,  //
      -2.0, 9.0, 0.0,   //
      1.0, 0.0, 1.0;
  const Eigen::MatrixXd r = CorrelationOf(c, {true, true, false});
  EXPECT_EQ(r(0, 0), 1.0);
  EXPECT_NEAR(r(0, 1), -2.0 / 6.0, 1e-15);
  EXPECT_NEAR(r(1, 0), -2.0 / 6.0, 1e-15);
  EXPECT_TRUE(std::isnan(r(0, 2)));
  EXPECT_TRUE(std::isnan(r(2, 1)));
  EXPECT_EQ(r(2, 2), 1.0);
  // No covariance (zeros): no correlation at all.
  const Eigen::MatrixXd none = CorrelationOf(Eigen::MatrixXd::Zero(2, 2), {true, true});
  EXPECT_TRUE(std::isnan(none(0, 1)));
  EXPECT_EQ(none(1, 1), 1.0);
}

TEST(ResidualStatistics, RmsMaxAndWorstSample) {
  ResidualStatistics s;
  // residual, sigma: the largest |residual| (-3) is not the largest |residual/sigma|.
  s.Add(1.0, 1.0 / 0.5, 0.1, 10, 1);
  s.Add(-3.0, -3.0 / 10.0, 0.2, 11, 2);
  s.Add(2.0, 2.0 / 0.5, 0.3, 12, 3);
  s.Add(-2.0, -2.0 / 0.5, 0.4, 13, 4);  // equal |z| to the third: the first is kept
  s.Finish();
  EXPECT_EQ(s.count, 4);
  EXPECT_NEAR(s.rms, std::sqrt((1.0 + 9.0 + 4.0 + 4.0) / 4.0), 1e-15);
  EXPECT_NEAR(s.rms_normalized, std::sqrt((4.0 + 0.09 + 16.0 + 16.0) / 4.0), 1e-15);
  EXPECT_EQ(s.max_abs, 3.0);
  EXPECT_EQ(s.max_abs_normalized, 4.0);
  EXPECT_EQ(s.worst_station, 3);
  EXPECT_EQ(s.worst_line, 12);
  EXPECT_EQ(s.worst_t_s, 0.3);
}

TEST(ResidualStatistics, NothingAddedIsZero) {
  ResidualStatistics s;
  s.Finish();
  EXPECT_EQ(s.count, 0);
  EXPECT_EQ(s.rms, 0.0);
  EXPECT_EQ(s.rms_normalized, 0.0);
}

TEST(ResidualStatistics, ShotStatisticsCountOnlyTheShotsPresentValues) {
  std::vector<ResidualRow> rows;
  // shot a: station 1 measures x only, station 2 nothing; shot b: station 1 x.
  rows.push_back({"a", 1, 5, kRangeX, 0.0, 1.0, 0.9, 0.1, 0.01, true});
  rows.push_back({"a", 1, 5, kRangeY, 0.0, 0.0, 0.0, 0.0, 0.01, false});
  rows.push_back({"a", 2, 6, kRangeX, 0.1, 0.0, 0.0, 0.0, 0.01, false});
  rows.push_back({"a", 3, 7, kRangeX, 0.2, 1.0, 1.3, -0.3, 0.01, true});
  rows.push_back({"b", 1, 5, kRangeX, 0.0, 1.0, 0.0, 1.0, 0.01, true});
  const ShotStatistics st = ShotStatisticsOf("a", rows);
  EXPECT_EQ(st.id, "a");
  EXPECT_EQ(st.stations_used, 2);  // stations 1 and 3
  EXPECT_EQ(st.channels[kRangeX].count, 2);
  EXPECT_EQ(st.channels[kRangeY].count, 0);
  EXPECT_NEAR(st.channels[kRangeX].rms, std::sqrt((0.01 + 0.09) / 2.0), 1e-15);
  EXPECT_NEAR(st.channels[kRangeX].max_abs_normalized, 30.0, 1e-12);
  EXPECT_EQ(st.channels[kRangeX].worst_station, 3);
}

}  // namespace estimation_toolkit_test
}  // namespace aerofit::estimation

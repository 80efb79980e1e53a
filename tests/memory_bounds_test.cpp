// Issue 14, "bounded resources": the pieces that keep a fit's memory linear in its
// stations and its start sound when stations are dense.
//  - ScaledNormalFromCrs against the dense (J S)^T (J S) of the same matrix (Eigen,
//    a separate path): the analysis no longer holds a dense Jacobian.
//  - InitialStateFromData on 100,000 stations 2 mm apart: with the first three
//    stations 4 us apart the velocity would be noise / spacing (hundreds of m/s
//    off); with stations at least 1/200 of the record apart it is the quadratic's
//    (truth within 5 sigma of its own noise).
//  - The memory estimate: linear in the stations, and naming what it is made of.
#include <ceres/crs_matrix.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "estimation/range/initial_state.hpp"
#include "estimation/toolkit/memory_estimate.hpp"
#include "estimation/toolkit/normal_matrix.hpp"

namespace aerofit::estimation {
namespace memory_bounds_test {

TEST(NormalMatrix, EqualsTheDenseScaledGramMatrix) {
  // A block-sparse 40 x 9 matrix: rows see columns 0-2 or 3-5, all see 6-7, none 8.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(40, 9);
  for (int r = 0; r < 40; ++r) {
    const int first = r < 20 ? 0 : 3;
    for (int c = first; c < first + 3; ++c) dense(r, c) = n01(rng) * std::pow(10.0, c - 4);
    dense(r, 6) = n01(rng) * 1e3;
    dense(r, 7) = n01(rng) * 1e-6;
  }
  ceres::CRSMatrix crs;
  crs.num_rows = 40;
  crs.num_cols = 9;
  crs.rows.push_back(0);
  for (int r = 0; r < 40; ++r) {
    for (int c = 0; c < 9; ++c)
      if (dense(r, c) != 0.0) {
        crs.cols.push_back(c);
        crs.values.push_back(dense(r, c));
      }
    crs.rows.push_back(static_cast<int>(crs.values.size()));
  }
  ScaledNormalMatrix sn;
  ASSERT_TRUE(ScaledNormalFromCrs(crs, &sn));
  for (int c = 0; c < 8; ++c)
    EXPECT_NEAR(sn.scale[c], 1.0 / dense.col(c).norm(), 1e-14 * sn.scale[c]);
  EXPECT_EQ(sn.scale[8], 0.0);  // no row depends on it
  Eigen::VectorXd s = sn.scale;
  const Eigen::MatrixXd js = dense * s.asDiagonal();
  const Eigen::MatrixXd expected = js.transpose() * js;
  // Entries of a unit-diagonal Gram matrix, summed in another order: round-off.
  EXPECT_LT((sn.normal - expected).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_TRUE(sn.normal.isApprox(sn.normal.transpose(), 0.0));

  crs.values[5] = std::nan("");
  EXPECT_FALSE(ScaledNormalFromCrs(crs, &sn));
}

ShotMeasurements DenseStraightShot(int stations, double sigma_position_m, std::uint64_t seed) {
  // 1,000 m/s down-range, level, no rotation, over 200 m: x = v t.
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_position_m);
  ShotMeasurements shot;
  shot.id = "dense";
  for (int k = 0; k < stations; ++k) {
    StationMeasurement m;
    m.station = k;
    m.line = k + 2;
    m.t_s = 0.2 * k / (stations - 1);
    m.value = {1000.0 * m.t_s + noise(rng), noise(rng), -3.0 + noise(rng), 0.0, 0.0, 0.0};
    m.present = {true, true, true, true, true, true};
    m.sigma = {sigma_position_m, sigma_position_m, sigma_position_m, 1e-3, 1e-3, 1e-3};
    shot.stations.push_back(m);
  }
  return shot;
}

TEST(InitialStateFromData, DenseStationsGiveTheVelocityNotTheNoise) {
  const double sigma = 0.0005;
  const ShotMeasurements shot = DenseStraightShot(100000, sigma, 11);
  const auto x0 = InitialStateFromData(shot, 3);
  // Three stations 1 ms apart (1/200 of 0.2 s): the quadratic's slope at the first
  // has a sigma of sigma * 2.55 / 1 ms (1.3 m/s for 0.5 mm); 5 sigma.
  const double slope_sigma = sigma * std::sqrt(6.5) / 1e-3;  // (-3 y0 + 4 y1 - y2) / 2h
  EXPECT_NEAR(x0[3], 1000.0, 5 * slope_sigma);
  EXPECT_NEAR(x0[4], 0.0, 5 * slope_sigma);
  EXPECT_NEAR(x0[5], 0.0, 5 * slope_sigma);
}

TEST(InitialStateFromData, SparseStationsAreTakenAsBefore) {
  // 101 stations (the default range's 2 m spacing) are all further apart than 1/200
  // of the record: the first three are taken, noise-free data give the truth.
  const ShotMeasurements shot = DenseStraightShot(101, 0.0, 1);
  const auto x0 = InitialStateFromData(shot, 3);
  EXPECT_NEAR(x0[0], 0.0, 1e-9);
  EXPECT_NEAR(x0[3], 1000.0, 1e-6);
}

TEST(MemoryEstimate, GrowsLinearlyWithTheStationsAndSaysWhy) {
  FitOptions o;
  o.threads = 1;
  std::vector<FreeCoefficient> free(1);
  free[0].terms = {0, 1, 2};
  auto estimate = [&](int stations) {
    return EstimateRangeFitMemory({DenseStraightShot(stations, 0.0, 1)}, free, o);
  };
  const MemoryEstimate a = estimate(10000), b = estimate(20000), c = estimate(40000);
  EXPECT_EQ(a.residuals, 60000);
  EXPECT_EQ(a.columns, 12 + 3);
  // Equal increments for equal steps: no term grows faster than the stations.
  EXPECT_EQ(c.bytes - b.bytes, 2 * (b.bytes - a.bytes));
  EXPECT_NE(a.Describe().find("60,000 residuals x 15 parameters (dense Jacobian)"),
            std::string::npos)
      << a.Describe();
  SetMemoryLimit(a.bytes);
  EXPECT_EQ(MemoryRefusal(a, "fit"), "");
  const std::string refusal = MemoryRefusal(b, "fit");
  EXPECT_NE(refusal.find("the fit needs about"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("--max-memory-bytes"), std::string::npos) << refusal;
  SetMemoryLimit(0);  // back to the default
  EXPECT_TRUE(MemoryLimitIsDefault());
}

}  // namespace memory_bounds_test
}  // namespace aerofit::estimation

// The exact Jacobian of a shot's residuals (autodiff through the DOP853 integration)
// against central finite differences of the same residual function, and the fit's
// split-tolerance cost (residuals at the residual tolerance, the Jacobian from a
// Jet integration at a looser one) against both.
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include "estimation/range/shot_residual.hpp"
#include "tests/range_shots.hpp"

namespace aerofit {
namespace shot_residual_jacobian_test {

TEST(ShotResidualJacobian, AutodiffEqualsCentralDifferences) {
  const auto truth = testing::CapsuleModel();
  std::mt19937 rng(7);
  testing::ShotSpec spec;
  spec.range_m = 40.0;
  const auto shot = testing::MakeShot("1", truth, spec, {0.5e-3, 0.1 * M_PI / 180, true}, &rng);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<estimation::FreeCoefficient> free = {
      {estimation::CurveId::kCm0T, {1, 3}, {-0.42, 0.45}, {-inf, -inf}, {inf, inf}},
      {estimation::CurveId::kCmqPlusAlphaDot, {0, 2}, {0.28, -24.0}, {-inf, -inf}, {inf, inf}}};
  // A state off the truth so the residuals are not small.
  auto x0 = testing::LevelLaunch(spec);
  x0[7] += 3.0;
  x0[4] += 2.0;
  dynamics::RungeKuttaSettings rk;
  rk.relative_tolerance = 1e-12;  // FD of an adaptive integration needs a tight tolerance
  rk.absolute_tolerance = 1e-14;
  const int last = static_cast<int>(shot.stations.size()) - 1;
  std::unique_ptr<ceres::CostFunction> ad(
      estimation::ShotResidual::Create(&shot, &free, true, rk, last, false));
  std::unique_ptr<ceres::CostFunction> fd(
      estimation::ShotResidual::Create(&shot, &free, true, rk, last, true));
  std::vector<double> a0(free[0].initial), a1(free[1].initial);
  const double* params[3] = {x0.data(), a0.data(), a1.data()};
  const int n = ad->num_residuals();
  std::vector<double> r_ad(n), r_fd(n);
  std::vector<double> j_ad[3] = {std::vector<double>(n * 13), std::vector<double>(n * 2),
                                 std::vector<double>(n * 2)};
  std::vector<double> j_fd[3] = {j_ad[0], j_ad[1], j_ad[2]};
  double* jac_ad[3] = {j_ad[0].data(), j_ad[1].data(), j_ad[2].data()};
  double* jac_fd[3] = {j_fd[0].data(), j_fd[1].data(), j_fd[2].data()};
  ASSERT_TRUE(ad->Evaluate(params, r_ad.data(), jac_ad));
  ASSERT_TRUE(fd->Evaluate(params, r_fd.data(), jac_fd));
  // Same residuals from the Jet and the double path (same arithmetic up to
  // round-off, which the adaptive step sequence can amplify slightly).
  for (int i = 0; i < n; ++i) EXPECT_NEAR(r_ad[i], r_fd[i], 1e-9 * (1 + std::abs(r_ad[i])));
  // Ceres' central differences use a step h = 1e-6 max(|p|, 1): truncation error
  // ~h^2, negligible. But each residual carries the adaptive integration's error,
  // rtol |x| / sigma ~ 1e-12 * 40 m / 5e-4 m ~ 1e-7, which changes with the step
  // sequence of each perturbed run, so the difference quotient has noise ~1e-7 / h,
  // up to 0.1 for h = 1e-6. Allowed: 1e-5 of the column's scale plus that 0.1.
  // The Euler parameters live on a manifold: only their tangent directions matter
  // (a change of |eps| is renormalised away, eqs 37-39, and differences of it are
  // not meaningful). Project the attitude columns on the tangent space first.
  double plus_jac[4 * 3];
  ceres::EigenQuaternionManifold().PlusJacobian(x0.data() + 9, plus_jac);
  for (auto* j : {&j_ad[0], &j_fd[0]}) {
    std::vector<double> projected(n * 13);
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < 9; ++c) projected[i * 13 + c] = (*j)[i * 13 + c];
      for (int t = 0; t < 3; ++t) {
        double acc = 0;
        for (int k = 0; k < 4; ++k) acc += (*j)[i * 13 + 9 + k] * plus_jac[k * 3 + t];
        projected[i * 13 + 9 + t] = acc;
      }
      projected[i * 13 + 12] = 0.0;
    }
    *j = projected;
  }
  const int sizes[3] = {13, 2, 2};
  for (int b = 0; b < 3; ++b)
    for (int c = 0; c < sizes[b]; ++c) {
      double scale = 0;
      for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(j_ad[b][i * sizes[b] + c]));
      if (b == 0 && c == 12) continue;  // the fourth (radial) attitude direction
      ASSERT_GT(scale, 0.0) << "block " << b << " column " << c << " has no effect";
      for (int i = 0; i < n; ++i)
        EXPECT_NEAR(j_ad[b][i * sizes[b] + c], j_fd[b][i * sizes[b] + c], 1e-5 * scale + 0.1)
            << "block " << b << " column " << c << " residual " << i;
    }
}

// ShotCostFunction: the residuals are those of the double integration at the tight
// tolerance, bit for bit (the Jet run's values are overwritten), and the Jacobian,
// from a Jet integration at rtol 1e-6, equals the tight autodiff Jacobian to 1e-3
// of each column's scale. Why 1e-3: DOP853 at rtol 1e-6 gives a global error of
// 2.6e-5 of the state's scale over 26 pitch cycles (bench/shot_bench); the
// derivative of the discrete solution has errors of the same relative order; 40x
// margin for the derivative's larger relative swings.
TEST(ShotResidualJacobian, SplitToleranceKeepsTightResidualsAndCloseJacobian) {
  const auto truth = testing::CapsuleModel();
  std::mt19937 rng(11);
  testing::ShotSpec spec;
  spec.range_m = 60.0;
  const auto shot = testing::MakeShot("1", truth, spec, {0.5e-3, 0.1 * M_PI / 180, true}, &rng);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<estimation::FreeCoefficient> free = {
      {estimation::CurveId::kCAT, {0}, {1.3}, {-inf}, {inf}},
      {estimation::CurveId::kCmqPlusAlphaDot, {0, 2}, {0.28, -24.0}, {-inf, -inf}, {inf, inf}}};
  auto x0 = testing::LevelLaunch(spec);
  x0[8] += 2.0;
  dynamics::RungeKuttaSettings tight, loose;
  tight.relative_tolerance = 1e-11;
  tight.absolute_tolerance = 1e-14;
  loose.relative_tolerance = 1e-6;
  loose.absolute_tolerance = 1e-9;
  const int last = static_cast<int>(shot.stations.size()) - 1;
  using estimation::ShotResidual;
  std::unique_ptr<ceres::CostFunction> exact(
      ShotResidual::Create(&shot, &free, true, tight, last, false));
  std::unique_ptr<ceres::CostFunction> split(
      ShotResidual::Create(&shot, &free, true, tight, last, false, {}, loose));
  std::unique_ptr<ceres::CostFunction> coarse(
      ShotResidual::Create(&shot, &free, true, loose, last, false));
  ASSERT_NE(dynamic_cast<estimation::ShotCostFunction*>(split.get()), nullptr);
  std::vector<double> a0(free[0].initial), a1(free[1].initial);
  const double* params[3] = {x0.data(), a0.data(), a1.data()};
  const int n = exact->num_residuals();
  const int sizes[3] = {13, 1, 2};
  auto evaluate = [&](ceres::CostFunction* cost, std::vector<double>* r,
                      std::vector<double>(*j)[3]) {
    r->assign(n, 0.0);
    double* jac[3];
    for (int b = 0; b < 3; ++b) {
      (*j)[b].assign(n * sizes[b], 0.0);
      jac[b] = (*j)[b].data();
    }
    return cost->Evaluate(params, r->data(), jac);
  };
  std::vector<double> r_exact, r_split, r_coarse, r_plain(n);
  std::vector<double> j_exact[3], j_split[3], j_coarse[3];
  ASSERT_TRUE(evaluate(exact.get(), &r_exact, &j_exact));
  ASSERT_TRUE(evaluate(split.get(), &r_split, &j_split));
  ASSERT_TRUE(evaluate(coarse.get(), &r_coarse, &j_coarse));
  // Residuals: the split cost's are the double functor's at the tight tolerance.
  ShotResidual functor{&shot, &free, true, tight, last, {}, ShotResidual::NoSettings()};
  ASSERT_TRUE(functor(params, r_plain.data()));
  double coarse_gap = 0;
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(r_split[i], r_plain[i]) << "residual " << i;
    coarse_gap = std::max(coarse_gap, std::abs(r_coarse[i] - r_plain[i]));
  }
  // ...and they are not the coarse integration's (which differ by far more than
  // round-off), so the comparison above can fail.
  EXPECT_GT(coarse_gap, 1e-6);
  // Jacobian: the coarse Jet integration's, close to the tight one's.
  for (int b = 0; b < 3; ++b)
    for (int c = 0; c < sizes[b]; ++c) {
      double scale = 0;
      for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(j_exact[b][i * sizes[b] + c]));
      for (int i = 0; i < n; ++i) {
        const int k = i * sizes[b] + c;
        EXPECT_EQ(j_split[b][k], j_coarse[b][k]);
        EXPECT_NEAR(j_split[b][k], j_exact[b][k], 1e-3 * scale + 1e-12)
            << "block " << b << " column " << c << " residual " << i;
      }
    }
}

}  // namespace shot_residual_jacobian_test
}  // namespace aerofit

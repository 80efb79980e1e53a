// A group's tables beyond its fit (aerofit/jobs/summaries/group_table.hpp). Table VII's CD0 and
// CDSQ (FitDragAcrossShots):
//  - shots on an exact line C_D = C_D0 + C_D_delta2 delta^2 + C_DM (M - M_mean) give
//    its three numbers back (the truth), and their sigmas are the weighted normal
//    equations' (checked against Eigen's QR of the weighted design, another path);
//  - scatter beyond the sigmas widens them by the root of the reduced chi-square;
//  - two shots (which cannot tell the yaw's drag from the Mach's), one shot, or yaws
//    that are all alike give no number, and say why.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "aerofit/jobs/summaries/group_table.hpp"

namespace aerofit::jobs {
namespace group_drag_test {

struct Shot {
  double yaw2, mach, cd, sigma;
};

estimation::FitResult WithShots(const std::vector<Shot>& shots) {
  estimation::FitResult r;
  for (const Shot& s : shots) {
    estimation::LinearReduction lin;
    lin.ok = true;
    lin.mean_squared_yaw_rad2 = s.yaw2;
    lin.mid_mach = s.mach;
    lin.c_drag.value = s.cd;
    lin.c_drag.sigma = s.sigma;
    r.linear_theory.push_back(lin);
  }
  return r;
}

constexpr double kCd0 = 0.585, kCdsq = 21.0, kCdm = -0.29;

std::vector<Shot> OnTheLine(const std::vector<std::array<double, 3>>& yaw_mach_sigma) {
  double mean = 0;
  for (const auto& s : yaw_mach_sigma) mean += s[1] / yaw_mach_sigma.size();
  std::vector<Shot> out;
  for (const auto& s : yaw_mach_sigma)
    out.push_back({s[0], s[1], kCd0 + kCdsq * s[0] + kCdm * (s[1] - mean), s[2]});
  return out;
}

TEST(GroupDrag, GivesBackTheLineItsShotsLieOn) {
  const auto shots = OnTheLine(
      {{1.5e-4, 1.80, 0.002}, {2.7e-4, 1.85, 0.003}, {9.0e-4, 1.83, 0.002}, {2.2e-3, 1.79, 0.004}});
  const DragAcrossShots d = FitDragAcrossShots(WithShots(shots));
  EXPECT_EQ(d.shots, 4);
  EXPECT_NEAR(d.c_d0.value, kCd0, 1e-12);
  EXPECT_NEAR(d.c_d_delta2.value, kCdsq, 1e-8);
  EXPECT_NEAR(d.c_d_mach.value, kCdm, 1e-9);
  EXPECT_NEAR(d.chi_square, 0.0, 1e-16);
  // The sigmas: (A^T A)^-1 of the weighted design, by Eigen's QR (R^-1 R^-T).
  Eigen::MatrixXd a(4, 3);
  for (int i = 0; i < 4; ++i) {
    const double w = 1.0 / shots[i].sigma;
    a.row(i) << w, shots[i].yaw2 * w, (shots[i].mach - d.mach_reference) * w;
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  const Eigen::MatrixXd r = qr.matrixQR().topRows(3).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd r_inv = r.inverse();
  const Eigen::MatrixXd cov = r_inv * r_inv.transpose();
  EXPECT_NEAR(d.c_d0.sigma, std::sqrt(cov(0, 0)), 1e-12);
  EXPECT_NEAR(d.c_d_delta2.sigma / std::sqrt(cov(1, 1)), 1.0, 1e-9);
  EXPECT_NEAR(d.c_d_mach.sigma / std::sqrt(cov(2, 2)), 1.0, 1e-9);
}

TEST(GroupDrag, ScatterBeyondTheSigmasWidensThem) {
  auto shots = OnTheLine(
      {{1.5e-4, 1.80, 0.002}, {2.7e-4, 1.85, 0.002}, {9.0e-4, 1.83, 0.002}, {2.2e-3, 1.79, 0.002}});
  const DragAcrossShots clean = FitDragAcrossShots(WithShots(shots));
  shots[1].cd += 0.02;  // 10 sigma off the line
  const DragAcrossShots off = FitDragAcrossShots(WithShots(shots));
  ASSERT_GT(off.chi_square, 1.0);
  EXPECT_NEAR(off.c_d0.sigma / clean.c_d0.sigma, std::sqrt(off.chi_square / 1.0), 1e-9);
}

TEST(GroupDrag, TwoShotsOneShotAndAlikeYaws) {
  const DragAcrossShots two = FitDragAcrossShots(WithShots(
      {{1e-4, 1.8, kCd0 + kCdsq * 1e-4, 0.002}, {9e-4, 1.9, kCd0 + kCdsq * 9e-4, 0.002}}));
  EXPECT_TRUE(std::isnan(two.c_d0.value));
  EXPECT_NE(two.note.find("two shots cannot tell"), std::string::npos);
  const DragAcrossShots one = FitDragAcrossShots(WithShots({{1e-4, 1.8, 0.86, 0.002}}));
  EXPECT_TRUE(std::isnan(one.c_d0.value));
  EXPECT_NE(one.note.find("fewer than two shots"), std::string::npos);
  const DragAcrossShots alike = FitDragAcrossShots(
      WithShots({{4e-4, 1.80, 0.86, 0.002}, {4e-4, 1.85, 0.87, 0.002}, {4e-4, 1.83, 0.85, 0.002}}));
  EXPECT_TRUE(std::isnan(alike.c_d_delta2.value));
  EXPECT_NE(alike.note.find("too alike"), std::string::npos);
  // A held drag is no measurement (linear theory wrote no number for it).
  estimation::FitResult held =
      WithShots({{1e-4, 1.8, 0.86, 0.002}, {9e-4, 1.8, 0.88, 0.002}, {5e-4, 1.9, 0.85, 0.002}});
  held.linear_theory[1].c_drag.held = true;
  EXPECT_EQ(FitDragAcrossShots(held).shots, 2);
}

// McCoy's stability factors of a group (StabilityOfGroup) against his formulas written
// out here in his own terms (Modern Exterior Ballistics, eqs 10.71-10.76: rates per
// p D/V, so a D/(2V) database's C_mq and C_npa are halved): a .50 calibre-like shell
// at 14,000 rad/s and 850 m/s, C_M_alpha +2.8 per rad (statically unstable): S_g 1.8.
// With C_m_alpha the one free term, S_g's sigma is |S_g| sigma / |C_M_alpha| (S_g goes
// as 1 / C_M_alpha), and a term held by the fit adds none.
TEST(GroupStability, IsMcCoysWithTheFitsSigma) {
  constexpr double kIx = 7.2e-7, kIy = 6.7e-6, kMass = 0.0432, kD = 0.01295;
  constexpr double kCma = 2.8, kCna = 2.9, kCd = 0.30, kCmq = -12.0, kCnpa = 0.1;  // D/(2V)
  constexpr double kRho = 1.2, kSpin = 14000.0, kSpeed = 850.0;
  estimation::FitResult r;
  auto& db = r.database;
  db.reference_length_m = kD;
  db.reference_area_m2 = M_PI * kD * kD / 4;
  db.rate_nondim = dynamics::RateNondim::kHalfLengthOverSpeed;
  db.c_m0_t = dynamics::Curve<double>::Polynomial(dynamics::CurveArgument::kAlphaTotal, {0, kCma});
  db.c_n_t = dynamics::Curve<double>::Polynomial(dynamics::CurveArgument::kAlphaTotal, {0, kCna});
  db.c_a_t = dynamics::Curve<double>::Constant(kCd);
  db.c_m_q_plus_alpha_dot = dynamics::Curve<double>::Constant(kCmq);
  db.c_n_p_alpha = dynamics::Curve<double>::Constant(kCnpa);
  for (int i = 0; i < 2; ++i) {
    estimation::LinearReduction lin;
    lin.ok = true;
    lin.mid_spin_rad_s.value = kSpin;
    lin.mid_speed_m_s = kSpeed;
    lin.density_kg_m3 = kRho;
    r.linear_theory.push_back(lin);
  }
  estimation::ParameterEstimate cma;
  cma.name = "C_m0_T[1]";
  cma.value = kCma;
  cma.sigma = 0.05;
  cma.determined = true;
  r.aero = {cma};
  r.aero_correlation = Eigen::MatrixXd::Identity(1, 1);
  dynamics::VehicleModel<double> v;
  dynamics::MassProperties mp;
  mp.mass_kg = kMass;
  mp.ixx_kg_m2 = kIx;
  mp.iyy_kg_m2 = mp.izz_kg_m2 = kIy;
  v.body = dynamics::RigidBody(mp);
  const GroupStability g = StabilityOfGroup(r, v, 2.0);

  const double area = M_PI * kD * kD / 4;
  const double s_g =
      kIx * kIx * kSpin * kSpin / (2 * kRho * kIy * area * kD * kSpeed * kSpeed * kCma);
  const double c_l_a = kCna - kCd, c_mq = kCmq / 2, c_mpa = kCnpa / 2;  // to per p D/V
  const double s_d =
      2 * (c_l_a + kMass * kD * kD / kIx * c_mpa) / (c_l_a - kCd - kMass * kD * kD / kIy * c_mq);
  EXPECT_NEAR(g.s_g.value / s_g, 1.0, 1e-9);
  EXPECT_GT(g.s_g.value, 1.0);  // gyroscopically stable, as a .50 M33 round is
  EXPECT_NEAR(g.s_d.value / s_d, 1.0, 1e-9);
  EXPECT_NEAR(g.margin.value, s_d * (2 - s_d) - 1 / s_g, 1e-9);
  EXPECT_NEAR(g.s_g.sigma / (s_g * 0.05 / kCma), 1.0, 1e-5);
  EXPECT_NEAR(g.spin_per_m, kSpin / kSpeed, 1e-12);
  // No spin known: no factors.
  for (auto& lin : r.linear_theory) lin.mid_spin_rad_s.value = NAN;
  EXPECT_TRUE(std::isnan(StabilityOfGroup(r, v, 2.0).s_g.value));
}

}  // namespace group_drag_test
}  // namespace aerofit::jobs

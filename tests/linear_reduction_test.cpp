// The linear-theory reduction of a shot (estimation/linear_reduction) on range data
// flown by the 6-DOF model (Verner 9(8) at rtol 1e-11, a separate path from the
// reduction's closed forms): the coefficients it recovers against the truth the
// data were flown with. Small yaw, so that linear theory holds; the truth's curves
// are linear in alpha_T.
#include "aerofit/estimation/linear/linear_reduction.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "tests/spin_models.hpp"

namespace aerofit {
namespace linear_reduction_test {

using estimation::LinearReduction;
using estimation::ShotMeasurements;

constexpr double kDeg = M_PI / 180.0;

struct RangeSpec {
  double speed_m_s, spin_rad_s, yaw_deg, spacing_m, range_m;
  double position_sigma_m = 0.0, angle_sigma_rad = 0.0;
  bool roll_measured = true;
};

// The stations of one flight with Gaussian noise of the given sigmas (nominal sigmas
// 0.5 mm and 0.1 deg where noise-free).
ShotMeasurements FlyRange(const dynamics::VehicleModel<double>& truth, const RangeSpec& r,
                          unsigned seed, dynamics::QuaternionState<double>* first = nullptr) {
  const auto traj = testing::FlyStations(
      truth, testing::YawedLaunch(r.speed_m_s, r.spin_rad_s, r.yaw_deg), r.spacing_m, r.range_m);
  EXPECT_TRUE(traj.ok()) << traj.termination;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01;
  ShotMeasurements shot;
  shot.id = "s" + std::to_string(seed);
  shot.model = truth;
  int k = 0;
  for (const auto& smp : traj.samples) {
    if (smp.kind != dynamics::SampleKind::kStation) continue;
    if (k == 0 && first) *first = smp.x;
    estimation::StationMeasurement m;
    m.station = k++;
    m.t_s = smp.t_s;
    const auto e =
        dynamics::EulerFromBodyToPlanet<double>(dynamics::BodyToPlanet<double, 13>(smp.x));
    const double v[6] = {smp.x[0], smp.x[1], smp.x[2], e.phi_rad, e.theta_rad, e.psi_rad};
    for (int c = 0; c < 6; ++c) {
      const double sigma = c < 3 ? r.position_sigma_m : r.angle_sigma_rad;
      m.sigma[c] = sigma > 0 ? sigma : (c < 3 ? 5e-4 : 0.1 * kDeg);
      m.value[c] = v[c] + (sigma > 0 ? sigma * n01(rng) : 0.0);
      m.present[c] = c != estimation::kRangePhi || r.roll_measured;
    }
    shot.stations.push_back(m);
  }
  return shot;
}

void Print(const LinearReduction& r) {
  auto p = [](const char* name, const estimation::Estimate& e) {
    std::printf("  %-16s %14.6g +- %-10.3g %s\n", name, e.value, e.sigma, e.note.c_str());
  };
  std::printf("[%s] %s; arms fast %.4g %+.5g, slow %.4g %+.5g (1/m, rad/m); rms %.3g deg\n",
              r.shot.c_str(), r.epicyclic ? "epicyclic" : "no epicyclic motion",
              r.tricyclic.fast.damping_per_m, r.tricyclic.fast.turning_rate_rad_per_m,
              r.tricyclic.slow.damping_per_m, r.tricyclic.slow.turning_rate_rad_per_m,
              r.tricyclic.rms_rad / kDeg);
  p("C_D", r.c_drag);
  p("C_N_alpha", r.c_n_alpha);
  p("C_m_alpha", r.c_m_alpha);
  p("C_mq+C_madot", r.c_mq_alpha_dot);
  p("C_n_p_alpha", r.c_n_p_alpha);
  p("C_lp", r.c_lp);
  p("spin p", r.spin_rad_s);
  p("S_g", r.gyroscopic_stability);
  for (const auto& n : r.notes) std::printf("  note: %s\n", n.c_str());
}

// The linear-theory initial state against the flown one at the first station:
// velocity and rates relative to their scale, attitude in rad.
void ExpectInitialStateNear(const LinearReduction& r, const dynamics::QuaternionState<double>& x,
                            double tolerance) {
  ASSERT_TRUE(r.has_initial_state);
  const auto& y = r.initial_state;
  const double speed = x.segment<3>(3).norm();
  const double rate = std::max(std::abs(x[6]), x.segment<2>(7).norm());
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(y[i], x[i], tolerance * speed) << "velocity " << i;
  EXPECT_NEAR(y[6], x[6], tolerance * rate) << "p";
  // q and r: the yawing rates, of order omega V K: 5 % of their own size.
  const double qr = x.segment<2>(7).norm();
  for (int i = 7; i < 9; ++i) EXPECT_NEAR(y[i], x[i], 0.05 * qr) << "rate " << i;
  const Eigen::Quaterniond a(x[12], x[9], x[10], x[11]), b(y[12], y[9], y[10], y[11]);
  EXPECT_LT(a.angularDistance(b), tolerance) << "attitude";
}

double DragAtYaw(const dynamics::VehicleModel<double>& truth, const LinearReduction& r) {
  const double c_a = truth.aero.c_a_t.coefficients[0];
  return c_a + (truth.aero.c_n_t.coefficients[1] - c_a / 2) * r.mean_squared_yaw_rad2;
}

// A non-rolling-ish statically stable body: the shell's geometry with C_m_alpha < 0
// and a slow roll.
dynamics::VehicleModel<double> FinnerLike() {
  auto m = testing::ShellModel(-8.0, 0.0);
  m.aero.c_n_t.coefficients[1] = 10.0;
  m.aero.c_m_q_plus_alpha_dot = dynamics::Curve<double>::Constant(-200.0);
  m.aero.c_n_r_minus_beta_dot = m.aero.c_m_q_plus_alpha_dot;
  m.aero.c_lp = dynamics::Curve<double>::Constant(-5.0);
  return m;
}

TEST(LinearReduction, NoiseFreeSmallYawRecoversTheMomentCoefficients) {
  const auto truth = FinnerLike();
  RangeSpec spec{500.0, 20.0, 1.0, 2.0, 200.0};
  dynamics::QuaternionState<double> x1;
  const ShotMeasurements shot = FlyRange(truth, spec, 1, &x1);
  const LinearReduction r = estimation::ReduceShot(shot);
  Print(r);
  ASSERT_TRUE(r.ok && r.epicyclic);
  ExpectInitialStateNear(r, x1, 1e-3);
  // The bar: C_m_alpha within 1 %, C_m(q+alpha_dot) within 10 %.
  EXPECT_NEAR(r.c_m_alpha.value, -8.0, 0.01 * 8.0);
  EXPECT_NEAR(r.c_mq_alpha_dot.value, -200.0, 0.10 * 200.0);
  // The drag along the path at the shot's mean squared yaw: C_A cos a + C_N sin a ~
  // C_A + (C_N_alpha - C_A/2) delta^2.
  EXPECT_NEAR(r.c_drag.value, DragAtYaw(truth, r), 0.002 * 0.30);
  EXPECT_NEAR(r.c_n_alpha.value, 10.0, 0.10 * 10.0);
  EXPECT_NEAR(r.c_lp.value, -5.0, 0.05 * 5.0);
  EXPECT_NEAR(r.spin_rad_s.value, x1[6], 1e-3 * x1[6]);  // p at the first station
}

TEST(LinearReduction, SpinningShellWithMagnusNoiseFree) {
  const auto truth = testing::ShellModel(4.0, 0.6);
  RangeSpec spec{530.0, 1070.0, 1.0, 2.0, 200.0};
  spec.roll_measured = false;  // a shell's roll is not measured at 4 rad per station
  dynamics::QuaternionState<double> x1;
  const ShotMeasurements shot = FlyRange(truth, spec, 2, &x1);
  const LinearReduction r = estimation::ReduceShot(shot);
  Print(r);
  ASSERT_TRUE(r.ok && r.epicyclic);
  EXPECT_NEAR(r.c_m_alpha.value, 4.0, 0.01 * 4.0);
  EXPECT_NEAR(r.c_mq_alpha_dot.value, -34.0, 0.10 * 34.0);
  EXPECT_NEAR(r.c_n_p_alpha.value, 0.6, 0.15 * 0.6);
  // Roll unmeasured: the spin from the arms' sum (P = (I_x/I) nu) to 1 %.
  EXPECT_NEAR(r.spin_rad_s.value, x1[6], 0.01 * x1[6]);
  EXPECT_GT(r.gyroscopic_stability.value, 1.0);
}

// With range noise the estimates lie within 3 sigma of the truth, over several seeds.
TEST(LinearReduction, NoisyEstimatesWithinThreeSigma) {
  const auto truth = FinnerLike();
  for (unsigned seed = 10; seed < 14; ++seed) {
    RangeSpec spec{500.0, 20.0, 2.0, 2.0, 200.0, 0.5e-3, 0.1 * kDeg};
    const ShotMeasurements shot = FlyRange(truth, spec, seed);
    const LinearReduction r = estimation::ReduceShot(shot);
    Print(r);
    ASSERT_TRUE(r.ok && r.epicyclic);
    for (auto [e, t] : {std::pair{r.c_m_alpha, -8.0}, std::pair{r.c_mq_alpha_dot, -200.0},
                        std::pair{r.c_drag, DragAtYaw(truth, r)}}) {
      ASSERT_TRUE(std::isfinite(e.sigma) && e.sigma > 0);
      // Linear theory's own model error (alpha_T up to 2 deg, V and nu decaying)
      // adds to the noise: 3 sigma plus 1 % of the value.
      EXPECT_NEAR(e.value, t, 3 * e.sigma + 0.01 * std::abs(t)) << "seed " << seed;
    }
  }
}

// Sparse stations: 4-5 per pitch cycle, the case where quadratics through the first
// three stations cannot give the rates. The grid search finds the turning rates.
TEST(LinearReduction, SparseStationsFindTheArms) {
  // Lightly damped, so that the motion lasts the 25 stations.
  auto truth = FinnerLike();
  truth.aero.c_m_q_plus_alpha_dot = dynamics::Curve<double>::Constant(-40.0);
  truth.aero.c_n_r_minus_beta_dot = truth.aero.c_m_q_plus_alpha_dot;
  const auto arms = estimation::PredictArms(testing::EpicyclicBodyOf(truth),
                                            testing::EpicyclicCoefficientsOf(truth), 20.0 / 500.0);
  const double wavelength = 2 * M_PI / std::abs(arms.fast.turning_rate_rad_per_m);
  RangeSpec spec{500.0, 20.0, 2.0, wavelength / 4.5, 25 * wavelength / 4.5, 0.5e-3, 0.1 * kDeg};
  const ShotMeasurements shot = FlyRange(truth, spec, 7);
  const LinearReduction r = estimation::ReduceShot(shot);
  Print(r);
  ASSERT_TRUE(r.ok && r.epicyclic);
  // Not an alias (omega - 2 pi / spacing): the arms' rates within 3 sigma + 1 %.
  const auto& t = r.tricyclic;
  EXPECT_NEAR(
      t.fast.turning_rate_rad_per_m, arms.fast.turning_rate_rad_per_m,
      3 * t.Sigma(estimation::kOmegaFast) + 0.01 * std::abs(arms.fast.turning_rate_rad_per_m));
  EXPECT_NEAR(
      t.slow.turning_rate_rad_per_m, arms.slow.turning_rate_rad_per_m,
      3 * t.Sigma(estimation::kOmegaSlow) + 0.01 * std::abs(arms.slow.turning_rate_rad_per_m));
  EXPECT_NEAR(r.c_m_alpha.value, -8.0, 3 * r.c_m_alpha.sigma + 0.01 * 8.0);
  EXPECT_NEAR(r.c_mq_alpha_dot.value, -40.0, 3 * r.c_mq_alpha_dot.sigma + 0.05 * 40.0);
}

TEST(LinearReduction, YawBelowTheNoiseIsNoEpicyclicMotion) {
  const auto truth = FinnerLike();
  RangeSpec spec{500.0, 20.0, 0.0, 2.0, 100.0, 0.5e-3, 0.1 * kDeg};
  const ShotMeasurements shot = FlyRange(truth, spec, 3);
  const LinearReduction r = estimation::ReduceShot(shot);
  Print(r);
  EXPECT_TRUE(r.ok);
  EXPECT_FALSE(r.epicyclic);
  EXPECT_FALSE(r.c_m_alpha.Determined());
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.front().find("no epicyclic motion"), std::string::npos);
  EXPECT_TRUE(r.c_drag.Determined());  // the drag still comes from the velocity decay
}

}  // namespace linear_reduction_test
}  // namespace aerofit

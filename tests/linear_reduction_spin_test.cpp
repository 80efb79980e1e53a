// Linear theory's spin (estimation/linear_reduction, docs/linear-theory.md, "Spin"):
// a shell's roll-less data reduced with the twist's spin, the checks that say when
// the arms' spin cannot be right, and the sigmas against the scatter over 50 noise
// seeds. The truth is the 6-DOF flight (Verner 9(8) at rtol 1e-11, tests/
// spin_models.hpp) the data were made from: a separate path from the reduction.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "aerofit/estimation/linear/linear_reduction.hpp"
#include "tests/spin_models.hpp"

namespace aerofit {
namespace linear_reduction_spin_test {

using estimation::GivenSpin;
using estimation::LinearReduction;
using estimation::ShotMeasurements;
using estimation::SpinCheck;
using estimation::SpinSource;

constexpr double kDeg = M_PI / 180.0;
constexpr double kSpeed = 530.0, kSpin = 1070.0, kSpacing = 2.0, kRange = 200.0;

// One flight of the shell (roll not measured) and its states at the stations.
struct Flight {
  dynamics::VehicleModel<double> truth;
  std::vector<double> t_s;
  std::vector<dynamics::QuaternionState<double>> x;
};

Flight Fly(const dynamics::VehicleModel<double>& truth, double yaw_deg) {
  Flight f{truth, {}, {}};
  const auto traj =
      testing::FlyStations(truth, testing::YawedLaunch(kSpeed, kSpin, yaw_deg), kSpacing, kRange);
  EXPECT_TRUE(traj.ok()) << traj.termination;
  for (const auto& smp : traj.samples)
    if (smp.kind == dynamics::SampleKind::kStation) {
      f.t_s.push_back(smp.t_s);
      f.x.push_back(smp.x);
    }
  return f;
}

// The flight's stations with Gaussian noise (0.5 mm, 0.1 deg; none for seed 0), roll
// not measured unless `roll`.
ShotMeasurements Measure(const Flight& f, unsigned seed, bool roll = false) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01;
  const double sigma[2] = {0.5e-3, 0.1 * kDeg};
  ShotMeasurements shot;
  shot.id = "s" + std::to_string(seed);
  shot.model = f.truth;
  for (std::size_t k = 0; k < f.x.size(); ++k) {
    estimation::StationMeasurement m;
    m.station = static_cast<int>(k);
    m.t_s = f.t_s[k];
    const auto e =
        dynamics::EulerFromBodyToPlanet<double>(dynamics::BodyToPlanet<double, 13>(f.x[k]));
    const double v[6] = {f.x[k][0], f.x[k][1], f.x[k][2], e.phi_rad, e.theta_rad, e.psi_rad};
    for (int c = 0; c < 6; ++c) {
      m.sigma[c] = sigma[c < 3 ? 0 : 1];
      m.value[c] = v[c] + (seed ? m.sigma[c] * n01(rng) : 0.0);
      m.present[c] = roll || c != estimation::kRangePhi;
    }
    shot.stations.push_back(m);
  }
  return shot;
}

// The twist that gives the flight's spin at its first station: p/V there.
GivenSpin TwistOf(const Flight& f, double scale = 1.0) {
  GivenSpin g;
  g.source = GivenSpin::Source::kTwist;
  g.spin_per_m = scale * f.x.front()[6] / f.x.front().segment<3>(3).norm();
  return g;
}

// The truth at the arc's mid-point (the station nearest it): p, and S_g = P^2/(4 M)
// with P = (I_x/I) p/V there.
struct MidTruth {
  double p_rad_s, s_g;
};
MidTruth MidOf(const Flight& f, double arc_m) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < f.x.size(); ++i)
    if (std::abs(f.x[i][0] - f.x[0][0] - arc_m / 2) < std::abs(f.x[k][0] - f.x[0][0] - arc_m / 2))
      k = i;
  const auto& m = f.truth;
  const double nu = f.x[k][6] / f.x[k].segment<3>(3).norm();
  const double p_gyro = m.body.properties.ixx_kg_m2 / m.body.properties.iyy_kg_m2 * nu;
  const double kappa = m.atmosphere.density_kg_m3 * m.aero.reference_area_m2 *
                       m.aero.reference_length_m / (2 * m.body.properties.iyy_kg_m2);
  return {f.x[k][6], p_gyro * p_gyro / (4 * kappa * testing::SlopeOf(m.aero.c_m0_t))};
}

double DragAtYaw(const dynamics::VehicleModel<double>& truth, const LinearReduction& r) {
  const double c_a = truth.aero.c_a_t.coefficients[0];
  return c_a + (truth.aero.c_n_t.coefficients[1] - c_a / 2) * r.mean_squared_yaw_rad2;
}

TEST(LinearReductionSpin, RollLessShellWithTheTwistsSpin) {
  const Flight f = Fly(testing::ShellModel(4.0, 0.6), 1.0);
  ShotMeasurements shot = Measure(f, 0);
  shot.spin = TwistOf(f);
  const LinearReduction r = estimation::ReduceShot(shot);
  ASSERT_TRUE(r.ok && r.epicyclic);
  EXPECT_EQ(r.spin_source, SpinSource::kTwist);
  EXPECT_EQ(r.spin_check, SpinCheck::kOk);
  // The twist's p0 at the first station's speed (the velocity decay's V0).
  EXPECT_NEAR(r.spin_rad_s.value, f.x.front()[6], 1e-4 * kSpin);
  // At mid-arc: carried with the database's C_lp and the drag; the flight's own.
  const MidTruth mid = MidOf(f, r.arc_m);
  EXPECT_NEAR(r.mid_spin_rad_s.value, mid.p_rad_s, 2e-3 * kSpin);
  EXPECT_NEAR(r.c_m_alpha.value, 4.0, 0.01 * 4.0);
  EXPECT_NEAR(r.c_mq_alpha_dot.value, -34.0, 0.05 * 34.0);
  EXPECT_NEAR(r.c_n_p_alpha.value, 0.6, 0.15 * 0.6);  // as linear_reduction_test's shell
  EXPECT_NEAR(r.gyroscopic_stability.value, mid.s_g, 0.01 * mid.s_g);
}

// The arms of a statically unstable shell turn the same way: right for it, so not
// flagged; but on a body the database makes statically stable they cannot, and the
// spin they imply is not used.
TEST(LinearReductionSpin, ArmsTurningTheSameWayOnAStableBodyAreFlagged) {
  const Flight f = Fly(testing::ShellModel(4.0, 0.6), 1.0);
  ShotMeasurements shot = Measure(f, 0);
  EXPECT_EQ(estimation::ReduceShot(shot).spin_check, SpinCheck::kOk);
  shot.model.aero.c_m0_t.coefficients[1] = -4.0;  // the database: statically stable
  const LinearReduction r = estimation::ReduceShot(shot);
  EXPECT_EQ(r.spin_check, SpinCheck::kArmsSameWayOnStableBody);
  EXPECT_EQ(r.spin_source, SpinSource::kNone);  // no roll, no twist: no spin
  EXPECT_FALSE(r.spin_rad_s.Determined());
  EXPECT_FALSE(r.c_m_alpha.Determined());
  EXPECT_FALSE(r.gyroscopic_stability.Determined());
  // With the twist the spin is known again, and the flag stays.
  shot.spin = TwistOf(f);
  const LinearReduction t = estimation::ReduceShot(shot);
  EXPECT_EQ(t.spin_check, SpinCheck::kArmsSameWayOnStableBody);
  EXPECT_EQ(t.spin_source, SpinSource::kTwist);
  EXPECT_TRUE(t.c_m_alpha.Determined());
}

// A fast roll (4 rad between stations) is unwrapped with a predicted spin. Where the
// arms cannot give it (they turn the same way on a body the database makes stable),
// the twist does: the roll's spin is then the flight's.
TEST(LinearReductionSpin, TheTwistUnwrapsARollTheArmsCannot) {
  const Flight f = Fly(testing::ShellModel(4.0, 0.6), 1.0);
  ShotMeasurements shot = Measure(f, 0, true);
  shot.model.aero.c_m0_t.coefficients[1] = -4.0;  // the database: statically stable
  const LinearReduction without = estimation::ReduceShot(shot);
  EXPECT_EQ(without.spin_check, SpinCheck::kArmsSameWayOnStableBody);
  shot.spin = TwistOf(f);
  const LinearReduction with = estimation::ReduceShot(shot);
  EXPECT_EQ(with.spin_source, SpinSource::kRoll);
  EXPECT_NEAR(with.spin_rad_s.value, f.x.front()[6], 1e-3 * kSpin);
  std::printf(
      "p at the first station: flight %.2f, roll unwrapped without a twist %.2f, with "
      "it %.2f rad/s\n",
      f.x.front()[6], without.spin_rad_s.value, with.spin_rad_s.value);
  EXPECT_GT(std::abs(without.spin_rad_s.value - f.x.front()[6]), 0.1 * kSpin);
}

TEST(LinearReductionSpin, ATwistTheArmsContradictIsSaid) {
  const Flight f = Fly(testing::ShellModel(4.0, 0.6), 1.0);
  ShotMeasurements shot = Measure(f, 0);
  shot.spin = TwistOf(f, 1.3);  // a twist 30 % off
  const LinearReduction r = estimation::ReduceShot(shot);
  EXPECT_EQ(r.spin_source, SpinSource::kTwist);
  EXPECT_EQ(r.spin_check, SpinCheck::kArmsContradictSpin);
  bool said = false;
  for (const auto& n : r.notes) said = said || n.find("contradicts") != std::string::npos;
  EXPECT_TRUE(said);
}

// The sigmas against the scatter: over 50 noise seeds the fraction of estimates
// within 1 sigma of the truth, for the spin from the arms (propagated through the
// arms' turning rates; before, held fixed with variance 0) and from the twist. A normal error
// gives 68.3 %; the band is 55-80 % (with 50 seeds the binomial 1-sigma of the fraction
// is 6.6 points). The estimate values' model error (constant coefficients over a 200 m arc) is in
// the truth's terms below: C_D at each shot's own mean squared yaw, S_g and p at the arc's
// mid-point.
TEST(LinearReductionSpin, SigmasCoverTheScatterOverFiftySeeds) {
  const Flight f = Fly(testing::ShellModel(4.0, 0.6), 2.0);
  constexpr int kSeeds = 50;
  for (const bool twist : {false, true}) {
    SCOPED_TRACE(twist ? "spin from the twist" : "spin from the arms");
    const char* names[] = {"C_m_alpha", "C_mq_alpha_dot", "S_g", "C_D", "C_N_alpha", "p_mid"};
    int within[6] = {}, counted[6] = {};
    double z2[6] = {};
    for (unsigned seed = 1; seed <= kSeeds; ++seed) {
      ShotMeasurements shot = Measure(f, 1000 + seed);
      if (twist) shot.spin = TwistOf(f);
      const LinearReduction r = estimation::ReduceShot(shot);
      if (!(r.ok && r.epicyclic)) {
        std::printf("seed %u not reduced:", seed);
        for (const auto& n : r.notes) std::printf(" %s;", n.c_str());
        std::printf(" %s\n", r.tricyclic.why.c_str());
        continue;
      }
      const MidTruth mid = MidOf(f, r.arc_m);
      const std::pair<estimation::Estimate, double> e[6] = {{r.c_m_alpha, 4.0},
                                                            {r.c_mq_alpha_dot, -34.0},
                                                            {r.gyroscopic_stability, mid.s_g},
                                                            {r.c_drag, DragAtYaw(f.truth, r)},
                                                            {r.c_n_alpha, 2.0},
                                                            {r.mid_spin_rad_s, mid.p_rad_s}};
      for (int i = 0; i < 6; ++i) {
        if (twist && i == 5) continue;  // held: no scatter
        if (!e[i].first.Measured() || !(e[i].first.sigma > 0)) continue;
        const double z = (e[i].first.value - e[i].second) / e[i].first.sigma;
        ++counted[i];
        within[i] += std::abs(z) < 1.0 ? 1 : 0;
        z2[i] += z * z;
      }
    }
    for (int i = 0; i < 6; ++i) {
      if (counted[i] == 0) continue;
      const double fraction = double(within[i]) / counted[i];
      std::printf("%s %-15s within 1 sigma %2d of %2d (%.0f %%), RMS z %.2f\n",
                  twist ? "twist" : "arms ", names[i], within[i], counted[i], 100 * fraction,
                  std::sqrt(z2[i] / counted[i]));
      EXPECT_GE(counted[i], kSeeds - 3) << names[i];  // seeds the tricyclic fit fails (printed)
      // C_N_alpha's sigma carries the arms' covariance through the swerve (it covered
      // 38 %, RMS z 1.8, with the arms held; now 77 %, 0.88).
      EXPECT_GE(fraction, 0.55) << names[i];
      // With the twist too: a gyroscopic body's moment solve takes the arms' own spin
      // (docs/linear-theory.md, "Spin"), the twist being the check.
      EXPECT_LE(fraction, 0.80) << names[i];
    }
  }
}

}  // namespace linear_reduction_spin_test
}  // namespace aerofit

// The basin of the range fit on sparse stations (issue 11): 100 seeds, each a
// two-shot capsule test with 25 stations over 62 m (4-5 stations per pitch cycle),
// roll noise 0.5 deg, and a random start of every free term (its truth times
// U[0.5, 1.5]). At least 95 % must converge with every term within 3 sigma of the
// truth, and over the converged fits each term's 1-sigma interval must cover the
// truth 55-80 % of the time, the weak alpha^2 pitch damping included. The starting
// states come from linear theory (the default). Label "long".
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "aerofit/estimation/range/range_fit.hpp"
#include "tests/range_shots.hpp"

namespace aerofit {
namespace range_fit_basin_long_test {

using estimation::CurveId;
using estimation::FreeCoefficient;

constexpr double kDeg = M_PI / 180.0;
constexpr int kSeeds = 100;

TEST(RangeFitBasin, SparseStationsRandomStartsConvergeAndCover) {
  const auto truth = testing::CapsuleModel();
  const double inf = std::numeric_limits<double>::infinity();
  struct Term {
    CurveId id;
    int k;
  };
  const std::vector<Term> terms = {{CurveId::kCAT, 0},
                                   {CurveId::kCNT, 1},
                                   {CurveId::kCm0T, 1},
                                   {CurveId::kCmqPlusAlphaDot, 0},
                                   {CurveId::kCmqPlusAlphaDot, 2},
                                   {CurveId::kClp, 0}};
  std::vector<double> want;
  for (const Term& t : terms)
    want.push_back(estimation::CurveOf(truth.aero, t.id).coefficients[t.k]);
  testing::Noise noise;
  noise.position_m = 0.5e-3;
  noise.angle_rad = 0.1 * kDeg;
  noise.roll_rad = 0.5 * kDeg;
  estimation::FitOptions o;
  o.tie_yaw_to_pitch = true;

  int converged = 0, within3_all = 0;
  std::vector<int> within1(terms.size(), 0);
  const auto t0 = std::chrono::steady_clock::now();
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937 rng(9100 + seed);
    std::uniform_real_distribution<double> factor(0.5, 1.5);
    std::vector<estimation::ShotMeasurements> shots;
    for (int s = 0; s < 2; ++s) {
      testing::ShotSpec spec;
      spec.station_spacing_m = 62.0 / 24;  // 25 stations over 62 m
      spec.range_m = 62.0;
      spec.alpha_t_deg = 6.0 + 4.0 * s;
      spec.phi_alpha_t_deg = 360.0 * factor(rng);
      shots.push_back(testing::MakeShot(std::to_string(s + 1), truth, spec, noise, &rng));
    }
    std::vector<FreeCoefficient> free;
    for (const Term& t : terms) {
      const double start = estimation::CurveOf(truth.aero, t.id).coefficients[t.k] * factor(rng);
      if (!free.empty() && free.back().curve == t.id) {
        free.back().terms.push_back(t.k);
        free.back().initial.push_back(start);
        free.back().lower.push_back(-inf);
        free.back().upper.push_back(inf);
      } else {
        free.push_back({t.id, {t.k}, {start}, {-inf}, {inf}});
      }
    }
    const auto r = estimation::FitRange(shots, truth.aero, free, o);
    if (!r.converged || !r.usable || r.aero.size() != terms.size()) {
      std::printf("seed %d: not converged: %s\n", seed, r.termination.c_str());
      continue;
    }
    ++converged;
    bool all3 = true;
    for (std::size_t i = 0; i < terms.size(); ++i) {
      const auto& a = r.aero[i];
      const double pull = (a.value - want[i]) / a.sigma;
      if (!(std::abs(pull) <= 3.0)) {
        all3 = false;
        std::printf("seed %d: %s pull %.2f (%.5g +- %.3g, truth %.5g)\n", seed, a.name.c_str(),
                    pull, a.value, a.sigma, want[i]);
      }
      within1[i] += std::abs(pull) <= 1.0 ? 1 : 0;
    }
    within3_all += all3 ? 1 : 0;
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "%d seeds: %d converged, %d with every term within 3 sigma; %.1f s (%.2f s per fit)\n",
      kSeeds, converged, within3_all, total, total / kSeeds);
  EXPECT_GE(within3_all, static_cast<int>(std::ceil(0.95 * kSeeds)));
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const double f1 = converged ? static_cast<double>(within1[i]) / converged : 0.0;
    std::printf("  term %zu: within 1 sigma %.1f %%\n", i, 100 * f1);
    // 100 fits: the binomial sd of 68.3 % is 4.7 %; 55-80 % is -2.9/+2.5 sd.
    EXPECT_GE(f1, 0.55) << "term " << i;
    EXPECT_LE(f1, 0.80) << "term " << i;
  }
}

}  // namespace range_fit_basin_long_test
}  // namespace aerofit

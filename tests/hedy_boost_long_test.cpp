// The whole Hedy flight from the rail (cases/hedy/hedy_boost.yaml) against the coast
// reconstruction of the same log (cases/hedy/hedy_kinematic.yaml, from 10.0 s) and
// the log's own apogee (issue 23, item 4; cases/hedy/README.md, "From the rail"):
//  - the state at 10.0 s (2 s after burnout: the coast reconstruction's first):
//    altitude, speed and flight-path angle within 2 % of the coast's;
//  - the highest point of the path within 1 % of the log's apogee, the raw pressure
//    minimum as an altitude of the case's air (by bisection, apart from the fit);
//  - the rail: left at the speed the thrust gives over 11 m (about 34 m/s), and the
//    burn's C_A offset reported with its correlation with the thrust scale;
//  - and the verdict: the fit does not hold the GNSS's horizontal path (the gyros'
//    integral through the boost's roll to -363 deg/s does not follow it), and the
//    tool says so: suspect, the GNSS channels misfits, the pad's prior contradicted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "aerofit/data/flight_case.hpp"
#include "aerofit/jobs/kinematic_job.hpp"

namespace aerofit {
namespace hedy_boost_long_test {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(AEROFIT_SOURCE_DIR) / "cases" / "hedy";

struct State {
  double h_m, speed_m_s, gamma_deg;
};

State StateAt(const jobs::KinematicRun& run, double t_s) {
  const auto& tr = run.result.trajectory;
  std::size_t best = 0;
  for (std::size_t i = 0; i < tr.size(); ++i)
    if (std::abs(tr[i].t_s - t_s) < std::abs(tr[best].t_s - t_s)) best = i;
  const auto& p = tr[best];
  const double v = p.v_planet_m_s.norm();
  return {p.altitude_m, v, std::asin(-p.v_planet_m_s[2] / v) * 180 / M_PI};
}

double Highest(const jobs::KinematicRun& run) {
  double h = -INFINITY;
  for (const auto& p : run.result.trajectory) h = std::max(h, p.altitude_m);
  return h;
}

TEST(HedyBoost, FromTheRailToApogeeAgainstTheCoastAndTheLog) {
  const auto boost = jobs::ReconstructKinematicCaseAt((kDir / "hedy_boost.yaml").string());
  const auto coast = jobs::ReconstructKinematicCaseAt((kDir / "hedy_kinematic.yaml").string());
  std::printf("%s", boost.FullReport().c_str());
  const auto& r = boost.result;
  ASSERT_TRUE(r.converged) << r.termination;
  ASSERT_TRUE(coast.result.converged) << coast.result.termination;

  const State b = StateAt(boost, 10.0), c = StateAt(coast, 10.0);
  std::printf(
      "  at 10.0 s: from the rail h %.1f m, V %.2f m/s, gamma %.2f deg; the coast "
      "%.1f m, %.2f m/s, %.2f deg\n",
      b.h_m, b.speed_m_s, b.gamma_deg, c.h_m, c.speed_m_s, c.gamma_deg);
  EXPECT_LT(std::abs(b.h_m / c.h_m - 1), 0.02);
  EXPECT_LT(std::abs(b.speed_m_s / c.speed_m_s - 1), 0.02);
  EXPECT_LT(std::abs(b.gamma_deg / c.gamma_deg - 1), 0.02);

  // The log's apogee: the raw pressure minimum, as an altitude of the case's air.
  const data::FlightCase full = data::ReadFlightCase((kDir / "hedy_kinematic.yaml").string());
  double p_min = INFINITY;
  for (const auto& row : full.flights[0].data.rows)
    if (row.present[data::kFlightStaticPressure])
      p_min = std::min(p_min, row.value[data::kFlightStaticPressure]);
  double lo = 0, hi = 20000;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (full.model.atmosphere.Pressure(mid) > p_min ? lo : hi) = mid;
  }
  const double h_log = 0.5 * (lo + hi);
  std::printf("  apogee: from the rail %.1f m, the coast %.1f m, the log %.1f m\n", Highest(boost),
              Highest(coast), h_log);
  EXPECT_LT(std::abs(Highest(boost) / h_log - 1), 0.01);

  // The rail: 11 m at some 50 m/s^2 along it.
  ASSERT_TRUE(r.rail.on_rail);
  EXPECT_GT(r.rail.exit_speed_m_s, 25.0);
  EXPECT_LT(r.rail.exit_speed_m_s, 40.0);
  EXPECT_GT(r.rail.exit_s, r.rail.liftoff_s);
  // The burn's C_A, with its correlation with the thrust scale.
  ASSERT_EQ(r.thrust_scale_correlation.size(), r.estimates.size());
  bool offset_reported = false;
  for (std::size_t i = 0; i < r.estimates.size(); ++i)
    if (r.estimates[i].name == "hedy power-on C_A offset")
      offset_reported = std::isfinite(r.thrust_scale_correlation[i]);
  EXPECT_TRUE(offset_reported);

  // What does not fit is said.
  EXPECT_TRUE(r.suspect);
  bool gnss_misfit = false, pad_prior = false;
  for (const auto& ch : r.channels)
    gnss_misfit = gnss_misfit || (ch.name == "gnss_n_m" && ch.verdict.verdict == "misfit");
  for (const auto& w : r.warnings) pad_prior = pad_prior || w.rfind("hedy initial x_m:", 0) == 0;
  EXPECT_TRUE(gnss_misfit);
  EXPECT_TRUE(pad_prior);
}

}  // namespace hedy_boost_long_test
}  // namespace aerofit

// The .50 calibre Ball M33 case (cases/m33_50cal, README there; label long: about
// 60 s on 2 shared cores, the fit of 13 rounds at 3,100-14,900 rad/s): the rounds of
// McCoy's BRL-MR-3810 Table 2 made with `aerofit simulate` at the table's
// coefficients, roll not measured, the spin from the barrel's twist. Reduced as a
// range would: linear theory per round, then one 6-DOF fit per round. The truth is
// the published table itself (cases/m33_50cal/mccoy_table2.csv), converted here, not
// by make_case.py: McCoy's CD is the drag at the round's yaw AT, so the zero-yaw
// axial force is C_A = CD - (C_N_alpha - C_A/2) AT^2 (first order), C_N_alpha =
// CLA + CD; CMA, CMQ (per q d/V) and CMPA (per p d/V) as printed (rate_nondim D/V).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "tests/app_run.hpp"
#include "tests/json_reader.hpp"

namespace aerofit {
namespace m33_case_long_test {

namespace fs = std::filesystem;
using testing::Json;
using testing::JsonParser;

const fs::path kDir = fs::path(AEROFIT_SOURCE_DIR) / "cases/m33_50cal";

Json Parse(const fs::path& p) {
  Json j;
  std::string error;
  EXPECT_TRUE(JsonParser(testing::Read(p)).Parse(&j, &error)) << p << ": " << error;
  return j;
}

struct Round {
  double mach, at_rad, cd, cma, cla, cmpa, cmq;
  double CNAlpha() const { return cla + cd; }
  double CA() const { return cd - (CNAlpha() - cd / 2) * at_rad * at_rad; }
  // McCoy's S_g and S_d (the table's header: d, mass, I_x, I_y; sea-level air; the
  // twist's spin 2 pi / (29.4 d) per metre) and his margin S_d (2 - S_d) - 1/S_g.
  double DynamicMargin() const {
    const double d = 0.01295, m = 0.04202, ix = 7.85e-7, iy = 7.45e-6, rho = 1.225;
    const double s = M_PI * d * d / 4, nu = 2 * M_PI / (29.4 * d);
    const double s_g = std::pow(ix / iy * nu, 2) / (4 * rho * s * d * cma / (2 * iy));
    const double s_d = 2 * (cla + m * d * d / ix * cmpa) / (cla - cd - m * d * d / iy * cmq);
    return s_d * (2 - s_d) - 1 / s_g;
  }
};

// The table's rounds with every cell (the case's rule), by id "R<round>".
std::map<std::string, Round> ReadTable() {
  std::ifstream in(kDir / "mccoy_table2.csv");
  std::string line;
  std::map<std::string, Round> rounds;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {  // RD,MACH,AT,CD,CMA,CLA,CMPA,CMQ,CPN
      EXPECT_EQ(line, "RD,MACH,AT,CD,CMA,CLA,CMPA,CMQ,CPN");
      header = false;
      continue;
    }
    std::vector<std::string> cell;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cell.push_back(c);
    cell.resize(9);
    bool complete = true;
    for (int k = 1; k <= 7; ++k) complete = complete && !cell[k].empty();
    if (!complete) continue;
    rounds["R" + cell[0]] = {std::stod(cell[1]), std::stod(cell[2]) * M_PI / 180,
                             std::stod(cell[3]), std::stod(cell[4]),
                             std::stod(cell[5]), std::stod(cell[6]),
                             std::stod(cell[7])};
  }
  return rounds;
}

struct Count {
  int within = 0, total = 0;
  std::string misses;
  void Add(const std::string& what, double value, double sigma, double truth) {
    ++total;
    if (std::abs(value - truth) < 3 * sigma) {
      ++within;
    } else {
      char b[200];
      std::snprintf(b, sizeof b, "  %s %.5g +- %.2g, table %.5g\n", what.c_str(), value, sigma,
                    truth);
      misses += b;
    }
  }
};

TEST(M33Case, LinearTheoryWithTheTwistsSpin) {
  const auto table = ReadTable();
  ASSERT_EQ(table.size(), 13u);
  const fs::path work = testing::FreshTempDir("aerofit_m33_lt");
  const auto t0 = std::chrono::steady_clock::now();
  const auto run = testing::RunAerofit(
      work, "lintheory '" + (kDir / "m33_50cal.yaml").string() + "' -o lt --quiet");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  std::printf("lintheory of the M33 case: %.2f s\n", seconds);
  const Json lt = Parse(work / "lt/lintheory.json");
  ASSERT_EQ(lt["shots"].items.size(), 13u);
  Count static_moment, moments, drag;
  int growing = 0;
  for (const Json& s : lt["shots"].items) {
    const std::string id = s["id"].string;
    SCOPED_TRACE(id);
    ASSERT_TRUE(table.count(id));
    const Round& r = table.at(id);
    EXPECT_TRUE(s["reduced"].boolean);
    EXPECT_TRUE(s["epicyclic"].boolean);
    // Roll not measured: the spin is the twist's, and the arms agree with it.
    EXPECT_EQ(s["spin_source"].string, "twist");
    EXPECT_EQ(s["spin_check"].string, "ok");
    // The twist's p0 = 2 pi V0 / (29.4 d) at the first station's speed.
    const double v0 = s["speed_m_s"]["value"].number;
    EXPECT_NEAR(s["p_rad_s"]["value"].number, 2 * M_PI * v0 / (29.4 * 0.01295), 1e-6 * v0);
    // Statically unstable, gyroscopically stable.
    EXPECT_GT(s["S_g"]["value"].number, 1.0);
    // McCoy's dynamic-stability margin S_d (2 - S_d) - 1/S_g from the table itself
    // (S_g at the twist's spin, his rates per d/V): where it is negative an arm
    // grows, and the reduction says so.
    bool grows = false;
    for (const Json& n : s["notes"].items)
      grows = grows || n.string.find("arm grows") != std::string::npos;
    EXPECT_EQ(grows, r.DynamicMargin() < 0) << "table margin " << r.DynamicMargin();
    if (r.DynamicMargin() < 0) ++growing;
    // C_m_alpha: its sigma (0.2-1 %) leaves out linear theory's model error over a
    // constant-coefficient arc, which reaches 4.2 % here (R18908, Mach 1.0): within 3
    // sigma plus 5 % of the table, and counted against 3 sigma alone.
    const double cma = s["C_m_alpha"]["value"].number, cma_sigma = s["C_m_alpha"]["sigma"].number;
    static_moment.Add(id + " C_m_alpha", cma, cma_sigma, r.cma);
    EXPECT_NEAR(cma, r.cma, 3 * cma_sigma + 0.05 * r.cma);
    moments.Add(id + " C_m_q_plus_alpha_dot", s["C_m_q_plus_alpha_dot"]["value"].number,
                s["C_m_q_plus_alpha_dot"]["sigma"].number, r.cmq);
    moments.Add(id + " C_n_p_alpha", s["C_n_p_alpha"]["value"].number,
                s["C_n_p_alpha"]["sigma"].number, r.cmpa);
    // The drag at the shot's own mean squared yaw, by the same first-order relation.
    const double dbsq = s["mean_squared_yaw_deg2"].number * std::pow(M_PI / 180, 2);
    const double drag_truth = r.CA() + (r.CNAlpha() - r.CA() / 2) * dbsq;
    drag.Add(id + " C_D", s["C_D"]["value"].number, s["C_D"]["sigma"].number, drag_truth);
    EXPECT_NEAR(s["C_D"]["value"].number, drag_truth,
                3 * s["C_D"]["sigma"].number + 0.015 * drag_truth);
  }
  std::printf("rounds whose arm grows (McCoy's margin < 0, and said so): %d of 13\n", growing);
  EXPECT_EQ(growing, 7);  // 18901, 18902, 18906, 18907, 18908, 18912, 18936
  std::printf(
      "linear theory within 3 sigma of McCoy's table: C_m_alpha %d of %d, C_mq and C_npa %d of "
      "%d, drag %d of %d\n%s%s%s",
      static_moment.within, static_moment.total, moments.within, moments.total, drag.within,
      drag.total, static_moment.misses.c_str(), moments.misses.c_str(), drag.misses.c_str());
  // C_m(q+alpha_dot) and C_n_p_alpha of the 13 rounds: 24 of 26 within 3 sigma
  // (R18896's, 3.1 and 3.5 sigma, are the two misses).
  EXPECT_GE(moments.within, moments.total - 2) << moments.misses;
  // The drag's sigma is the velocity-decay fit's alone: 5 of 13 within 3 sigma. Its
  // model error (constant drag and no gravity along a 200 m arc, the first-order
  // yaw-drag relation) is up to 1 % (R18912, Mach 0.55: 0.96 %), within 1.5 % here.
  EXPECT_GE(drag.within, 5) << drag.misses;
  fs::remove_all(work);
}

TEST(M33Case, EveryRoundsFitWithinThreeSigmaOfTheTable) {
  const auto table = ReadTable();
  const fs::path work = testing::FreshTempDir("aerofit_m33_fit");
  const auto t0 = std::chrono::steady_clock::now();
  const auto run =
      testing::RunAerofit(work, "fit '" + (kDir / "m33_50cal.yaml").string() + "' -o out --quiet");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  std::printf("fit of the M33 case (13 rounds): %.1f s\n", seconds);
  const Json groups = Parse(work / "out/groups.json");
  ASSERT_EQ(groups["groups"].items.size(), 13u);
  Count all;
  for (const Json& g : groups["groups"].items) {
    const std::string id = g["group"].string;
    SCOPED_TRACE(id);
    ASSERT_TRUE(table.count(id));
    const Round& r = table.at(id);
    EXPECT_TRUE(g["converged"].boolean);
    const std::map<std::string, double> truth = {{"C_A_T[0]", r.CA()},
                                                 {"C_N_T[1]", r.CNAlpha()},
                                                 {"C_m0_T[1]", r.cma},
                                                 {"C_m_q_plus_alpha_dot[0]", r.cmq},
                                                 {"C_n_p_alpha[0]", r.cmpa}};
    int compared = 0;
    for (const Json& p : g["parameters"].items) {
      const std::string name = p["name"].string;
      if (!truth.count(name)) continue;
      ASSERT_EQ(p["sigma"].kind, Json::Kind::kNumber) << name << ": no sigma";
      all.Add(id + " " + name, p["value"].number, p["sigma"].number, truth.at(name));
      ++compared;
    }
    EXPECT_EQ(compared, 5);
    // A shell of revolution with McCoy's aeroballistic rates, 200-525 revolutions over
    // its arc: integrated in the non-rolling frame (settings.integration_frame: auto).
    const Json fit = Parse(work / ("out/group_" + id) / "fit_summary.json");
    ASSERT_EQ(fit["shots"].items.size(), 1u);
    EXPECT_EQ(fit["shots"].items[0]["integration_frame"].string, "non_rolling");
    EXPECT_EQ(fit["settings"]["integration_frame"].string, "auto");
  }
  std::printf("6-DOF fits within 3 sigma of McCoy's table: %d of %d\n%s", all.within, all.total,
              all.misses.c_str());
  EXPECT_GE(all.within, all.total - 1) << all.misses;
  fs::remove_all(work);
}

// Round 18892 at half its spin (a 58.8-calibre twist): S_g about 0.45 < 1, so the
// statically unstable shell tumbles: its yaw, launched at 2.1 deg, must diverge.
TEST(M33Case, BelowGyroscopicStabilityTheYawDiverges) {
  const fs::path work = testing::FreshTempDir("aerofit_m33_unstable");
  const auto run = testing::RunAerofit(
      work, "simulate '" + (kDir / "truth/18892_sg_below_1.yaml").string() + "' -o sim");
  // Either the flight tumbles until the integrator stops (alpha_T named), or it ends
  // at a yaw far above the launch's.
  double alpha_t_deg = 0.0;
  const std::string text = run.out + run.err;
  const auto at = text.find("alpha_T = ");
  if (at != std::string::npos) alpha_t_deg = std::stod(text.substr(at + 10));
  if (run.status == 0) {
    std::ifstream in(work / "sim/trajectory.csv");
    std::string line;
    std::getline(in, line);  // header: ...,alpha_t_deg is column 21
    while (std::getline(in, line)) {
      std::stringstream ss(line);
      std::string c;
      for (int k = 0; k < 21 && std::getline(ss, c, ','); ++k) {
      }
      alpha_t_deg = std::max(alpha_t_deg, std::stod(c));
    }
  }
  std::printf("S_g < 1 variant: alpha_T reaches %.1f deg (launched at 2.1 deg)\n", alpha_t_deg);
  EXPECT_GT(alpha_t_deg, 30.0) << text;
  fs::remove_all(work);
}

// The twist as a prior instead of a hold (`sigma_percent`): round 18892 alone. The
// arms determine p far better than a 1 % prior, so the coefficients stay within 3
// sigma of the table with p free under its prior.
TEST(M33Case, TheTwistAsAPrior) {
  const auto table = ReadTable();
  const fs::path work = testing::FreshTempDir("aerofit_m33_prior");
  std::ifstream in(kDir / "m33_50cal.yaml");
  std::string text, line;
  while (std::getline(in, line)) {
    if (line.find("- {id: R") != std::string::npos && line.find("R18892") == std::string::npos)
      continue;  // one round
    if (line.find("twist_calibres_per_turn:") != std::string::npos)
      line = "  twist_calibres_per_turn: 29.4\n  sigma_percent: 1";
    for (const std::string file : {"start.aero.yaml", "R18892.csv"})
      if (const auto at = line.find(file); at != std::string::npos)
        line.replace(at, file.size(), (kDir / file).string());
    text += line + "\n";
  }
  std::ofstream(work / "prior.yaml") << text;
  const auto run = testing::RunAerofit(work, "fit prior.yaml -o out --quiet");
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  const Json groups = Parse(work / "out/groups.json");
  ASSERT_EQ(groups["groups"].items.size(), 1u);
  const Json& fit = groups["groups"].items[0];
  const Round& r = table.at("R18892");
  const std::map<std::string, double> truth = {{"C_A_T[0]", r.CA()},
                                               {"C_N_T[1]", r.CNAlpha()},
                                               {"C_m0_T[1]", r.cma},
                                               {"C_m_q_plus_alpha_dot[0]", r.cmq},
                                               {"C_n_p_alpha[0]", r.cmpa}};
  int compared = 0;
  for (const Json& p : fit["parameters"].items) {
    const std::string name = p["name"].string;
    if (!truth.count(name)) continue;
    ASSERT_EQ(p["sigma"].kind, Json::Kind::kNumber) << name;
    EXPECT_LT(std::abs(p["value"].number - truth.at(name)), 3 * p["sigma"].number) << name;
    ++compared;
  }
  EXPECT_EQ(compared, 5);
  fs::remove_all(work);
}

}  // namespace m33_case_long_test
}  // namespace aerofit

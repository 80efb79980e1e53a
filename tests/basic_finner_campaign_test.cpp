// The Basic Finner range campaign (cases/basic_finner_campaign, docs/
// basic-finner-campaign.md): 23 shots in the 8 Mach groups of DREV-TM-9703 Table IX,
// made with `aerofit simulate` from Table IX's coefficients per group, reduced as a
// range would: linear theory per shot (`aerofit lintheory`), then one 6-DOF multiple
// fit per group (`aerofit fit`) started from linear theory with no guessed database.
// Every group's free terms must lie within 3 sigma of Table IX (its truth files),
// and the truth files must hold Table IX's numbers (checked against the published
// table in ../shared/reference when it is there).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/fit_case.hpp"
#include "tests/app_run.hpp"
#include "tests/json_reader.hpp"

namespace aerofit {
namespace basic_finner_campaign_test {

namespace fs = std::filesystem;
using testing::Json;
using testing::JsonParser;

const fs::path kDir = fs::path(AEROFIT_SOURCE_DIR) / "cases/basic_finner_campaign";

Json Parse(const fs::path& p) {
  Json j;
  std::string error;
  EXPECT_TRUE(JsonParser(testing::Read(p)).Parse(&j, &error)) << p << ": " << error;
  return j;
}

// "C_m0_T[1]" of a database, or "C_m0_T[M1]": the Mach slope of that coefficient.
double TermOf(const dynamics::AeroDatabase<double>& db, const std::string& name) {
  const auto open = name.find('[');
  const dynamics::Curve<double>* c = data::CurveByName(db, name.substr(0, open));
  EXPECT_NE(c, nullptr) << name;
  if (!c) return NAN;
  const bool slope = name[open + 1] == 'M';
  const std::size_t k = std::stoul(name.substr(open + (slope ? 2 : 1)));
  const std::vector<double>& v = slope ? c->mach_slopes : c->coefficients;
  return k < v.size() ? v[k] : (slope ? 0.0 : NAN);
}

// The Mach reference of a truth curve (Table IX's group Mach).
double MachReferenceOf(const dynamics::AeroDatabase<double>& db, const std::string& name) {
  const dynamics::Curve<double>* c = data::CurveByName(db, name.substr(0, name.find('[')));
  return c ? c->mach_reference : NAN;
}

TEST(BasicFinnerCampaign, EveryGroupWithinThreeSigmaOfTableIX) {
  ASSERT_TRUE(fs::exists(testing::kAerofit)) << testing::kAerofit;
  const fs::path work = testing::FreshTempDir("aerofit_campaign");
  const auto run = testing::RunAerofit(
      work, "fit '" + (kDir / "basic_finner_campaign.yaml").string() + "' -o out --quiet");
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  const Json table = Parse(work / "out/groups.json");
  ASSERT_EQ(table["groups"].items.size(), 8u);
  int compared = 0;
  for (const Json& g : table["groups"].items) {
    const std::string name = g["group"].string;  // g1 ... g8
    SCOPED_TRACE(name);
    EXPECT_TRUE(g["converged"].boolean);
    EXPECT_LT(g["reduced_chi_square"].number, 1.5);
    EXPECT_GT(g["reduced_chi_square"].number, 0.6);
    const auto truth = data::ReadAeroDatabase(
        (kDir / "truth" / ("group" + name.substr(1) + ".aero.yaml")).string());
    std::map<std::string, std::pair<double, double>> fitted;  // name -> (value, sigma)
    for (const Json& p : g["parameters"].items) {
      ASSERT_EQ(p["sigma"].kind, Json::Kind::kNumber) << p["name"].string << ": no sigma";
      fitted[p["name"].string] = {p["value"].number, p["sigma"].number};
    }
    const double fit_mach = g["mach"].number;  // the fit's Mach reference
    for (const auto& [term, vs] : fitted) {
      double v = vs.first, s = vs.second;
      const double t = TermOf(truth, term);
      // A coefficient with a Mach slope is moved from the fit's group Mach to Table
      // IX's; its sigma bounded by sigma_0 + |dM| sigma_slope (no correlation needed).
      const std::string slope_name =
          term.substr(0, term.find('[') + 1) + "M" + term.substr(term.find('[') + 1);
      if (term.find("[M") == std::string::npos && fitted.count(slope_name)) {
        const double dm = MachReferenceOf(truth, term) - fit_mach;
        v += fitted[slope_name].first * dm;
        s += std::abs(dm) * fitted[slope_name].second;
      }
      EXPECT_LT(std::abs(v - t), 3.0 * s)
          << term << " = " << v << " +- " << s << ", Table IX " << t;
      ++compared;
    }
    // Each group's own files, as a single fit writes them.
    EXPECT_TRUE(fs::exists(work / "out" / ("group_" + name) / "fitted.aero.yaml"));
  }
  EXPECT_EQ(compared, 8 * 10);
  const std::string csv = testing::Read(work / "out/groups.csv");
  EXPECT_NE(csv.find("group,shots,mach,dbsq_deg2,abarm_deg"), std::string::npos);
  // The table as Table IX prints it (issue 24, item 4): its names beside the keys,
  // the conventions, and its columns from the fit's own numbers by a separate path.
  EXPECT_NE(csv.find("C_A_T[0] = CX, C_A_T[2] = CX2, C_A_T[M0] = CXM"), std::string::npos);
  EXPECT_NE(csv.find("# conventions: coefficients per rad; rate terms per unit rate l/(kV) "
                     "with rate_nondim D/2V (in D/V they are 0.5 times these)"),
            std::string::npos);
  for (const Json& g : table["groups"].items) {
    SCOPED_TRACE(g["group"].string);
    // The largest yaw is at least the RMS yaw.
    const double abarm = g["mean_maximum_yaw_deg"].number;
    EXPECT_GE(abarm * abarm, g["mean_squared_yaw_deg2"].number);
    // The pooled angle PE: 0.6745 x the RMS of theta and psi together (every
    // station measures both, so their counts are equal).
    const Json& rms = g["residual_rms"];
    const double th = rms["rms_theta_deg"].number, ps = rms["rms_psi_deg"].number;
    EXPECT_NEAR(g["residual_probable_errors"]["pe_angle_deg"].number,
                0.6745 * std::sqrt((th * th + ps * ps) / 2), 1e-12);
    EXPECT_NEAR(g["residual_probable_errors"]["pe_roll_deg"].number,
                0.6745 * rms["rms_phi_deg"].number, 1e-12);
    // Table VII's CD0 and CDSQ, fitted across the group's shots from their linear
    // theory (drag and yaw), against the 6-DOF group fit's own terms (another path
    // through the same data): CD0 is CX at the shots' mean Mach, and to first order
    // CDSQ = CX2 + CNa - CX/2 (C_D = C_A cos a + C_N sin a).
    std::map<std::string, std::pair<double, double>> term;
    for (const Json& p : g["parameters"].items)
      term[p["name"].string] = {p["value"].number, p["sigma"].number};
    const Json& drag = g["drag_across_shots"];
    if (drag["shots"].number < 3) {
      EXPECT_EQ(drag["c_d0"]["value"].kind, Json::Kind::kNull);
      EXPECT_NE(drag["note"].string.find("two shots cannot tell"), std::string::npos);
    } else {
      const double cx =
          term["C_A_T[0]"].first +
          term["C_A_T[M0]"].first * (drag["mach_reference"].number - g["mach"].number);
      const double cd0 = drag["c_d0"]["value"].number, s0 = drag["c_d0"]["sigma"].number;
      EXPECT_LT(std::abs(cd0 - cx), 3 * std::hypot(s0, term["C_A_T[0]"].second));
      const double cdsq = drag["c_d_delta2_per_rad2"]["value"].number;
      const double ssq = drag["c_d_delta2_per_rad2"]["sigma"].number;
      const double want = term["C_A_T[2]"].first + term["C_N_T[1]"].first - cx / 2;
      EXPECT_LT(std::abs(cdsq - want),
                3 * std::hypot(ssq, std::hypot(term["C_A_T[2]"].second, term["C_N_T[1]"].second)));
    }
    for (const Json& p : g["parameters"].items) {
      if (p["name"].string == "C_lp[0]") {
        // D/2V to McCoy's D/V: half the number (p D / V is twice p D / (2V)).
        EXPECT_EQ(p["table_ix_name"].string, "Clp");
        EXPECT_EQ(p["in_other_rate_form"]["rate_nondim"].string, "D/V");
        EXPECT_NEAR(p["in_other_rate_form"]["value"].number, 0.5 * p["value"].number, 1e-12);
      }
      if (p["name"].string == "C_m0_T[1]") {
        const double c = p["mach_slope_correlation"].number;
        EXPECT_LE(std::abs(c), 1.0);
        EXPECT_EQ(p["in_other_rate_form"].kind, Json::Kind::kNull);
      }
    }
  }
  fs::remove_all(work);
}

TEST(BasicFinnerCampaign, LinearTheoryReducesEveryShot) {
  const fs::path work = testing::FreshTempDir("aerofit_campaign_lt");
  const auto run = testing::RunAerofit(
      work, "lintheory '" + (kDir / "basic_finner_campaign.yaml").string() + "' -o lt --quiet");
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  const Json lt = Parse(work / "lt/lintheory.json");
  ASSERT_EQ(lt["shots"].items.size(), 23u);
  const data::FitCase c = data::ReadFitCase((kDir / "basic_finner_campaign.yaml").string());
  int epicyclic = 0;
  for (const Json& s : lt["shots"].items) {
    SCOPED_TRACE(s["id"].string);
    EXPECT_TRUE(s["reduced"].boolean);
    if (!s["epicyclic"].boolean) {
      // Said so, and still has its drag.
      ASSERT_FALSE(s["notes"].items.empty());
      EXPECT_NE(s["notes"].items[0].string.find("no epicyclic motion"), std::string::npos);
      EXPECT_EQ(s["C_D"]["value"].kind, Json::Kind::kNumber);
      continue;
    }
    ++epicyclic;
    // The static moment slope, the best-determined linear-theory number, against the
    // truth's effective slope at the shot's yaw: with a cubic C_m_alpha3, linear theory
    // measures C_m_alpha + f C_m_alpha3 delta^2, f = 1 for circular coning and 1.5 for
    // planar pitching (the first harmonic of alpha^3): f = 1.25 +- 0.25, plus 3 sigma
    // and 2 % (linear theory's own model error).
    std::string group;
    for (const auto& shot : c.shots)
      if (shot.id == s["id"].string) group = shot.group;
    const auto truth = data::ReadAeroDatabase(
        (kDir / "truth" / ("group" + group.substr(1) + ".aero.yaml")).string());
    const double cubic =
        TermOf(truth, "C_m0_T[3]") * s["mean_squared_yaw_deg2"].number * std::pow(M_PI / 180, 2);
    // And at the shot's mean Mach over its arc (C_maM): the launch Mach less half the
    // drag's decay, exp(-k s) with k = rho S C_D / (2m).
    const double k = s["density_kg_m3"].number * c.model.aero.reference_area_m2 *
                     s["C_D"]["value"].number / (2 * c.model.body.properties.mass_kg);
    const double mach = s["mach"].number * std::exp(-0.5 * k * s["arc_m"].number);
    const double cma = TermOf(truth, "C_m0_T[1]") +
                       TermOf(truth, "C_m0_T[M1]") * (mach - MachReferenceOf(truth, "C_m0_T[1]")) +
                       1.25 * cubic;
    EXPECT_NEAR(s["C_m_alpha"]["value"].number, cma,
                3 * s["C_m_alpha"]["sigma"].number + 0.02 * std::abs(cma) + 0.25 * std::abs(cubic));
  }
  EXPECT_GE(epicyclic, 18);
  fs::remove_all(work);
}

// The truth files hold Table IX's numbers (the published table, where it is found).
TEST(BasicFinnerCampaign, TruthIsTableIX) {
  const char* env = std::getenv("AEROFIT_REFERENCE_DIR");
  const fs::path ref = env ? fs::path(env) : fs::path(AEROFIT_SOURCE_DIR) / "../shared/reference";
  const fs::path table = ref / "basic-finner-drev-tm-9703-table-ix.csv";
  if (!fs::exists(table))
    GTEST_SKIP() << "Table IX not found at " << table << " (set AEROFIT_REFERENCE_DIR)";
  std::ifstream in(table);
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("group", 0) == 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    ASSERT_GE(cells.size(), 24u);
    const auto truth =
        data::ReadAeroDatabase((kDir / "truth" / ("group" + cells[0] + ".aero.yaml")).string());
    SCOPED_TRACE("group " + cells[0]);
    EXPECT_EQ(TermOf(truth, "C_A_T[0]"), std::stod(cells[5]));
    EXPECT_EQ(TermOf(truth, "C_N_T[1]"), std::stod(cells[7]));
    EXPECT_EQ(TermOf(truth, "C_m0_T[1]"), std::stod(cells[9]));
    EXPECT_EQ(TermOf(truth, "C_m_q_plus_alpha_dot[0]"), std::stod(cells[11]));
    EXPECT_EQ(TermOf(truth, "C_A_T[2]"), std::stod(cells[15]));
    EXPECT_EQ(TermOf(truth, "C_n_p_alpha[0]"), std::stod(cells[17]));
    EXPECT_EQ(TermOf(truth, "C_m0_T[3]"), std::stod(cells[19]));
    EXPECT_EQ(TermOf(truth, "C_lp[0]"), std::stod(cells[23]));
    EXPECT_EQ(TermOf(truth, "C_A_T[M0]"), std::stod(cells[13]));
    EXPECT_EQ(TermOf(truth, "C_m0_T[M1]"), std::stod(cells[21]));
    EXPECT_EQ(MachReferenceOf(truth, "C_m0_T[1]"), std::stod(cells[2]));
    ++rows;
  }
  EXPECT_EQ(rows, 8);
}

}  // namespace basic_finner_campaign_test
}  // namespace aerofit

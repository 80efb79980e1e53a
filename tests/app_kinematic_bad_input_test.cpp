// Bad input to the kinematic mode (docs/kinematic.md): each refused by `aerofit
// reconstruct` with exit 2, one line naming the case file, the line and the key, and
// nothing written. The case is cases/hedy/hedy_kinematic.yaml with its files named by
// absolute path and one edit each, in a fresh folder. python/tests/bad_input_catalogue.py
// (KINEMATIC) holds a copy of the cases for the Python module's test: keep them in step.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/motor.hpp"
#include "tests/app_run.hpp"

namespace aerofit {
namespace app_kinematic_bad_input_test {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(AEROFIT_SOURCE_DIR) / "cases" / "hedy";

std::string Edited(const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = testing::Read(kDir / "hedy_kinematic.yaml");
  auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  };
  for (const char* f : {"imu.csv", "baro.csv", "gnssInfo.csv", "start.aero.yaml"})
    replace(std::string(" ") + f, " " + (kDir / f).string());
  for (int i = 0; i < 2; ++i)
    replace("file: hedy_euroc", "file: " + (kDir / "hedy_euroc").string());
  for (const auto& [from, to] : edits) replace(from, to);
  return text;
}

struct Case {
  const char* what;
  std::vector<std::pair<std::string, std::string>> edits;
  const char* key;                  // in the message, after "FILE:LINE: "
  const char* because;              // part of the message
  const char* file = "case.yaml:";  // the file the message names
  const char* thrust_csv = "t_s,thrust_n\n0,0\n0.5,1500\n8,0\n";
};

/// A motor block before `biases:` with the thrust table thrust.csv of the case's folder.
std::pair<std::string, std::string> Motor(const std::string& body) {
  return {"biases: {gyro: true", "motor:\n" + body + "biases: {gyro: true"};
}
const std::string kThrust = "  thrust: {file: thrust.csv}\n";

TEST(KinematicBadInput, EachIsRefusedAtItsKeyWithNothingWritten) {
  const std::vector<Case> cases = {
      {"a moment term free",
       {{"  - {coefficient: C_N_T, terms: [1]}", "  - {coefficient: C_lp, terms: all}"}},
       "free",
       "acts on the moments"},
      {"a kinematic block without the mode",
       {{"mode: kinematic\n", ""}},
       "kinematic",
       "needs `mode: kinematic`"},
      {"an unknown mode", {{"mode: kinematic", "mode: kinematics"}}, "mode", ""},
      {"a wind estimate",
       {{"gnss: {min_satellites: 4}",
         "gnss: {min_satellites: 4}\nwind_estimate: {altitude_m: [0, 3000, 6000]}"}},
       "wind_estimate",
       "held in the kinematic mode"},
      {"a prior on no parameter of the mode",
       {{"  - {parameter: hedy accel bias x_m_s2, value: 0, sigma: 0.5}",
         "  - {parameter: hedy density scale, value: 1, sigma: 0.5}"}},
       "priors[0].parameter",
       "no parameter of this kinematic reconstruction"},
      {"a negative thrust",
       {Motor(kThrust + "  propellant_mass_kg: 8\n")},
       "thrust_n (column 2)",
       "thrust must be >= 0",
       "thrust.csv:",
       "t_s,thrust_n\n0,0\n0.5,1500\n8,-3\n"},
      {"a propellant mass not positive",
       {Motor(kThrust + "  propellant_mass_kg: -1\n")},
       "motor.propellant_mass_kg",
       "positive"},
      {"a burn not known",
       {Motor(kThrust + "  propellant_mass_kg: 8\n  burn: sideways\n")},
       "motor.burn",
       "constant_flow"},
      {"an IMU channel not read", {{"  r_deg_s: 0.5\n", ""}}, "sigmas", "the IMU is the input"},
      {"a negative time in the thrust table",
       {Motor(kThrust + "  propellant_mass_kg: 8\n")},
       "t_s (column 1)",
       "time must be >= 0",
       "thrust.csv:",
       "t_s,thrust_n\n-0.5,0\n0.5,1500\n8,0\n"},
      {"a burn longer than the table",
       {Motor(kThrust + "  propellant_mass_kg: 8\n  burn: constant_flow\n  burn_time_s: 9\n")},
       "motor.burn_time_s",
       "longer than the thrust table"},
      {"a thrust sigma of 100 %",
       {Motor(kThrust + "  propellant_mass_kg: 8\n  thrust_sigma_fraction: 1\n")},
       "motor.thrust_sigma_fraction",
       "[0, 1)"},
      {"tanks whose masses do not add up",
       {Motor(kThrust + "  propellant_mass_kg: 8\n  tanks:\n    - {xi_m: 1.2, mass_kg: 4.5, "
                        "flow_kg_s: 0.9}\n    - {xi_m: 2.0, mass_kg: 3.6, flow_kg_s: 0.9}\n")},
       "motor.tanks",
       "the masses do not add up"},
      {"a tank that drains after the table ends",
       {Motor(kThrust + "  tanks:\n    - {xi_m: 1.2, mass_kg: 4.5, flow_kg_s: 0.1}\n")},
       "motor.tanks",
       "longer than the thrust table"},
      {"tanks and a grain",
       {Motor(kThrust + "  tanks:\n    - {xi_m: 1.2, mass_kg: 4.5, flow_kg_s: 0.9}\n"
                        "  propellant_centre_m: {xi_m: 1.0}\n")},
       "motor.propellant_centre_m",
       "not both"},
      {"a tank with no flow",
       {Motor(kThrust + "  tanks:\n    - {xi_m: 1.2, mass_kg: 4.5, flow_kg_s: 0}\n")},
       "motor.tanks[0].flow_kg_s",
       "must be positive"},
      {"a grain's inertia without its place",
       {Motor(kThrust +
              "  propellant_mass_kg: 8\n  propellant_inertia_kg_m2: {ixx: 0.1, iyy: 1}\n")},
       "motor.propellant_inertia_kg_m2",
       "needs its place"},
      {"a grain's negative inertia",
       {Motor(kThrust + "  propellant_mass_kg: 8\n  propellant_centre_m: {xi_m: 1.0}\n"
                        "  propellant_inertia_kg_m2: {ixx: 0.1, iyy: -1}\n")},
       "motor.propellant_inertia_kg_m2.iyy",
       ">= 0"},
      {"a misalignment without the nozzle",
       {Motor(kThrust + "  propellant_mass_kg: 8\n  misalignment_deg: {pitch: 0.1}\n")},
       "motor.misalignment_deg",
       "nozzle_xi_m"},
      {"a misalignment of 20 deg",
       {Motor(kThrust + "  propellant_mass_kg: 8\n  nozzle_xi_m: -2\n"
                        "  misalignment_deg: {pitch: 0.1, yaw: 20}\n")},
       "motor.misalignment_deg.yaw",
       "within 10 deg"},
      {"a free ignition in the 6-DOF mode",
       {{"mode: kinematic", "mode: six_dof"},
        Motor(kThrust + "  propellant_mass_kg: 8\n  ignition_s: {free: true, initial: -0.7}\n")},
       "motor.ignition_s.free",
       "fit them in the kinematic mode"},
      {"a power-on C_A offset in the 6-DOF mode",
       {{"mode: kinematic", "mode: six_dof"},
        Motor(kThrust + "  propellant_mass_kg: 8\n  power_on_c_a: {initial: 0.1}\n")},
       "motor.power_on_c_a",
       "the kinematic mode's"},
      {"a rail of zero length",
       {{"length_m: 11}", "length_m: 0}"}},
       "start.strapdown.rail.length_m",
       "must be positive"},
      {"an exclusion of a gyro",
       {{"    window_s: {to: 33.9}",
         "    window_s: {to: 33.9}\n    exclude:\n      - {channel: q_deg_s, from_s: 1, to_s: 2, "
         "why: vibration}"}},
       "exclude",
       "the gyros are the input"},
      {"an exclusion without its reason",
       {{"    window_s: {to: 33.9}",
         "    window_s: {to: 33.9}\n    exclude:\n      - {channel: p_pa, from_s: 12, to_s: 13, "
         "why: ' '}"}},
       "flights[0].exclude[0].why",
       "say why"},
      {"an exclusion of a channel not fitted",
       {{"    window_s: {to: 33.9}",
         "    window_s: {to: 33.9}\n    exclude:\n      - {channel: h_m, from_s: 12, to_s: 13, "
         "why: radar}"}},
       "flights[0].exclude[0].channel",
       "not fitted in this case"},
  };
  for (const Case& c : cases) {
    const fs::path dir = testing::FreshTempDir("aerofit_kinematic_bad");
    {
      std::ofstream out(dir / "case.yaml");
      out << Edited(c.edits);
      std::ofstream(dir / "thrust.csv") << c.thrust_csv;
    }
    const auto r = testing::RunAerofit(dir, "reconstruct case.yaml -o out -q");
    EXPECT_EQ(r.status, 2) << c.what << "\n" << r.err;
    EXPECT_NE(r.err.find(c.file), std::string::npos) << c.what << "\n" << r.err;
    EXPECT_NE(r.err.find(std::string(": ") + c.key + ":"), std::string::npos) << c.what << "\n"
                                                                              << r.err;
    EXPECT_NE(r.err.find(c.because), std::string::npos) << c.what << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.what << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.what;
    fs::remove_all(dir);
  }
}

// A kinematic reconstruction's folder: sealed by its manifest as a 6-DOF one's, and
// `aerofit report` says it does not draw it (not a missing column of a trajectory).
TEST(KinematicBadInput, TheReportSaysItDoesNotDrawAKinematicRun) {
  const fs::path dir = testing::FreshTempDir("aerofit_kinematic_report");
  std::ofstream(dir / "case.yaml") << Edited({});
  const auto r = testing::RunAerofit(dir, "reconstruct case.yaml -o out -q");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "reconstruct_manifest.json"));
  EXPECT_TRUE(fs::exists(dir / "out" / "reconstructed.aero.yaml"));
  const auto rep = testing::RunAerofit(dir, "report out");
  EXPECT_EQ(rep.status, 2) << rep.err;
  EXPECT_NE(rep.err.find("reconstruct_summary.json:4: mode: a kinematic reconstruction"),
            std::string::npos)
      << rep.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "report.html"));
  fs::remove_all(dir);
}

// `exclude:` spans, read and applied: the static port's values in the span are not
// fitted (the summary counts 100 fewer p_pa rows and names the span, its reason and
// its values), and the axial accelerometer's span drops its force rows only (the
// IMU still drives the path: the summary's rows fall by the span's readings).
TEST(KinematicBadInput, ExclusionsLeaveOutTheirSpansAndSaySo) {
  const fs::path dir = testing::FreshTempDir("aerofit_kinematic_exclude");
  std::ofstream(dir / "plain.yaml") << Edited({});
  std::ofstream(dir / "excl.yaml")
      << Edited({{"    window_s: {to: 33.9}",
                  "    window_s: {to: 33.9}\n    exclude:\n"
                  "      - {channel: p_pa, from_s: 20.0, to_s: 20.995, why: \"a test span\"}\n"
                  "      - {channel: ay_m_s2, from_s: 12.0, to_s: 12.995, why: \"a test span\"}"}});
  const auto plain = testing::RunAerofit(dir, "reconstruct plain.yaml -o p -q");
  const auto excl = testing::RunAerofit(dir, "reconstruct excl.yaml -o e -q");
  ASSERT_EQ(plain.status, 0) << plain.err;
  ASSERT_EQ(excl.status, 0) << excl.err;
  const std::string a = testing::Read(dir / "p" / "reconstruct_summary.json");
  const std::string b = testing::Read(dir / "e" / "reconstruct_summary.json");
  auto rows = [](const std::string& j) {
    const std::size_t at = j.find("\"rows\": ");
    return std::stol(j.substr(at + 8));
  };
  // 100 Hz: 100 barometer values and 100 axial force rows in the two 1 s spans.
  EXPECT_EQ(rows(a) - rows(b), 200) << rows(a) << " " << rows(b);
  EXPECT_EQ(a.find("\"exclusions\""), std::string::npos);
  EXPECT_NE(b.find("\"exclusions\""), std::string::npos);
  EXPECT_NE(b.find("\"why\": \"a test span\""), std::string::npos);
  EXPECT_NE(b.find("force rows not fitted (the readings drive the path)"), std::string::npos);
  EXPECT_NE(b.find("\"values\": 100"), std::string::npos) << b.substr(b.find("exclusions"), 600);
  fs::remove_all(dir);
}

// A RASP .eng file: its rows and the propellant of its header, comments skipped.
TEST(KinematicBadInput, ReadsARaspEngineFile) {
  const fs::path dir = testing::FreshTempDir("aerofit_rasp");
  std::ofstream(dir / "m.eng")
      << "; a test motor\nM1 75 500 0 3.2 6.1 Test\n0.0 0\n0.1 1200 ; peak\n"
         "3.0 1000\n3.2 0\n";
  std::vector<double> t, f;
  double prop = 0;
  data::ReadRaspEngine((dir / "m.eng").string(), &t, &f, &prop);
  EXPECT_EQ(t, (std::vector<double>{0.0, 0.1, 3.0, 3.2}));
  EXPECT_EQ(f, (std::vector<double>{0, 1200, 1000, 0}));
  EXPECT_EQ(prop, 3.2);
  struct Bad {
    const char* text;
    int line;
    const char* key;
  };
  for (const Bad& b : {Bad{"M1 75 500 0 3.2 6.1 Test\n0.0 0\n0.1 -5\n", 3, "thrust"},
                       Bad{"M1 75 500 0 3.2 6.1 Test\n-0.1 0\n0.1 5\n", 2, "time"},
                       Bad{"M1 75 500 0 3.2 2.1 Test\n0.0 0\n0.1 5\n", 1, "total_kg"}}) {
    std::ofstream(dir / "bad.eng") << b.text;
    try {
      data::ReadRaspEngine((dir / "bad.eng").string(), &t, &f, &prop);
      ADD_FAILURE() << "read: " << b.text;
    } catch (const data::InputError& e) {
      EXPECT_EQ(e.line(), b.line) << b.text;
      EXPECT_EQ(e.key(), b.key) << b.text;
    }
  }
  fs::remove_all(dir);
}

}  // namespace app_kinematic_bad_input_test
}  // namespace aerofit

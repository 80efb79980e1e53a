// The boost case (cases/boost_rocket/README.md) through the command as a user runs
// it: `aerofit reconstruct cases/boost_rocket/boost.yaml`, the motor in a 6-DOF flight
// case read from its `motor:` block, the data made by make_data.sh from truth/ (the
// same block in a simulation case). The reconstruction converges with a reduced
// chi-square near 1, and C_A_T at its three free nodes comes back within 3 sigma of
// the truth's table (truth/rocket.C_A_T.csv, read here). The forward model and the
// reconstruction through a boost are tested against independent data in
// tests/motor_dynamics_test.cpp and tests/reconstruct_boost_test.cpp; this test is
// the case's reading and the command's plumbing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include "tests/app_run.hpp"
#include "tests/json_reader.hpp"

namespace aerofit {
namespace app_boost_rocket_test {

namespace fs = std::filesystem;
using testing::Json;
using testing::JsonParser;

const fs::path kCase = fs::path(AEROFIT_SOURCE_DIR) / "cases" / "boost_rocket";

// The truth table's values by Mach (the CSV's rows after its header).
std::map<double, double> TruthCa() {
  std::istringstream in(testing::Read(kCase / "truth" / "rocket.C_A_T.csv"));
  std::map<double, double> v;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'm') continue;
    const std::size_t comma = line.find(',');
    v[std::stod(line.substr(0, comma))] = std::stod(line.substr(comma + 1));
  }
  return v;
}

TEST(AppBoostRocket, SixDofReconstructionThroughTheBurnRecoversTheDrag) {
  const fs::path dir = testing::FreshTempDir("app_boost_rocket");
  const auto r = testing::RunAerofit(
      dir, "reconstruct '" + (kCase / "boost.yaml").string() + "' -o out --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  Json s;
  std::string error;
  ASSERT_TRUE(JsonParser(testing::Read(dir / "out" / "reconstruct_summary.json")).Parse(&s, &error))
      << error;
  EXPECT_TRUE(s["converged"].boolean);
  EXPECT_EQ(s["verdict"].string, "converged");
  // 2,028 residuals: chi-square's spread over its dof is sqrt(2 / 2007) = 0.03.
  EXPECT_NEAR(s["statistics"]["reduced_chi_square"].number, 1.0, 0.15);
  const auto truth = TruthCa();
  int checked = 0;
  for (const auto& p : s["parameters"].items) {
    if (p["coefficient"].string != "C_A_T") continue;
    // The term is the node's index in Mach order, the truth's nodes the start's.
    const double t = std::next(truth.begin(), static_cast<int>(p["term"].number))->second;
    EXPECT_LT(std::abs(p["value"].number - t), 3 * p["sigma"].number)
        << p["name"].string << " " << p["value"].number << " +- " << p["sigma"].number;
    EXPECT_LT(p["sigma"].number, 0.01) << p["name"].string;
    ++checked;
  }
  EXPECT_EQ(checked, 3);
  fs::remove_all(dir);
}

// A simulation flies its motor as given: a free ignition, a power-on C_A offset or a
// thrust sigma (the kinematic fit's) is refused at its key, exit 2, nothing written.
TEST(AppBoostRocket, ASimulationRefusesWhatOnlyTheKinematicFitReads) {
  const std::string truth = testing::Read(kCase / "truth" / "boost_truth.yaml");
  const std::string held = "  ignition_s: {initial: 0}";
  ASSERT_NE(truth.find(held), std::string::npos);
  const std::pair<std::string, std::string> cases[] = {
      {"  ignition_s: {free: true, initial: 0}", "motor.ignition_s.free"},
      {held + "\n  power_on_c_a: {initial: 0.1}", "motor.power_on_c_a"},
      {held + "\n  thrust_sigma_fraction: 0.03", "motor.thrust_sigma_fraction"}};
  for (const auto& [edit, key] : cases) {
    const fs::path dir = testing::FreshTempDir("app_boost_rocket_bad");
    for (const char* f : {"rocket.aero.yaml", "rocket.C_A_T.csv"})
      fs::copy_file(kCase / "truth" / f, dir / f);
    fs::copy_file(kCase / "thrust.csv", dir / "thrust.csv");
    std::string text = truth;
    text.replace(text.find(held), held.size(), edit);
    text.replace(text.find("../thrust.csv"), 13, "thrust.csv");
    {
      std::ofstream out(dir / "case.yaml");
      out << text;
    }
    const auto r = testing::RunAerofit(dir, "simulate case.yaml -o out");
    EXPECT_EQ(r.status, 2) << key << ": " << r.err;
    EXPECT_NE(r.err.find("case.yaml:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(key), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << key;
    fs::remove_all(dir);
  }
}

}  // namespace app_boost_rocket_test
}  // namespace aerofit

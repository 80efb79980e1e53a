// Bad input to the kinematic mode (docs/kinematic.md): each refused by `aerofit
// reconstruct` with exit 2, one line naming the case file, the line and the key, and
// nothing written. The case is cases/hedy/hedy_kinematic.yaml with its files named by
// absolute path and one edit each, in a fresh folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/app_run.hpp"

namespace aerofit {
namespace {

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
  for (int i = 0; i < 2; ++i) replace("file: hedy_euroc", "file: " + (kDir / "hedy_euroc").string());
  for (const auto& [from, to] : edits) replace(from, to);
  return text;
}

struct Case {
  const char* what;
  std::vector<std::pair<std::string, std::string>> edits;
  const char* key;      // in the message, after "case.yaml:LINE: "
  const char* because;  // part of the message
};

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
       {{"gnss: {min_satellites: 4}", "gnss: {min_satellites: 4}\nwind_estimate: {altitude_m: [0, 3000, 6000]}"}},
       "wind_estimate",
       "held in the kinematic mode"},
      {"a prior on no parameter of the mode",
       {{"  - {parameter: hedy accel bias x_m_s2, value: 0, sigma: 0.5}",
         "  - {parameter: hedy density scale, value: 1, sigma: 0.5}"}},
       "priors[0].parameter",
       "no parameter of this kinematic reconstruction"},
      {"an IMU channel not read",
       {{"  r_deg_s: 0.5\n", ""}},
       "sigmas",
       "the IMU is the input"},
  };
  for (const Case& c : cases) {
    const fs::path dir = testing::FreshTempDir("aerofit_kinematic_bad");
    {
      std::ofstream out(dir / "case.yaml");
      out << Edited(c.edits);
    }
    const auto r = testing::RunAerofit(dir, "reconstruct case.yaml -o out -q");
    EXPECT_EQ(r.status, 2) << c.what << "\n" << r.err;
    EXPECT_NE(r.err.find("case.yaml:"), std::string::npos) << c.what << "\n" << r.err;
    EXPECT_NE(r.err.find(std::string(": ") + c.key + ":"), std::string::npos)
        << c.what << "\n" << r.err;
    EXPECT_NE(r.err.find(c.because), std::string::npos) << c.what << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.what << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.what;
    fs::remove_all(dir);
  }
}

}  // namespace
}  // namespace aerofit

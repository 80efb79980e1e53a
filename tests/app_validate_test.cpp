// `aerofit validate`, run as a user would (the built binary): the truth databases of
// the shipped range cases are consistent with their data (exit 0); the capsule's
// truth with its pitch damping of the wrong sign is not (exit 1, the worst shot
// named); a tolerance below the noise fails the truth; bad input (no database, a
// database of another reference length, a yaw damping that breaks the case's tie, a
// flight case) is exit 2 with nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/app_run.hpp"
#include "tests/json_reader.hpp"

namespace aerofit {
namespace app_validate_test {

namespace fs = std::filesystem;

using testing::kAerofit;
using testing::Read;
using testing::RunResult;
const fs::path kCases = fs::path(AEROFIT_SOURCE_DIR) / "cases";
const fs::path kCapsuleCase = kCases / "capsule_range/capsule_range.yaml";
const fs::path kCapsuleTruth = kCases / "capsule_range/truth/capsule.aero.yaml";
const fs::path kFinnerCase = kCases / "basic_finner/basic_finner.yaml";
const fs::path kFinnerTruth = kCases / "basic_finner/truth/basic_finner.aero.yaml";

class AppValidate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dir_ = testing::FreshTempDir("aerofit_app_validate"); }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    ASSERT_TRUE(fs::exists(kAerofit)) << "build the aerofit target first: " << kAerofit;
  }

  static std::string Path(const std::string& name) { return (dir_ / name).string(); }

  /// The capsule's truth database with `from` replaced by `to` (once each), in the
  /// suite's directory.
  static std::string EditedTruth(const std::string& name,
                                 const std::vector<std::pair<std::string, std::string>>& edits) {
    std::string text = Read(kCapsuleTruth);
    for (const auto& [from, to] : edits) {
      const std::size_t at = text.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) text.replace(at, from.size(), to);
    }
    std::ofstream(dir_ / name) << text;
    return Path(name);
  }

  /// Runs aerofit with `args` in the suite's directory.
  static RunResult Run(const std::string& args) { return testing::RunAerofit(dir_, args); }

  static std::string Validate(const fs::path& case_path, const std::string& db,
                              const std::string& out_dir, const std::string& extra = "") {
    return "validate '" + case_path.string() + "' --aero '" + db + "' -o " + out_dir + extra;
  }

  // Both outputs are there, whole, and the summary is valid JSON that says `consistent`.
  static void ExpectOutputs(const std::string& out_dir, bool consistent) {
    ASSERT_TRUE(fs::exists(Path(out_dir + "/validate_summary.json")));
    ASSERT_TRUE(fs::exists(Path(out_dir + "/validate_residuals.csv")));
    for (const auto& e : fs::directory_iterator(Path(out_dir)))
      EXPECT_NE(e.path().extension(), ".tmp") << e.path();
    const std::string json = Read(Path(out_dir + "/validate_summary.json"));
    testing::Json parsed;
    std::string error;
    EXPECT_TRUE(testing::JsonParser(json).Parse(&parsed, &error)) << error << "\n"
                                                                  << json.substr(0, 400);
    EXPECT_NE(json.find(std::string("\"consistent\": ") + (consistent ? "true" : "false")),
              std::string::npos);
    EXPECT_NE(json.find("\"tolerance_sigma\": 3"), std::string::npos);
    const std::string csv = Read(Path(out_dir + "/validate_residuals.csv"));
    EXPECT_EQ(csv.rfind("shot,station,line,t_s,channel,measured,simulated,residual,sigma,"
                        "normalized_residual\n",
                        0),
              0u);
  }

  static void ExpectBadInput(const RunResult& r, const std::string& out_dir,
                             const std::string& what) {
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_EQ(r.err.rfind("aerofit: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(fs::exists(Path(out_dir))) << out_dir;
  }

  static inline fs::path dir_;
};

TEST_F(AppValidate, CapsuleTruthIsConsistentWithItsRangeData) {
  const RunResult r = Run(Validate(kCapsuleCase, kCapsuleTruth.string(), "truth"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("the database is consistent with the data"), std::string::npos) << r.out;
  for (const char* shot : {"shot1", "shot2", "shot3", "shot4", "shot5"})
    EXPECT_NE(r.out.find(shot), std::string::npos) << r.out;
  ExpectOutputs("truth", true);
  // Five shots of 101 stations and six channels, one row per station and channel.
  const std::string csv = Read(Path("truth/validate_residuals.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 5 * 101 * 6);
}

TEST_F(AppValidate, WrongSignPitchDampingIsInconsistentAndNamesTheWorstShot) {
  // C_m(q+alpha_dot) and, tied to it, C_n(r-beta_dot) of the wrong sign.
  const std::string wrong = EditedTruth(
      "wrong_sign.aero.yaml",
      {{"[0.30, 0.0, -25.0]", "[-0.30, 0.0, 25.0]"}, {"[0.30, 0.0, -25.0]", "[-0.30, 0.0, 25.0]"}});
  const RunResult r = Run(Validate(kCapsuleCase, wrong, "wrong"));
  ASSERT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("NOT consistent"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("worst shot: shot"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" line "), std::string::npos) << r.out;  // where, in the data file
  EXPECT_NE(r.out.find("FAIL"), std::string::npos) << r.out;
  ExpectOutputs("wrong", false);
  const std::string json = Read(Path("wrong/validate_summary.json"));
  EXPECT_NE(json.find("\"what\": \"shot"), std::string::npos) << json.substr(0, 1200);
  EXPECT_NE(json.find("\"worst\": ["), std::string::npos);
  EXPECT_NE(json.find("\"version\": 2"), std::string::npos);
}

TEST_F(AppValidate, BasicFinnerTruthIsConsistentWithItsRangeData) {
  const RunResult r = Run(Validate(kFinnerCase, kFinnerTruth.string(), "finner"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  ExpectOutputs("finner", true);
}

TEST_F(AppValidate, ToleranceBelowTheNoiseFailsTheTruth) {
  // The RMS of residual/sigma of a consistent database is ~1: below 0.5 nothing passes.
  const RunResult r =
      Run(Validate(kFinnerCase, kFinnerTruth.string(), "tight", " --tolerance 0.5"));
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("NOT consistent"), std::string::npos) << r.out;
  const std::string json = Read(Path("tight/validate_summary.json"));
  EXPECT_NE(json.find("\"tolerance_sigma\": 0.5"), std::string::npos);
}

TEST_F(AppValidate, MissingDatabaseIsBadInputAndWritesNothing) {
  ExpectBadInput(Run(Validate(kCapsuleCase, "no_such.aero.yaml", "missing/deep")), "missing",
                 "no_such.aero.yaml");
}

TEST_F(AppValidate, OtherReferenceLengthIsBadInputNamingTheKey) {
  const std::string other =
      EditedTruth("other_length.aero.yaml", {{"length_m: 0.025 ", "length_m: 0.030 "}});
  const RunResult r = Run(Validate(kCapsuleCase, other, "length"));
  ExpectBadInput(r, "length", "other_length.aero.yaml:10: reference.length_m: ");
}

TEST_F(AppValidate, YawDampingThatBreaksTheTieIsBadInput) {
  // Only C_m(q+alpha_dot) changed: the case ties C_n(r-beta_dot) to it.
  const std::string untied =
      EditedTruth("untied.aero.yaml", {{"[0.30, 0.0, -25.0]", "[-0.30, 0.0, 25.0]"}});
  ExpectBadInput(Run(Validate(kCapsuleCase, untied, "untied")), "untied",
                 "dynamic.C_n_r_minus_beta_dot: ");
}

// A flight case goes to the flight validation (tests/app_validate_flight_long_test.cpp);
// an incomplete one is bad input from the flight-case reader.
TEST_F(AppValidate, IncompleteFlightCaseIsBadInput) {
  std::ofstream(dir_ / "flight.yaml") << "name: a-flight\nflights:\n  - {id: f1, data: f1.csv}\n";
  ExpectBadInput(Run("validate flight.yaml --aero '" + kCapsuleTruth.string() + "' -o flight"),
                 "flight", "flight.yaml:");
}

TEST_F(AppValidate, NonPositiveToleranceIsBadInput) {
  ExpectBadInput(Run(Validate(kCapsuleCase, kCapsuleTruth.string(), "zero", " --tolerance 0")),
                 "zero", "--tolerance");
}

}  // namespace app_validate_test
}  // namespace aerofit

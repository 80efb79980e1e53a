// The Army-Navy Basic Finner case (cases/basic_finner/, docs/basic-finner-case.md),
// run as a user would: `aerofit fit` on the shipped five-shot range data, from a start
// 30-50 % off. Every free coefficient must come back within 3 sigma of its truth (the
// DREV-TM-9703 multiple-fit values at Mach 2.375), with a sigma that is a real number:
// positive and below 10 % of the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "tests/app_run.hpp"
#include "tests/json_reader.hpp"

namespace aerofit {
namespace basic_finner_case_test {

namespace fs = std::filesystem;
using testing::Json;
using testing::JsonParser;
using testing::kAerofit;
using testing::Read;

const fs::path kCase = fs::path(AEROFIT_SOURCE_DIR) / "cases/basic_finner/basic_finner.yaml";

// The truth (cases/basic_finner/truth/basic_finner.aero.yaml) of every free term.
const std::map<std::string, double> kTruth = {
    {"C_A_T[0]", 0.484},                  // C_X0
    {"C_N_T[1]", 10.52},                  // C_N_alpha
    {"C_m0_T[1]", -18.90},                // C_m_alpha
    {"C_m_q_plus_alpha_dot[0]", -307.0},  // C_mq + C_m_alpha_dot
    {"C_lp[0]", -18.3},
};

TEST(BasicFinnerCase, FitRecoversTheDrevValuesWithinThreeSigma) {
  ASSERT_TRUE(fs::exists(kAerofit)) << "build the aerofit target first: " << kAerofit;
  ASSERT_TRUE(fs::exists(kCase)) << kCase;
  const fs::path work = testing::FreshTempDir("aerofit_basic_finner");
  const fs::path out = work / "out";

  const testing::RunResult run =
      testing::RunAerofit(work, "fit '" + kCase.string() + "' -o out --quiet");
  const std::string log = run.out + run.err;
  EXPECT_EQ(run.status, 0) << log;

  const std::string text = Read(out / "fit_summary.json");
  ASSERT_FALSE(text.empty()) << "no fit_summary.json; aerofit said:\n" << log;
  Json summary;
  std::string error;
  ASSERT_TRUE(JsonParser(text).Parse(&summary, &error))
      << "fit_summary.json: invalid JSON: " << error;
  EXPECT_TRUE(fs::exists(out / "fitted.aero.yaml"));
  fs::remove_all(work);

  ASSERT_EQ(summary["converged"].kind, Json::Kind::kBool);
  EXPECT_TRUE(summary["converged"].boolean) << summary["solver"]["termination"].string;
  EXPECT_TRUE(summary["covariance_computed"].boolean);
  // The noise of the data is what the sigma columns say: the reduced chi-square is ~1.
  const double reduced = summary["statistics"]["reduced_chi_square"].number;
  EXPECT_GT(reduced, 0.8);
  EXPECT_LT(reduced, 1.2);

  const Json& parameters = summary["parameters"];
  ASSERT_EQ(parameters.items.size(), kTruth.size());
  for (const Json& p : parameters.items) {
    const std::string& name = p["name"].string;
    SCOPED_TRACE(name);
    const auto truth = kTruth.find(name);
    ASSERT_NE(truth, kTruth.end()) << "unexpected free parameter";
    EXPECT_TRUE(p["determined"].boolean);
    ASSERT_EQ(p["value"].kind, Json::Kind::kNumber);
    ASSERT_EQ(p["sigma"].kind, Json::Kind::kNumber) << "sigma is null: undetermined";
    const double value = p["value"].number, sigma = p["sigma"].number;
    EXPECT_GT(sigma, 0.0);
    EXPECT_LT(sigma, 0.1 * std::abs(truth->second));
    EXPECT_LT(std::abs(value - truth->second), 3.0 * sigma)
        << "fitted " << value << " +- " << sigma << ", truth " << truth->second;
  }
}

}  // namespace basic_finner_case_test
}  // namespace aerofit

// The Basic Finner campaign as one problem with a shared Mach table
// (cases/basic_finner_mach_table, docs/basic-finner-campaign.md, "One Mach table for
// all groups"): the 23 shots flown by `aerofit simulate` with one truth database
// whose coefficients are C1 tables in Mach through Table IX's group values, then one
// 6-DOF multiple fit of all shots freeing 8 coefficients at 8 Mach nodes (64 terms
// and 23 initial states), started from linear theory with no guessed database.
//
// Truth is the database the data were flown with (truth/truth.aero.yaml), read here
// by the database reader, not from the fit. Tolerances: with 64 terms, the largest
// of 64 standard normal deviates exceeds 3 in 16 % of noise draws and 3.5 in 3 %, so
// each term must lie within 3.5 sigma; the fraction within 1 sigma (68 % expected,
// binomial 1-sigma 6 % for 64) must lie in [0.50, 0.85]; the reduced chi-square
// within 4 standard deviations (sqrt(2/dof)) of 1. Labelled long: 17 s in Release.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/fit_case.hpp"
#include "tests/app_run.hpp"
#include "tests/json_reader.hpp"

namespace aerofit {
namespace basic_finner_mach_table_long_test {

namespace fs = std::filesystem;
using testing::Json;
using testing::JsonParser;

const fs::path kDir = fs::path(AEROFIT_SOURCE_DIR) / "cases/basic_finner_mach_table";

TEST(BasicFinnerMachTable, EveryNodeOfTheSharedTableWithinItsSigmas) {
  ASSERT_TRUE(fs::exists(testing::kAerofit)) << testing::kAerofit;
  const testing::ScopedTempDir tmp("aerofit_mach_table");
  const fs::path& work = tmp.path();
  const auto run = testing::RunAerofit(
      work, "fit '" + (kDir / "basic_finner_mach_table.yaml").string() + "' -o out --quiet");
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  Json s;
  std::string error;
  ASSERT_TRUE(JsonParser(testing::Read(work / "out/fit_summary.json")).Parse(&s, &error)) << error;
  EXPECT_TRUE(s["converged"].boolean);
  const double dof = s["statistics"]["dof"].number;
  EXPECT_NEAR(s["statistics"]["reduced_chi_square"].number, 1.0, 4.0 * std::sqrt(2.0 / dof));

  const auto truth = data::ReadAeroDatabase((kDir / "truth" / "truth.aero.yaml").string());
  int terms = 0, within_one = 0;
  for (const Json& p : s["parameters"].items) {
    const std::string name = p["name"].string;
    const dynamics::Curve<double>* c = data::CurveByName(truth, p["coefficient"].string);
    ASSERT_NE(c, nullptr) << name;
    ASSERT_EQ(c->form, dynamics::Curve<double>::Form::kPolynomialMach) << name;
    const auto term = static_cast<std::size_t>(p["term"].number);
    ASSERT_LT(term, c->coefficients.size()) << name;
    ASSERT_EQ(p["sigma"].kind, Json::Kind::kNumber) << name << ": no sigma";
    const double z = (p["value"].number - c->coefficients[term]) / p["sigma"].number;
    EXPECT_LT(std::abs(z), 3.5) << name << " = " << p["value"].number << " +- " << p["sigma"].number
                                << ", truth " << c->coefficients[term];
    ++terms;
    within_one += std::abs(z) < 1.0 ? 1 : 0;
  }
  ASSERT_EQ(terms, 64);
  const double fraction = static_cast<double>(within_one) / terms;
  EXPECT_GE(fraction, 0.50);
  EXPECT_LE(fraction, 0.85);
}

}  // namespace basic_finner_mach_table_long_test
}  // namespace aerofit

// The reports of a range campaign (docs/report.md, "What a campaign's reports
// show"), run as a user would on cases/basic_finner_campaign: `aerofit lintheory
// --report` (one row per shot, Table VII's shape) and `aerofit fit --report` on the
// grouped case (one row per Mach group, Table IX's shape, and every group's own fit
// page, linked). Each table holds the numbers of lintheory.json / groups.json
// exactly (value and 1-sigma), every figure the page names exists, and with
// Chromium the page renders; `aerofit report` rebuilds both from the files alone.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/report_page.hpp"

namespace aerofit {
namespace report_campaign_long_test {

namespace fs = std::filesystem;
using testing::Json;
using namespace testing::report;

const fs::path kCase =
    fs::path(AEROFIT_SOURCE_DIR) / "cases" / "basic_finner_campaign" / "basic_finner_campaign.yaml";

class CampaignReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("aerofit_report_campaign_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kAerofit)) << "build the aerofit target first: " << kAerofit;
    if (!HaveMatplotlib()) GTEST_SKIP() << NoMatplotlib();
  }
  // An estimate's value and sigma in the page equal the JSON's (null for null).
  static void ExpectEstimate(const std::map<std::string, std::string>& value,
                             const std::map<std::string, std::string>& sigma,
                             const std::string& field, const Json& e, const std::string& row) {
    ASSERT_TRUE(value.count(field)) << row << " " << field << " is not in the table";
    if ((e["value"].kind == Json::Kind::kNull)) {
      EXPECT_EQ(value.at(field), "null") << row << " " << field;
    } else {
      EXPECT_EQ(Number(value.at(field)), e["value"].number) << row << " " << field;
    }
    if ((e["sigma"].kind == Json::Kind::kNull)) {
      EXPECT_EQ(sigma.at(field), "null") << row << " " << field;
    } else {
      EXPECT_EQ(Number(sigma.at(field)), e["sigma"].number) << row << " " << field;
    }
  }
  static inline fs::path dir_;
};

TEST_F(CampaignReport, LinearTheoryPageHoldsEveryShotsEstimates) {
  const RunResult r = RunAerofit(dir_, "lintheory '" + kCase.string() + "' -o lt --report --quiet");
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_EQ(FigureNames(dir_ / "lt"),
            (std::vector<std::string>{"lintheory_arms.png", "lintheory_quality.png",
                                      "lintheory_vs_mach.png"}));
  const Json j = ReadJson(dir_ / "lt" / "lintheory.json");
  const std::string html = Read(dir_ / "lt" / "report.html");
  const auto value = Cells(html), sigma = Cells(html, "data-sigma");
  ASSERT_EQ(j["shots"].items.size(), 23u);
  for (const Json& s : j["shots"].items) {
    const std::string id = s["id"].string;
    ASSERT_TRUE(value.count(id)) << id << " is not in the table";
    for (const char* f :
         {"C_D", "C_N_alpha", "C_m_alpha", "C_m_q_plus_alpha_dot", "C_n_p_alpha", "C_lp", "S_g"})
      ExpectEstimate(value.at(id), sigma.at(id), f, s[f], id);
  }
  if (HaveChromium()) RenderAndCheck(dir_ / "lt");
  // Rebuilt from the files alone.
  fs::remove_all(dir_ / "lt" / "report");
  fs::remove(dir_ / "lt" / "report.html");
  const RunResult again = RunAerofit(dir_, "report lt --quiet");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(Read(dir_ / "lt" / "report.html").find("lintheory-table"), std::string::npos);
}

TEST_F(CampaignReport, GroupPageHoldsTableIXAndLinksEveryGroupsFitPage) {
  const RunResult r = RunAerofit(dir_, "fit '" + kCase.string() + "' -o groups --report --quiet");
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_EQ(FigureNames(dir_ / "groups"),
            (std::vector<std::string>{"groups_chi_square.png", "groups_residual_rms.png",
                                      "groups_vs_mach.png"}));
  const Json j = ReadJson(dir_ / "groups" / "groups.json");
  const std::string html = Read(dir_ / "groups" / "report.html");
  const auto value = Cells(html), sigma = Cells(html, "data-sigma");
  ASSERT_EQ(j["groups"].items.size(), 8u);
  for (const Json& g : j["groups"].items) {
    const std::string name = g["group"].string;
    ASSERT_TRUE(value.count(name)) << name << " is not in the table";
    EXPECT_EQ(Number(value.at(name).at("mach")), g["mach"].number) << name;
    ASSERT_FALSE(g["parameters"].items.empty());
    for (const Json& p : g["parameters"].items)
      ExpectEstimate(value.at(name), sigma.at(name), p["name"].string, p, name);
    // The group's own fit page, with its pitch-yaw figures, linked from the table.
    const std::string folder = g["folder"].string;
    EXPECT_TRUE(fs::exists(dir_ / "groups" / folder / "report.html")) << folder;
    EXPECT_NE(html.find("href=\"" + folder + "/report.html\""), std::string::npos) << folder;
    EXPECT_TRUE(fs::exists(dir_ / "groups" / folder /
                           ("fit_trajectory_" + g["shots"].items[0].string + ".csv")))
        << folder;
  }
  if (HaveChromium()) RenderAndCheck(dir_ / "groups");
}

}  // namespace report_campaign_long_test
}  // namespace aerofit

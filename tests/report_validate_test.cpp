// The report of `aerofit validate --report` and `aerofit report` on a validation
// (docs/report.md), for a range case and a flight case, run as a user would:
// cases/capsule_range against its truth with the pitch damping of the wrong sign
// (every shot fails, some channels pass), and the first 8 s of
// cases/capsule_descent against its truth (consistent). Each page renders in
// headless Chromium (it loads, every figure it names exists, decodes and is not
// blank), its pass/fail table and its worst residuals hold the numbers and verdicts
// of validate_summary.json exactly, and it rebuilds from the run's files alone.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/report_page.hpp"

namespace aerofit {
namespace report_validate_test {

namespace fs = std::filesystem;
using testing::Json;
using namespace testing::report;

const fs::path kCases = fs::path(AEROFIT_SOURCE_DIR) / "cases";

class ValidateReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("aerofit_report_validate_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    have_matplotlib_ = HaveMatplotlib();
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kAerofit)) << "build the aerofit target first: " << kAerofit;
    if (!have_matplotlib_) GTEST_SKIP() << NoMatplotlib();
  }
  static fs::path Path(const std::string& name) { return dir_ / name; }

  /// The range validation, once: exit 1 (not consistent), with the report.
  static const RunResult& Range() {
    static const RunResult r = [] {
      std::string db = Read(kCases / "capsule_range" / "truth" / "capsule.aero.yaml");
      const std::string from = "[0.30, 0.0, -25.0]", to = "[-0.30, 0.0, 25.0]";
      for (std::size_t at; (at = db.find(from)) != std::string::npos;)
        db.replace(at, from.size(), to);
      std::ofstream(Path("wrong_sign.aero.yaml")) << db;
      return RunAerofit(dir_, "validate '" +
                                  (kCases / "capsule_range" / "capsule_range.yaml").string() +
                                  "' --aero wrong_sign.aero.yaml -o range --report");
    }();
    return r;
  }
  /// The flight validation, once: exit 0 (consistent), with the report.
  static const RunResult& Flight() {
    static const RunResult r = [] {
      const fs::path c = ShortDescentCase(Path("case"), 8, 4);
      return RunAerofit(dir_, "validate '" + c.string() + "' --aero '" +
                                  (Path("case") / "truth" / "capsule_descent.aero.yaml").string() +
                                  "' -o flight --report");
    }();
    return r;
  }

  /// The pass/fail table and the worst residuals of the page against the summary.
  static void CheckTables(const std::string& dom, const Json& s, const std::string& units,
                          const std::string& worst_key) {
    const auto values = Cells(dom), consistent = Cells(dom, "data-consistent");
    int passed = 0, failed = 0;
    for (const Json& u : s[units].items) {
      const std::string id = u["id"].string;
      ASSERT_TRUE(values.count(id)) << id << " is not in the pass/fail table";
      EXPECT_EQ(values.at(id).at("consistent"), u["consistent"].boolean ? "true" : "false") << id;
      for (const auto& [channel, c] : u["channels"].members) {
        const std::string field = "rms_normalized." + channel;
        ASSERT_TRUE(values.at(id).count(field)) << id << " " << channel;
        if (c["count"].number == 0) {
          EXPECT_EQ(values.at(id).at(field), "null") << id << " " << channel;
          continue;
        }
        EXPECT_EQ(Number(values.at(id).at(field)), c["rms_normalized"].number)
            << id << " " << channel;
        const bool ok = c["consistent"].boolean;
        EXPECT_EQ(consistent.at(id).at(field), ok ? "true" : "false") << id << " " << channel;
        (ok ? passed : failed)++;
      }
    }
    EXPECT_GT(passed + failed, 0);
    const auto& worst = s[worst_key].items;
    ASSERT_FALSE(worst.empty());
    for (std::size_t i = 0; i < worst.size(); ++i) {
      const std::string row = "worst[" + std::to_string(i) + "]";
      ASSERT_TRUE(values.count(row)) << row << " is not in the worst-residual table";
      const auto& cells = values.at(row);
      EXPECT_EQ(Number(cells.at("normalized_residual")), worst[i]["normalized_residual"].number)
          << row;
      EXPECT_EQ(Number(cells.at("line")), worst[i]["line"].number) << row;
      EXPECT_EQ(Number(cells.at("t_s")), worst[i]["t_s"].number) << row;
      EXPECT_EQ(cells.at("channel"), worst[i]["channel"].string) << row;
      if (worst[i].Has("station")) {
        EXPECT_EQ(Number(cells.at("station")), worst[i]["station"].number) << row;
      }
    }
    EXPECT_FALSE(values.count("worst[" + std::to_string(worst.size()) + "]"));
    const auto& page = values.at("");
    EXPECT_EQ(page.at("consistent"), s["consistent"].boolean ? "true" : "false");
    EXPECT_EQ(Number(page.at("tolerance_sigma")), s["tolerance_sigma"].number);
  }

  static inline fs::path dir_;
  static inline bool have_matplotlib_ = false;
};

TEST_F(ValidateReport, RangeCaseRendersWithTheSummarysVerdicts) {
  const RunResult& r = Range();
  ASSERT_EQ(r.status, 1) << r.err << r.out;  // not consistent, the report written
  EXPECT_NE(r.out.find("range/report.html"), std::string::npos) << r.out;
  EXPECT_EQ(FigureNames(Path("range")),
            (std::vector<std::string>{"departure.png", "rms.png", "worst_channel.png"}));
  const Json s = ReadJson(Path("range/validate_summary.json"));
  ASSERT_FALSE(s["consistent"].boolean);
  const std::string html = Read(Path("range/report.html"));
  EXPECT_NE(html.find("NOT consistent"), std::string::npos);
  // The worst channel drawn is the largest RMS(residual/sigma) of the summary.
  double worst_rms = -1;
  std::string worst_unit, worst_channel;
  for (const Json& u : s["shots"].items)
    for (const auto& [channel, c] : u["channels"].members)
      if (c["count"].number > 0 && c["rms_normalized"].number > worst_rms) {
        worst_rms = c["rms_normalized"].number;
        worst_unit = u["id"].string;
        worst_channel = channel;
      }
  ASSERT_GE(worst_rms, 0.0);
  EXPECT_NE(html.find("data-unit=\"" + worst_unit + "\" data-channel=\"" + worst_channel + "\""),
            std::string::npos)
      << worst_unit << " " << worst_channel;
  if (!HaveChromium()) GTEST_SKIP() << NoChromium();
  CheckTables(RenderAndCheck(Path("range")), s, "shots", "worst");
}

TEST_F(ValidateReport, FlightCaseRendersWithTheSummarysVerdicts) {
  const RunResult& r = Flight();
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_EQ(FigureNames(Path("flight")),
            (std::vector<std::string>{"departure.png", "rms.png", "worst_channel.png"}));
  const Json s = ReadJson(Path("flight/validate_summary.json"));
  ASSERT_TRUE(s["consistent"].boolean);
  ASSERT_EQ(s["worst"].items.size(), 10u);
  for (std::size_t i = 1; i < s["worst"].items.size(); ++i)
    EXPECT_GE(std::abs(s["worst"].items[i - 1]["normalized_residual"].number),
              std::abs(s["worst"].items[i]["normalized_residual"].number));
  // The case estimates gyro and accelerometer biases: the summary carries them.
  const Json& f = s["flights"].items.at(0);
  ASSERT_TRUE(f.Has("gyro_bias_rad_s") && f.Has("accelerometer_bias_m_s2"));
  if (!HaveChromium()) GTEST_SKIP() << NoChromium();
  const std::string dom = RenderAndCheck(Path("flight"));
  CheckTables(dom, s, "flights", "worst");
  // The bias table holds the summary's numbers exactly (SI in data-value).
  const auto cells = Cells(dom);
  const std::string id = f["id"].string;
  for (const std::string key : {"gyro_bias_rad_s", "accelerometer_bias_m_s2"}) {
    const std::string sigma_key =
        key == "gyro_bias_rad_s" ? "gyro_bias_sigma_rad_s" : "accelerometer_bias_sigma_m_s2";
    for (int i = 0; i < 3; ++i) {
      const std::string row = id + "." + key + "[" + std::to_string(i) + "]";
      ASSERT_TRUE(cells.count(row)) << row << " is not in the bias table";
      EXPECT_EQ(Number(cells.at(row).at("value")), f[key].items[i].number) << row;
      EXPECT_EQ(Number(cells.at(row).at("sigma")), f[sigma_key].items[i].number) << row;
    }
  }
  ASSERT_TRUE(cells.count(id + ".density_scale"));
  EXPECT_EQ(Number(cells.at(id + ".density_scale").at("value")), f["density_scale"].number);
}

TEST_F(ValidateReport, RebuildsFromTheRunsFilesAlone) {
  ASSERT_EQ(Range().status, 1) << Range().err;
  fs::remove_all(Path("rebuild"));
  fs::copy(Path("range"), Path("rebuild"), fs::copy_options::recursive);
  fs::remove_all(Path("rebuild/report"));
  fs::remove(Path("rebuild/report.html"));
  RunResult r = RunAerofit(dir_, "report rebuild --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(FigureNames(Path("rebuild")), FigureNames(Path("range")));

  const std::string old_page = Read(Path("rebuild/report.html"));
  fs::rename(Path("rebuild/validate_residuals.csv"), Path("residuals.csv"));
  r = RunAerofit(dir_, "report rebuild");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("rebuild/validate_residuals.csv: no such file"), std::string::npos) << r.err;
  fs::rename(Path("residuals.csv"), Path("rebuild/validate_residuals.csv"));
  // The files below are changed by hand: without its manifest the folder is a
  // hand-made set, read file by file (with it, each change is a mix, refused first).
  fs::remove(Path("rebuild/validate_manifest.json"));
  const std::string summary = Read(Path("rebuild/validate_summary.json"));
  std::string bad = summary;
  bad.replace(bad.find("\"kind\": \"range\""), 15, "\"kind\": \"rangy\"");
  std::ofstream(Path("rebuild/validate_summary.json")) << bad;
  r = RunAerofit(dir_, "report rebuild");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("rebuild/validate_summary.json: kind: expected range or flight"),
            std::string::npos)
      << r.err;
  std::ofstream(Path("rebuild/validate_summary.json")) << summary;
  EXPECT_EQ(Read(Path("rebuild/report.html")), old_page);
  for (const auto& e : fs::directory_iterator(Path("rebuild")))
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
}

}  // namespace report_validate_test
}  // namespace aerofit

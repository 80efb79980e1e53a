// Issue 14, items 2-4: a failed number is never shown as a number, the report makes
// its page from any run's files, and flags and numbers agree. Run as a user would:
//  - a fit whose range data hold one x_m of 1e308: no evaluation succeeds; the
//    summary says which shot, station and channel and why, the costs and the
//    chi-square are null with their reasons, no sigma without a covariance, the
//    message says "not computed", and `aerofit report` makes the page (exit 0);
//  - a reconstruction stopped by max_iterations 2 (cases/capsule_descent cut to
//    its first 4 s): covariance_computed false, its reason, every sigma null, the
//    trajectory's sigma cells empty, and the report page made.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/app_run.hpp"
#include "tests/json_reader.hpp"

namespace aerofit {
namespace app_failed_numbers_test {

namespace fs = std::filesystem;
using testing::Json;
using testing::JsonParser;
using testing::Read;
using testing::RunAerofit;
using testing::RunResult;

const fs::path kSource = AEROFIT_SOURCE_DIR;

Json ParseFile(const fs::path& p) {
  Json j;
  std::string error;
  EXPECT_TRUE(JsonParser(Read(p)).Parse(&j, &error)) << p << ": " << error;
  return j;
}

void Write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

bool IsNull(const Json& j) { return j.kind == Json::Kind::kNull; }
// The key is there (operator[] gives null for a missing key too) and null.
bool NullAt(const Json& j, const std::string& key) { return j.Has(key) && IsNull(j[key]); }

// The first `stations` stations of cases/capsule_range/shotN.csv (its two comment
// and header lines kept).
std::string ShotData(int n, int stations) {
  const auto lines =
      Lines(Read(kSource / "cases" / "capsule_range" / ("shot" + std::to_string(n) + ".csv")));
  std::string s;
  for (int i = 0; i < 2 + stations && i < static_cast<int>(lines.size()); ++i) s += lines[i] + "\n";
  return s;
}

// ---------------------------------------------------------------------------
// A fit whose every evaluation fails.

class AppFailedFit : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testing::FreshTempDir("aerofit_failed_fit");
    fs::copy_file(kSource / "cases" / "capsule_range" / "start.aero.yaml",
                  dir_ / "start.aero.yaml");
    Write(dir_ / "shot1.csv", ShotData(1, 25));
    // shot2, station 7 (line 9 of its file): x_m = 1e308.
    auto lines = Lines(ShotData(2, 25));
    auto cells = Cells(lines.at(8));
    cells.at(3) = "1e308";
    std::string row;
    for (std::size_t k = 0; k < cells.size(); ++k) row += (k ? "," : "") + cells[k];
    lines.at(8) = row;
    std::string shot2;
    for (const auto& l : lines) shot2 += l + "\n";
    Write(dir_ / "shot2.csv", shot2);
    std::string yaml = Read(kSource / "cases" / "capsule_range" / "capsule_range.yaml");
    yaml = yaml.substr(0, yaml.find("shots:")) +
           "shots:\n  - {id: shot1, data: shot1.csv}\n  - {id: shot2, data: shot2.csv}\n";
    Write(dir_ / "case.yaml", yaml);
    fit_ = RunAerofit(dir_, "fit case.yaml -o out --quiet");
    report_ = RunAerofit(dir_, "report out");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
  static RunResult fit_, report_;
};
fs::path AppFailedFit::dir_;
RunResult AppFailedFit::fit_, AppFailedFit::report_;

TEST_F(AppFailedFit, MessageSaysWhichShotAndWhyAndNoNegativeNumbers) {
  EXPECT_EQ(fit_.status, 1) << fit_.err;
  // The short arcs of the first stages do not reach station 7: they iterate.
  EXPECT_NE(fit_.err.find("did not converge after "), std::string::npos) << fit_.err;
  EXPECT_NE(fit_.err.find("shot shot2 station 7 (line 9) x_m"), std::string::npos) << fit_.err;
  EXPECT_NE(fit_.err.find("not finite"), std::string::npos) << fit_.err;
  EXPECT_NE(fit_.err.find("last cost not computed: no evaluation succeeded"), std::string::npos)
      << fit_.err;
  EXPECT_EQ(fit_.err.find("-1"), std::string::npos) << fit_.err;
}

TEST_F(AppFailedFit, SummaryHasNullsWithReasons) {
  const Json s = ParseFile(dir_ / "out" / "fit_summary.json");
  EXPECT_FALSE(s["converged"].boolean);
  EXPECT_FALSE(s["covariance_computed"].boolean);
  EXPECT_EQ(s["covariance_not_computed"].kind, Json::Kind::kString);
  EXPECT_NE(s["failure"].string.find("shot shot2 station 7 (line 9) x_m"), std::string::npos)
      << s["failure"].string;
  const Json& solver = s["solver"];
  EXPECT_GE(solver["iterations"].number, 0);
  EXPECT_TRUE(NullAt(solver, "initial_cost"));
  EXPECT_TRUE(NullAt(solver, "final_cost"));
  EXPECT_NE(solver["cost_not_computed"].string.find("no evaluation succeeded"), std::string::npos);
  const Json& st = s["statistics"];
  EXPECT_TRUE(NullAt(st, "chi_square"));
  EXPECT_TRUE(NullAt(st, "reduced_chi_square"));
  EXPECT_TRUE(NullAt(st, "dof"));
  EXPECT_NE(st["not_computed"].string.find("shot2"), std::string::npos);
  EXPECT_EQ(st["measurements"].number, 2 * 25 * 6);  // what the data hold
  // No sigma without a covariance; the values reached are there.
  for (const auto& p : s["parameters"].items) {
    EXPECT_TRUE(NullAt(p, "sigma")) << p["name"].string;
    EXPECT_EQ(p["value"].kind, Json::Kind::kNumber) << p["name"].string;
  }
  for (const auto& shot : s["shots"].items)
    for (const auto& [name, sigma] : shot["state_sigmas"].members)
      EXPECT_TRUE(IsNull(sigma)) << shot["id"].string << " " << name;
  EXPECT_TRUE(NullAt(s["shots"].items.at(0), "failure"));
  EXPECT_EQ(s["shots"].items.at(0)["stations_evaluated"].number, 25);
  EXPECT_NE(s["shots"].items.at(1)["failure"].string.find("station 7"), std::string::npos);
}

TEST_F(AppFailedFit, ResidualsHoldWhatWasEvaluated) {
  const auto lines = Lines(Read(dir_ / "out" / "residuals.csv"));
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.size(), 1u + 2 * 25 * 6);  // both shots were flown at the start
  bool found = false;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto c = Cells(lines[i]);
    ASSERT_EQ(c.size(), 10u) << lines[i];
    if (c[0] == "shot2" && c[1] == "7" && c[4] == "x_m") {
      found = true;
      EXPECT_EQ(c[9], "") << "the normalised residual is not finite: empty";
    }
  }
  EXPECT_TRUE(found);
}

TEST_F(AppFailedFit, ReportIsMadeAndSaysWhatIsNotComputed) {
  EXPECT_EQ(report_.status, 0) << report_.err;
  const std::string page = Read(dir_ / "out" / "report.html");
  EXPECT_NE(page.find("not computed: no evaluation succeeded"), std::string::npos);
  EXPECT_NE(page.find("data-failure=\"shot2\""), std::string::npos);
  EXPECT_NE(page.find("station 7 (line 9) x_m"), std::string::npos);
}

TEST_F(AppFailedFit, ReportOfAResidualFileWithOnlyItsHeader) {
  // A fit in which no shot could be flown writes only the header.
  const fs::path run = dir_ / "header_only";
  fs::create_directories(run);
  fs::copy_file(dir_ / "out" / "fit_summary.json", run / "fit_summary.json");
  Write(run / "residuals.csv",
        "shot,station,line,t_s,channel,measured,simulated,residual,sigma,normalized_residual\n");
  const RunResult r = RunAerofit(dir_, "report header_only");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(run / "report.html"));
}

TEST_F(AppFailedFit, IntegrationThatStopsSaysWhereAndWhy) {
  // The same shots (without the 1e308) with 3 integration steps allowed: no shot
  // reaches its second station; --report still makes the page.
  const fs::path run = dir_ / "steps";
  fs::create_directories(run);
  fs::copy_file(dir_ / "start.aero.yaml", run / "start.aero.yaml");
  fs::copy_file(dir_ / "shot1.csv", run / "shot1.csv");
  std::string yaml = Read(dir_ / "case.yaml");
  const std::string tol = "  absolute_tolerance: 1.0e-12\n";
  ASSERT_NE(yaml.find(tol), std::string::npos);
  yaml.replace(yaml.find(tol), tol.size(), tol + "  max_steps: 3\n");
  yaml = yaml.substr(0, yaml.find("shots:")) + "shots:\n  - {id: shot1, data: shot1.csv}\n";
  Write(run / "case.yaml", yaml);
  const RunResult r = RunAerofit(run, "fit case.yaml -o out --quiet --report");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("shot shot1: the integration stopped at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("before station 2 (line 4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("too many steps"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("after 0 iterations"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("-1"), std::string::npos) << r.err;
  const Json s = ParseFile(run / "out" / "fit_summary.json");
  EXPECT_NE(s["shots"].items.at(0)["failure"].string.find("too many steps"), std::string::npos);
  EXPECT_EQ(s["shots"].items.at(0)["stations_evaluated"].number, 1);
  EXPECT_TRUE(NullAt(s["statistics"], "chi_square"));
  EXPECT_TRUE(NullAt(s["solver"], "final_cost"));
  // The rows of what was evaluated: the first station only.
  EXPECT_EQ(Lines(Read(run / "out" / "residuals.csv")).size(), 1u + 6);
  const std::string page = Read(run / "out" / "report.html");
  EXPECT_NE(page.find("data-failure=\"shot1\""), std::string::npos);
}

// ---------------------------------------------------------------------------
// A reconstruction stopped by max_iterations.

class AppStoppedReconstruction : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testing::FreshTempDir("aerofit_stopped_reconstruction");
    const fs::path from = kSource / "cases" / "capsule_descent";
    for (const auto& e : fs::directory_iterator(from))
      if (e.is_regular_file() && e.path().filename().string().rfind("start.", 0) == 0)
        fs::copy_file(e.path(), dir_ / e.path().filename());
    // The first 4 s of the data (comment lines, header, 401 rows).
    std::string data;
    int rows = 0;
    for (const auto& l : Lines(Read(from / "descent.csv"))) {
      const bool row = !l.empty() && l[0] != '#' && l[0] != 't';
      if (row && ++rows > 401) break;
      data += l + "\n";
    }
    Write(dir_ / "descent.csv", data);
    std::string yaml = Read(from / "capsule_descent.yaml");
    auto replace = [&yaml](const std::string& a, const std::string& b) {
      const auto at = yaml.find(a);
      ASSERT_NE(at, std::string::npos) << a;
      yaml.replace(at, a.size(), b);
    };
    replace("segments: {count: 20}", "segments: {count: 2}");
    replace("max_iterations: 100", "max_iterations: 2");
    Write(dir_ / "case.yaml", yaml);
    run_ = RunAerofit(dir_, "reconstruct case.yaml -o out --report");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
  static RunResult run_;
};
fs::path AppStoppedReconstruction::dir_;
RunResult AppStoppedReconstruction::run_;

TEST_F(AppStoppedReconstruction, NoSigmaWithoutCovariance) {
  EXPECT_EQ(run_.status, 1) << run_.err;
  EXPECT_NE(run_.err.find("did not converge after 2 iterations"), std::string::npos) << run_.err;
  EXPECT_NE(run_.out.find("sigmas not computed: the reconstruction did not converge"),
            std::string::npos)
      << run_.out;
  EXPECT_EQ(run_.out.find("nan"), std::string::npos) << run_.out;
  const Json s = ParseFile(dir_ / "out" / "reconstruct_summary.json");
  EXPECT_FALSE(s["converged"].boolean);
  EXPECT_FALSE(s["covariance_computed"].boolean);
  EXPECT_EQ(s["covariance_not_computed"].string, "the reconstruction did not converge");
  ASSERT_FALSE(s["parameters"].items.empty());
  for (const auto& p : s["parameters"].items) EXPECT_TRUE(NullAt(p, "sigma")) << p["name"].string;
  for (const auto& f : s["flights"].items)
    for (const char* key : {"gyro_bias_sigma_rad_s", "accelerometer_bias_sigma_m_s2"})
      for (const auto& v : f[key].items) EXPECT_TRUE(IsNull(v)) << key;
  const auto& m = s["correlation"]["matrix"].items;
  for (std::size_t i = 0; i < m.size(); ++i)
    for (std::size_t j = 0; j < m[i].items.size(); ++j)
      if (i != j) {
        EXPECT_TRUE(IsNull(m[i].items[j])) << i << "," << j;
      }
}

TEST_F(AppStoppedReconstruction, TrajectorySigmaCellsAreEmpty) {
  const auto lines = Lines(Read(dir_ / "out" / "trajectory_descent.csv"));
  ASSERT_GT(lines.size(), 100u);
  const auto header = Cells(lines[0]);
  int sigma_columns = 0;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c].find("sigma") == std::string::npos) continue;
    ++sigma_columns;
    for (std::size_t i = 1; i < lines.size(); ++i)
      ASSERT_EQ(Cells(lines[i]).at(c), "") << header[c] << " row " << i;
  }
  EXPECT_EQ(sigma_columns, 5);
}

TEST_F(AppStoppedReconstruction, ReportIsMade) {
  const std::string page = Read(dir_ / "out" / "report.html");
  EXPECT_FALSE(page.empty()) << run_.err;
  EXPECT_NE(page.find("no: the reconstruction did not converge"), std::string::npos);
  const RunResult r = RunAerofit(dir_, "report out --quiet");
  EXPECT_EQ(r.status, 0) << r.err;
}

}  // namespace app_failed_numbers_test
}  // namespace aerofit

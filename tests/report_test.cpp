// `aerofit report`, `aerofit fit --report`, `aerofit replay --report` and `aerofit
// disperse --report`, run as a user would on the default case (cases/capsule_range):
// the trajectory files the fit writes for the report, the page and its figures, the
// page rendered by headless Chromium (it loads, every figure it names exists,
// decodes and is not blank, its parameter table holds the numbers of
// fit_summary.json, the disperse page's tables those of disperse_summary.json), a
// rebuild from the run's files alone, and the bad-input paths (one line, the right
// exit status, the previous report left as it was).
//
// The figures need /usr/bin/python3 with python3-matplotlib, and the rendering
// check /usr/bin/chromium (Debian packages, .ci/install-deps): without them those
// tests are skipped, saying why.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/report_page.hpp"

namespace aerofit {
namespace report_test {

namespace fs = std::filesystem;
using testing::Json;
using namespace testing::report;

const std::string kCase = AEROFIT_SOURCE_DIR "/cases/capsule_range/capsule_range.yaml";
const std::vector<std::string> kShots = {"shot1", "shot2", "shot3", "shot4", "shot5"};
// Every station interval of the trajectory file is cut in this many samples.
constexpr int kSubdivisions = 10;
// The data's angle noise (cases/capsule_range: 0.1 deg): the measured alpha and beta
// differ from the fitted ones by about that.
constexpr double kAngleNoise_deg = 0.1;

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

// A CSV as columns of text cells.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int Column(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return static_cast<int>(k);
    return -1;
  }
};

Table ReadTable(const fs::path& p) {
  Table t;
  const std::vector<std::string> lines = Lines(Read(p));
  if (lines.empty()) return t;
  t.header = Split(lines[0]);
  for (std::size_t k = 1; k < lines.size(); ++k) t.rows.push_back(Split(lines[k]));
  return t;
}

class Report : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testing::FreshTempDir("aerofit_report_test");
    have_matplotlib_ = HaveMatplotlib();
    have_chromium_ = HaveChromium();
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    ASSERT_TRUE(fs::exists(kAerofit)) << "build the aerofit target first: " << kAerofit;
  }

  static fs::path Path(const std::string& name) { return dir_ / name; }

  /// Runs aerofit with `args` in the suite's directory, `env` before it.
  static RunResult Run(const std::string& args, const std::string& env = "") {
    return RunAerofit(dir_, args, env);
  }

  /// The default case fitted into ./fit (with --report when matplotlib is there),
  /// once per test program.
  static const RunResult& Fit() {
    static const RunResult r =
        Run("fit '" + kCase + "' -o fit --quiet" + (have_matplotlib_ ? " --report" : ""));
    return r;
  }
  /// Its replay into ./replay, likewise.
  static const RunResult& Replay() {
    static const RunResult r = Run("replay '" + kCase + "' --aero fit/fitted.aero.yaml -o replay" +
                                   (have_matplotlib_ ? " --report" : ""));
    return r;
  }
  /// A Monte Carlo study of the fit into ./disperse (40 samples), likewise.
  static const RunResult& Disperse() {
    static const RunResult r = [] {
      if (Fit().status != 0) return Fit();
      return Run("disperse '" + kCase + "' --from fit -o disperse --samples 40" +
                 (have_matplotlib_ ? " --report" : ""));
    }();
    return r;
  }

  static inline fs::path dir_;
  static inline bool have_matplotlib_ = false, have_chromium_ = false;
};

// The fit's trajectory files, the report's figures, a rebuild from the run's files
// alone, and bad input on a copy of the run.
TEST_F(Report, FitWritesTrajectoriesAndAReport) {
  const RunResult& fit = Fit();
  ASSERT_EQ(fit.status, 0) << fit.err << fit.out;
  for (const std::string& shot : kShots) {
    const Table traj = ReadTable(Path("fit/fit_trajectory_" + shot + ".csv"));
    const Table st = ReadTable(Path("fit/fit_stations_" + shot + ".csv"));
    ASSERT_EQ(st.rows.size(), 101u) << shot;  // stations every 2 m to 200 m
    EXPECT_EQ(traj.rows.size(), (st.rows.size() - 1) * kSubdivisions + 1) << shot;
    for (const char* c :
         {"t_s", "station", "x_m", "vx_planet_m_s", "mach", "alpha_deg", "beta_deg", "alpha_t_deg"})
      ASSERT_GE(traj.Column(c), 0) << shot << ": trajectory column " << c;
    // Every station is sampled in the trajectory, at its time.
    const int tc = traj.Column("t_s"), sc = traj.Column("station");
    std::size_t stations = 0;
    for (const auto& row : traj.rows)
      if (!row[sc].empty() && stations < st.rows.size()) {
        const auto& s = st.rows[stations++];
        EXPECT_EQ(row[sc], s[st.Column("station")]);
        EXPECT_EQ(row[tc], s[st.Column("t_s")]);
      }
    EXPECT_EQ(stations, st.rows.size());
    // The measured wind angles are within the angle noise of the fitted ones.
    double sum = 0.0, worst = 0.0;
    int n = 0;
    for (const auto& row : st.rows) {
      EXPECT_EQ(row[st.Column("phi_measured")], "1");
      for (const std::string a : {"alpha", "beta", "alpha_t"}) {
        const double m = std::stod(row[st.Column("measured_" + a + "_deg")]);
        const double s = std::stod(row[st.Column("simulated_" + a + "_deg")]);
        sum += (m - s) * (m - s);
        worst = std::max(worst, std::abs(m - s));
        ++n;
      }
    }
    EXPECT_LT(std::sqrt(sum / n), 2 * kAngleNoise_deg) << shot;
    EXPECT_LT(worst, 7 * kAngleNoise_deg) << shot;
  }
  const Json summary = ReadJson(Path("fit/fit_summary.json"));
  for (const Json& p : summary["parameters"].items) {
    EXPECT_FALSE(p["argument"].string.empty()) << p["name"].string;
    EXPECT_FALSE(p["form"].string.empty()) << p["name"].string;
  }
  if (!have_matplotlib_) GTEST_SKIP() << NoMatplotlib();

  ASSERT_TRUE(fs::exists(Path("fit/report.html")));
  for (const std::string f :
       {"pitch_yaw.png", "alpha_t.png", "correlation.png", "curve_C_A_T.png", "curve_C_N_T.png",
        "curve_C_m0_T.png", "curve_C_m_q_plus_alpha_dot.png", "curve_C_lp.png"})
    EXPECT_TRUE(fs::exists(Path("fit/report/" + f))) << f;
  for (const std::string& shot : kShots)
    EXPECT_TRUE(fs::exists(Path("fit/report/residuals_" + shot + ".png"))) << shot;
  const std::string html = Read(Path("fit/report.html"));
  // The default case's one highly correlated pair is named; it has no outliers.
  EXPECT_NE(html.find("C_m_q_plus_alpha_dot[0] and C_m_q_plus_alpha_dot[2]"), std::string::npos);
  EXPECT_NE(html.find("outliers-none"), std::string::npos);
  for (const auto& e : fs::directory_iterator(Path("fit")))  // nothing temporary left
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();

  // Rebuilt from the run's files alone, into a copy without the report.
  fs::copy(Path("fit"), Path("rebuild"), fs::copy_options::recursive);
  fs::remove_all(Path("rebuild/report"));
  fs::remove(Path("rebuild/report.html"));
  RunResult r = Run("report rebuild");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("rebuild/report.html"), std::string::npos) << r.out;
  std::set<std::string> before, after;
  for (const auto& e : fs::directory_iterator(Path("fit/report")))
    before.insert(e.path().filename());
  for (const auto& e : fs::directory_iterator(Path("rebuild/report")))
    after.insert(e.path().filename());
  EXPECT_EQ(before, after);

  // A file the report needs is missing: named, and the previous report stays.
  const std::string old_page = Read(Path("rebuild/report.html"));
  fs::rename(Path("rebuild/fit_stations_shot3.csv"), Path("stations3.csv"));
  r = Run("report rebuild");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("aerofit: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("rebuild/fit_stations_shot3.csv: no such file"), std::string::npos) << r.err;
  fs::rename(Path("stations3.csv"), Path("rebuild/fit_stations_shot3.csv"));
  // The files below are changed by hand: without its manifest the folder is a
  // hand-made set, read file by file (with it, each change is a mix, refused first).
  fs::remove(Path("rebuild/fit_manifest.json"));
  // Malformed files: FILE:LINE: message.
  const std::string summary_text = Read(Path("rebuild/fit_summary.json"));
  std::ofstream(Path("rebuild/fit_summary.json")) << "{\n  \"format\": \"aerofit-fit-summary\",\n";
  r = Run("report rebuild");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("rebuild/fit_summary.json:3: not valid JSON"), std::string::npos) << r.err;
  std::ofstream(Path("rebuild/fit_summary.json")) << summary_text;
  const std::string residuals = Read(Path("rebuild/residuals.csv"));
  std::string bad = residuals;
  bad.replace(bad.find(",x_m,"), 5, ",x_q,");
  std::ofstream(Path("rebuild/residuals.csv")) << bad;
  r = Run("report rebuild");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("rebuild/residuals.csv:2: channel: unknown channel 'x_q'"),
            std::string::npos)
      << r.err;
  std::ofstream(Path("rebuild/residuals.csv")) << residuals;
  EXPECT_EQ(Read(Path("rebuild/report.html")), old_page);
  EXPECT_TRUE(fs::exists(Path("rebuild/report/pitch_yaw.png")));
  for (const auto& e : fs::directory_iterator(Path("rebuild")))
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  // Mended, it writes again (and --quiet prints nothing).
  r = Run("report rebuild --quiet");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

// Both reports in headless Chromium; the fit's parameter table against the summary.
TEST_F(Report, FitAndReplayReportsRenderInChromium) {
  if (!have_matplotlib_) GTEST_SKIP() << NoMatplotlib();
  if (!have_chromium_) GTEST_SKIP() << NoChromium();
  const RunResult& fit = Fit();
  ASSERT_EQ(fit.status, 0) << fit.err << fit.out;
  const std::string dom = RenderAndCheck(Path("fit"));
  const auto cells = Cells(dom);
  const Json summary = ReadJson(Path("fit/fit_summary.json"));
  const auto& params = summary["parameters"].items;
  ASSERT_EQ(params.size(), 7u);
  for (const Json& p : params) {
    const std::string name = p["name"].string;
    ASSERT_TRUE(cells.count(name)) << name << " is not in the page's parameter table";
    const auto& row = cells.at(name);
    ASSERT_TRUE(row.count("value") && row.count("sigma") && row.count("initial")) << name;
    EXPECT_EQ(Number(row.at("value")), p["value"].number) << name;
    EXPECT_EQ(Number(row.at("sigma")), p["sigma"].number) << name;
    EXPECT_EQ(Number(row.at("initial")), p["initial"].number) << name;
  }
  EXPECT_EQ(cells.size() - cells.count(""), params.size());  // no other parameter rows
  ASSERT_TRUE(cells.count(""));
  const auto& page = cells.at("");
  const Json& ref = summary["reference"];
  for (const std::string k :
       {"length_m", "area_m2", "roll_length_m", "pitch_length_m", "yaw_length_m"}) {
    ASSERT_TRUE(page.count("reference." + k)) << k;
    EXPECT_EQ(Number(page.at("reference." + k)), ref[k].number) << k;
  }
  for (const std::string k : {"xi_m", "eta_m", "zeta_m"}) {
    ASSERT_TRUE(page.count("reference.centre_of_mass_m." + k)) << k;
    EXPECT_EQ(Number(page.at("reference.centre_of_mass_m." + k)), ref["centre_of_mass_m"][k].number)
        << k;
  }
  ASSERT_TRUE(page.count("reference.rate_nondim"));
  EXPECT_EQ(page.at("reference.rate_nondim"), ref["rate_nondim"].string);

  const RunResult& replay = Replay();
  ASSERT_EQ(replay.status, 0) << replay.err;
  for (const std::string& shot : kShots) {
    EXPECT_TRUE(fs::exists(Path("replay/replay_trajectory_" + shot + ".csv"))) << shot;
    EXPECT_TRUE(fs::exists(Path("replay/replay_stations_" + shot + ".csv"))) << shot;
  }
  std::set<std::string> srcs;
  for (const auto& [src, rendered] : Images(RenderAndCheck(Path("replay")))) srcs.insert(src);
  EXPECT_TRUE(srcs.count("report/pitch_yaw.png"));
  for (const std::string& shot : kShots)
    EXPECT_TRUE(srcs.count("report/residuals_" + shot + ".png")) << shot;
}

// The page of `aerofit disperse --report`: the study, the dispersions, the aero terms
// drawn and per shot its envelopes, last-station scatter and statistics, the tables
// holding the numbers of disperse_summary.json exactly.
TEST_F(Report, DisperseReportShowsEveryShot) {
  if (!have_matplotlib_) GTEST_SKIP() << NoMatplotlib();
  const RunResult& r = Disperse();
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("disperse/report.html (10 figures"), std::string::npos) << r.out;
  std::vector<std::string> figures;
  for (const std::string prefix : {"envelope_", "scatter_"})
    for (const std::string& shot : kShots) figures.push_back(prefix + shot + ".png");
  std::sort(figures.begin(), figures.end());
  EXPECT_EQ(FigureNames(Path("disperse")), figures);
  const std::string html = Read(Path("disperse/report.html"));
  EXPECT_NE(html.find("<h1>aerofit disperse report: capsule_range (40 samples)</h1>"),
            std::string::npos);
  EXPECT_NE(html.find("failures-none"), std::string::npos);
  for (const std::string& shot : kShots)
    for (const std::string f : {"envelope_", "scatter_"})
      EXPECT_NE(html.find("src=\"report/" + f + shot + ".png\""), std::string::npos) << f << shot;
  for (const auto& e : fs::directory_iterator(Path("disperse")))  // nothing temporary left
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  if (!have_chromium_) GTEST_SKIP() << NoChromium();

  const std::string dom = RenderAndCheck(Path("disperse"));
  std::set<std::string> srcs;
  for (const auto& [src, rendered] : Images(dom)) srcs.insert(src);
  EXPECT_EQ(srcs.size(), figures.size());
  const auto cells = Cells(dom);
  const Json s = ReadJson(Path("disperse/disperse_summary.json"));
  ASSERT_TRUE(cells.count(""));
  const auto& page = cells.at("");
  EXPECT_EQ(page.at("samples"), "40");
  EXPECT_EQ(page.at("samples_run"), "40");
  EXPECT_EQ(page.at("seed"), "1");
  EXPECT_EQ(page.at("failed_samples"), "0");
  const auto& terms = s["aero_terms"].items;
  ASSERT_EQ(terms.size(), 7u);  // the fit's free terms
  for (const Json& t : terms) {
    const std::string name = t["name"].string;
    ASSERT_TRUE(cells.count(name)) << name << " is not in the aero-term table";
    for (const std::string k : {"value", "sigma", "sample_mean", "sample_sd"})
      EXPECT_EQ(Number(cells.at(name).at(k)), t[k].number) << name << " " << k;
  }
  ASSERT_TRUE(cells.count("position_m") && cells.count("density_relative"));
  EXPECT_EQ(Number(cells.at("density_relative").at("sigma")),
            s["dispersions"]["density_relative"].number);
  EXPECT_EQ(cells.at("aero").at("aero"), "fitted");
  ASSERT_EQ(s["shots"].items.size(), kShots.size());
  for (const Json& shot : s["shots"].items) {
    const std::string id = shot["id"].string;
    std::vector<std::pair<std::string, const Json*>> rows;
    for (const auto& [q, spread] : shot["last_station"].members) rows.emplace_back(q, &spread);
    rows.emplace_back("alpha_t_max_deg", &shot["alpha_t_max_deg"]);
    ASSERT_EQ(rows.size(), 8u) << id;
    for (const auto& [q, spread] : rows) {
      const std::string row = id + "." + q;
      ASSERT_TRUE(cells.count(row)) << row << " is not in the last-station table";
      for (const std::string k : {"nominal", "mean", "sd", "p01", "p05", "p50", "p95", "p99"})
        EXPECT_EQ(Number(cells.at(row).at(k)), (*spread)[k].number) << row << " " << k;
    }
  }
}

// `aerofit report` of a study's folder: rebuilt from its files alone; a summary that
// is not JSON, or a missing envelope, is one line, exit status 2, the page kept.
TEST_F(Report, DisperseReportRebuildsAndNamesAMalformedSummary) {
  if (!have_matplotlib_) GTEST_SKIP() << NoMatplotlib();
  ASSERT_EQ(Disperse().status, 0) << Disperse().err << Disperse().out;
  fs::remove_all(Path("disperse-rebuild"));
  fs::copy(Path("disperse"), Path("disperse-rebuild"), fs::copy_options::recursive);
  fs::remove_all(Path("disperse-rebuild/report"));
  fs::remove(Path("disperse-rebuild/report.html"));
  RunResult r = Run("report disperse-rebuild");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(FigureNames(Path("disperse-rebuild")), FigureNames(Path("disperse")));

  const std::string old_page = Read(Path("disperse-rebuild/report.html"));
  // The files below are changed by hand: without its manifest the folder is a
  // hand-made set, read file by file (with it, each change is a mix, refused first).
  fs::remove(Path("disperse-rebuild/disperse_manifest.json"));
  const std::string summary = Read(Path("disperse-rebuild/disperse_summary.json"));
  std::ofstream(Path("disperse-rebuild/disperse_summary.json"))
      << "{\n  \"format\": \"aerofit-disperse-summary\",\n";
  r = Run("report disperse-rebuild");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("aerofit: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("disperse-rebuild/disperse_summary.json:3: not valid JSON"),
            std::string::npos)
      << r.err;
  std::ofstream(Path("disperse-rebuild/disperse_summary.json")) << summary;
  fs::rename(Path("disperse-rebuild/envelope_shot3.csv"), Path("envelope3.csv"));
  r = Run("report disperse-rebuild");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("disperse-rebuild/envelope_shot3.csv: no such file"), std::string::npos)
      << r.err;
  fs::rename(Path("envelope3.csv"), Path("disperse-rebuild/envelope_shot3.csv"));
  EXPECT_EQ(Read(Path("disperse-rebuild/report.html")), old_page);
  for (const auto& e : fs::directory_iterator(Path("disperse-rebuild")))
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  r = Run("report disperse-rebuild --quiet");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(Report, NotARunFolderIsBadInput) {
  fs::create_directories(Path("empty"));
  RunResult r = Run("report empty");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("empty/fit_summary.json: no such file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("disperse_summary.json"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(Path("empty")));
  r = Run("report no-such-folder");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("no-such-folder: no such folder"), std::string::npos) << r.err;
  r = Run("report");
  EXPECT_EQ(r.status, 2);
}

TEST_F(Report, MissingPythonOrMatplotlibIsAClearFailure) {
  // The interpreter and the script are found before any file is read.
  fs::create_directories(Path("run"));
  std::ofstream(Path("run/fit_summary.json")) << "{}\n";
  RunResult r = Run("report run", "AEROFIT_PYTHON=/nonexistent/python3");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/python3: not found"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("python3-matplotlib"), std::string::npos) << r.err;
  r = Run("report run", "AEROFIT_REPORT_SCRIPT=/nonexistent/report.py");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/report.py: no such file"), std::string::npos) << r.err;
  if (access(kPython.c_str(), X_OK) != 0) return;
  // A matplotlib that cannot be imported, first on the module path.
  fs::create_directories(Path("no-matplotlib/matplotlib"));
  std::ofstream(Path("no-matplotlib/matplotlib/__init__.py"))
      << "raise ImportError('No module named matplotlib (a stand-in of the test)')\n";
  r = Run("report run", "PYTHONPATH='" + Path("no-matplotlib").string() + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("python3-matplotlib"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("run/report.html")));
  for (const auto& e : fs::directory_iterator(Path("run")))
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
}

}  // namespace report_test
}  // namespace aerofit

// The report of `aerofit reconstruct --report` and `aerofit report` on a
// reconstruction (docs/report.md), run as a user would on a short flight: the first
// 8 s of cases/capsule_descent in 4 segments (~3 s in Release). The page renders in
// headless Chromium (it loads, every figure it names exists, decodes and is not
// blank), its tables hold the numbers of reconstruct_summary.json exactly (biases
// and density scale, aero parameters, run statistics, channel statistics), it
// rebuilds from the run's files alone, and a missing file is one line naming it
// with the previous report left as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/report_page.hpp"

namespace aerofit {
namespace report_reconstruct_test {

namespace fs = std::filesystem;
using testing::Json;
using namespace testing::report;

class ReconstructReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("aerofit_report_reconstruct_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    have_matplotlib_ = HaveMatplotlib();
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kAerofit)) << "build the aerofit target first: " << kAerofit;
  }
  /// The short flight reconstructed into ./rec (with --report when matplotlib is
  /// there), once per test program.
  static const RunResult& Reconstruct() {
    static const RunResult r = [] {
      const fs::path c = ShortDescentCase(dir_ / "case", 8, 4);
      return RunAerofit(dir_, "reconstruct '" + c.string() + "' -o rec --quiet" +
                                  (have_matplotlib_ ? " --report" : ""));
    }();
    return r;
  }
  static fs::path Path(const std::string& name) { return dir_ / name; }

  static inline fs::path dir_;
  static inline bool have_matplotlib_ = false;
};

// What the report needs that reconstruct writes: the dynamic pressure's 1-sigma, the
// parameters' coefficient and term, the full reference.
TEST_F(ReconstructReport, OutputHasWhatTheReportNeeds) {
  ASSERT_EQ(Reconstruct().status, 0) << Reconstruct().err << Reconstruct().out;
  const std::vector<std::string> header = [] {
    const auto lines = Lines(Read(Path("rec/trajectory_descent.csv")));
    std::vector<std::string> cells;
    std::stringstream ss(lines.at(0));
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    return cells;
  }();
  for (const char* c : {"t_s", "h_m", "h_sigma_m", "mach", "mach_sigma", "q_inf_pa",
                        "q_inf_sigma_pa", "alpha_t_deg", "alpha_t_sigma_deg"})
    EXPECT_NE(std::find(header.begin(), header.end(), c), header.end()) << c;
  const Json s = ReadJson(Path("rec/reconstruct_summary.json"));
  for (const Json& p : s["parameters"].items) {
    const std::string name = p["name"].string;
    EXPECT_EQ(p["coefficient"].string + "[" + std::to_string(int(p["term"].number)) + "]", name);
    EXPECT_FALSE(p["form"].string.empty()) << name;
    EXPECT_FALSE(p["argument"].string.empty()) << name;
  }
  for (const char* k : {"roll_length_m", "pitch_length_m", "yaw_length_m", "static_model"})
    EXPECT_TRUE(s["reference"].Has(k)) << k;
}

TEST_F(ReconstructReport, RendersAndHoldsTheSummarysNumbers) {
  if (!have_matplotlib_) GTEST_SKIP() << NoMatplotlib();
  const RunResult& run = Reconstruct();
  ASSERT_EQ(run.status, 0) << run.err << run.out;
  EXPECT_TRUE(fs::is_regular_file(Path("rec/report.html")));
  EXPECT_TRUE(run.out.empty()) << run.out;  // --quiet: not even the "wrote" line
  std::set<std::string> figures;
  for (const std::string& f : FigureNames(Path("rec"))) figures.insert(f);
  for (const char* f : {"trajectory_descent.png", "residuals_descent.png", "curve_C_A_T.png",
                        "curve_C_m_q_plus_alpha_dot.png", "curve_C_m0_T.png", "correlation.png"})
    EXPECT_TRUE(figures.count(f)) << f;
  if (!HaveChromium()) GTEST_SKIP() << NoChromium();

  const std::string dom = RenderAndCheck(Path("rec"));
  const auto cells = Cells(dom);
  const Json s = ReadJson(Path("rec/reconstruct_summary.json"));

  // Biases and density scale, per flight, exactly (SI in data-value).
  const Json& f = s["flights"].items.at(0);
  const std::string id = f["id"].string;
  ASSERT_EQ(id, "descent");
  for (const std::string key : {"gyro_bias_rad_s", "accelerometer_bias_m_s2"}) {
    const std::string sigma_key =
        key == "gyro_bias_rad_s" ? "gyro_bias_sigma_rad_s" : "accelerometer_bias_sigma_m_s2";
    ASSERT_EQ(f[key].items.size(), 3u) << key;
    for (int i = 0; i < 3; ++i) {
      const std::string row = id + "." + key + "[" + std::to_string(i) + "]";
      ASSERT_TRUE(cells.count(row)) << row << " is not in the bias table";
      EXPECT_EQ(Number(cells.at(row).at("value")), f[key].items[i].number) << row;
      EXPECT_EQ(Number(cells.at(row).at("sigma")), f[sigma_key].items[i].number) << row;
    }
  }
  ASSERT_TRUE(cells.count(id + ".density_scale"));
  EXPECT_EQ(Number(cells.at(id + ".density_scale").at("value")), f["density_scale"].number);
  EXPECT_EQ(cells.at(id + ".density_scale").at("sigma"), "null");  // held in this case

  // The aero parameters: value, 1-sigma, start, and what determines each.
  int held = 0;
  for (const Json& p : s["parameters"].items) {
    const std::string name = p["name"].string;
    ASSERT_TRUE(cells.count(name)) << name << " is not in the parameter table";
    const auto& row = cells.at(name);
    EXPECT_EQ(Number(row.at("value")), p["value"].number) << name;
    EXPECT_EQ(Number(row.at("initial")), p["initial"].number) << name;
    if (p["determined"].boolean) {
      EXPECT_EQ(Number(row.at("sigma")), p["sigma"].number) << name;
    } else {
      EXPECT_EQ(row.at("sigma"), "null") << name;
    }
    const std::string want = !p["determined"].boolean              ? "undetermined"
                             : p["held_by_regularisation"].boolean ? "held"
                                                                   : "data";
    EXPECT_EQ(row.at("status"), want) << name;
    held += want == "held";
    // The verdict's columns (docs/reconstruct.md, "Verdict per channel").
    if (p["sigma_coloured"].kind == Json::Kind::kNumber)
      EXPECT_EQ(Number(row.at("sigma_coloured")), p["sigma_coloured"].number) << name;
    else
      EXPECT_EQ(row.at("sigma_coloured"), "null") << name;
    EXPECT_EQ(row.at("outside_flown_range"), p["outside_flown_range"].boolean ? "true" : "false")
        << name;
  }
  // An 8 s flight from Mach 3 sees only the top of the Mach tables: the smoothing
  // holds the nodes below.
  EXPECT_GT(held, 0);
  EXPECT_EQ(held, static_cast<int>(s["held_by_regularisation"].items.size()));

  // The run: statistics and iterations, exactly.
  const auto& page = cells.at("");
  const Json& st = s["statistics"];
  for (const std::string k :
       {"chi_square", "measurements", "parameters", "dof", "reduced_chi_square"})
    EXPECT_EQ(Number(page.at("statistics." + k)), st[k].number) << k;
  EXPECT_EQ(Number(page.at("solver.iterations")), s["solver"]["iterations"].number);
  EXPECT_EQ(page.at("converged"), "true");
  EXPECT_EQ(page.at("verdict"), s["verdict"].string);
  EXPECT_EQ(Number(page.at("reference.length_m")), s["reference"]["length_m"].number);
  EXPECT_EQ(Number(page.at("reference.area_m2")), s["reference"]["area_m2"].number);
  EXPECT_EQ(Number(page.at("reference.centre_of_mass_m.zeta_m")),
            s["reference"]["centre_of_mass_m"]["zeta_m"].number);
  EXPECT_EQ(page.at("reference.rate_nondim"), s["reference"]["rate_nondim"].string);

  // The residual statistics per channel.
  int channels = 0;
  for (const auto& [name, c] : f["channels"].members) {
    const std::string row = id + "." + name;
    ASSERT_TRUE(cells.count(row)) << row;
    EXPECT_EQ(Number(cells.at(row).at("rms")), c["rms"].number) << row;
    EXPECT_EQ(Number(cells.at(row).at("rms_normalised")), c["rms_normalised"].number) << row;
    EXPECT_EQ(Number(cells.at(row).at("worst_line")), c["worst_line"].number) << row;
    EXPECT_EQ(Number(cells.at(row).at("lag1_autocorrelation")), c["lag1_autocorrelation"].number)
        << row;
    EXPECT_EQ(cells.at(row).at("verdict"), c["verdict"].string) << row;
    ++channels;
  }
  EXPECT_EQ(channels, 9);  // x, y, z, p, q, r, ax, ay, az
}

TEST_F(ReconstructReport, RebuildsFromTheRunsFilesAlone) {
  if (!have_matplotlib_) GTEST_SKIP() << NoMatplotlib();
  ASSERT_EQ(Reconstruct().status, 0) << Reconstruct().err;
  fs::remove_all(Path("rebuild"));
  fs::copy(Path("rec"), Path("rebuild"), fs::copy_options::recursive);
  fs::remove_all(Path("rebuild/report"));
  fs::remove(Path("rebuild/report.html"));
  RunResult r = RunAerofit(dir_, "report rebuild");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(FigureNames(Path("rebuild")), FigureNames(Path("rec")));

  // A file the report needs is missing: named, and the previous report stays.
  const std::string old_page = Read(Path("rebuild/report.html"));
  fs::rename(Path("rebuild/trajectory_descent.csv"), Path("trajectory.csv"));
  r = RunAerofit(dir_, "report rebuild");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("aerofit: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("rebuild/trajectory_descent.csv: no such file"), std::string::npos) << r.err;
  fs::rename(Path("trajectory.csv"), Path("rebuild/trajectory_descent.csv"));
  // The files below are changed by hand: without its manifest the folder is a
  // hand-made set, read file by file (with it, each change is a mix, refused first).
  fs::remove(Path("rebuild/reconstruct_manifest.json"));
  // A malformed summary: FILE:LINE: message.
  const std::string summary = Read(Path("rebuild/reconstruct_summary.json"));
  std::ofstream(Path("rebuild/reconstruct_summary.json"))
      << "{\n  \"format\": \"aerofit-reconstruct-summary\",\n";
  r = RunAerofit(dir_, "report rebuild");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("rebuild/reconstruct_summary.json:3: not valid JSON"), std::string::npos)
      << r.err;
  std::ofstream(Path("rebuild/reconstruct_summary.json")) << summary;
  // A residual file with an unknown channel.
  const std::string residuals = Read(Path("rebuild/residuals.csv"));
  std::string bad = residuals;
  bad.replace(bad.find(",x_m,"), 5, ",x_q,");
  std::ofstream(Path("rebuild/residuals.csv")) << bad;
  r = RunAerofit(dir_, "report rebuild");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("rebuild/residuals.csv:2: channel: unknown channel 'x_q'"),
            std::string::npos)
      << r.err;
  std::ofstream(Path("rebuild/residuals.csv")) << residuals;
  EXPECT_EQ(Read(Path("rebuild/report.html")), old_page);
  for (const auto& e : fs::directory_iterator(Path("rebuild")))  // nothing temporary left
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
}

TEST_F(ReconstructReport, NotARunFolderNamesEveryKind) {
  fs::create_directories(Path("empty"));
  const RunResult r = RunAerofit(dir_, "report empty");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  for (const char* f : {"empty/fit_summary.json: no such file", "replay_residuals.csv",
                        "reconstruct_summary.json", "validate_summary.json"})
    EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(Path("empty")));
}

}  // namespace report_reconstruct_test
}  // namespace aerofit

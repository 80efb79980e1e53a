// `aerofit fit` and `aerofit replay`, run as a user would: synthetic range data made
// by `aerofit simulate --range-data` (two capsule shots with noise), a fit of two
// coefficients from a start 30 % off, its outputs (database, JSON summary,
// residuals), a replay that reproduces the data within its noise, and the bad-input
// and no-convergence paths that must leave no database behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/range_data.hpp"
#include "tests/app_run.hpp"
#include "tests/json_reader.hpp"

namespace aerofit {
namespace app_fit_test {

namespace fs = std::filesystem;

using testing::kAerofit;
using testing::Read;
using testing::RunResult;

// The noise of the synthetic data (realistic range levels).
constexpr double kSigmaPosition_m = 5e-4;
constexpr double kSigmaAngle_deg = 0.1;
// The truth (cases/capsule/capsule.aero.yaml) of the two free terms.
constexpr double kTruthCm0T1 = -0.40;
constexpr double kTruthCAT0 = 1.50;

using testing::Json;
using testing::JsonParser;

// A capsule shot flown level down-range (theta = alpha, psi = -beta, phi = 0,
// eqs 70-71), stations every 2 m to 60 m.
std::string ShotCase(const std::string& name, double alpha_t_deg, double phi_alpha_t_deg,
                     double q_deg_s) {
  const double at = alpha_t_deg * data::kRadPerDeg, pa = phi_alpha_t_deg * data::kRadPerDeg;
  const double alpha = std::atan2(std::sin(at) * std::cos(pa), std::cos(at));
  const double beta = std::asin(std::sin(at) * std::sin(pa));
  std::string stations;
  for (int x = 2; x <= 60; x += 2) stations += (stations.empty() ? "" : ", ") + std::to_string(x);
  return "name: " + name +
         "\n"
         "vehicle:\n"
         "  mass_kg: 0.092\n  ixx_kg_m2: 2.4e-6\n  iyy_kg_m2: 1.9e-6\n  izz_kg_m2: 1.9e-6\n"
         "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0.00025}\n"
         "environment:\n"
         "  gravity: {preset: earth}\n"
         "  atmosphere: {model: constant, rho_kg_m3: 0.5, speed_of_sound_m_s: 343.0}\n"
         "aero: capsule.aero.yaml\n"
         "initial_state:\n"
         "  position_m: {x_m: 0, y_m: 0, altitude_m: 3.0}\n"
         "  speed_m_s: 1000\n"
         "  alpha_t_deg: " +
         data::FormatExact(alpha_t_deg) +
         "\n  phi_alpha_t_deg: " + data::FormatExact(phi_alpha_t_deg) +
         "\n  psi_deg: " + data::FormatExact(-beta / data::kRadPerDeg) +
         "\n  theta_deg: " + data::FormatExact(alpha / data::kRadPerDeg) +
         "\n  phi_deg: 0\n  p_deg_s: 300\n  q_deg_s: " + data::FormatExact(q_deg_s) +
         "\n  r_deg_s: 0\n"
         "output:\n  t_end_s: 0.5\n  stations_x_m: [" +
         stations +
         "]\n  stop_after_last_station: true\n"
         "settings: {integrator: dop853, relative_tolerance: 1.0e-12, absolute_tolerance: "
         "1.0e-14}\n";
}

// The fit case: C_m0_T c1 and C_A_T c0 free, starting 30 % off.
std::string FitCase(const std::string& shot1_csv = "shot1.csv",
                    const std::string& extra_settings = "") {
  return "name: two-shot\n"
         "vehicle:\n"
         "  mass_kg: 0.092\n  ixx_kg_m2: 2.4e-6\n  iyy_kg_m2: 1.9e-6\n  izz_kg_m2: 1.9e-6\n"
         "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0.00025}\n"
         "environment:\n"
         "  gravity: {preset: earth}\n"
         "  atmosphere: {model: constant, rho_kg_m3: 0.5, speed_of_sound_m_s: 343.0}\n"
         "aero: capsule.aero.yaml\n"
         "free:\n"
         "  - coefficient: C_m0_T\n    terms: [1]\n    initial: [" +
         data::FormatExact(kTruthCm0T1 * 1.3) +
         "]\n"
         "  - coefficient: C_A_T\n    terms: [0]\n    initial: [" +
         data::FormatExact(kTruthCAT0 * 1.3) +
         "]\n"
         "tie_yaw_to_pitch: true\n"
         "settings:\n"
         "  function_tolerance: 1.0e-12\n"
         "  gradient_tolerance: 1.0e-12\n"
         "  parameter_tolerance: 1.0e-10\n" +
         extra_settings +
         "shots:\n"
         "  - id: shot1\n    data: " +
         shot1_csv +
         "\n"
         "  - id: shot2\n    data: shot2.csv\n";
}

class AppFit : public ::testing::Test {
 protected:
  // The synthetic data, made once for all tests of the suite.
  static void SetUpTestSuite() {
    dir_ = testing::FreshTempDir("aerofit_app_fit");
    fs::copy_file(fs::path(AEROFIT_SOURCE_DIR) / "cases/capsule/capsule.aero.yaml",
                  dir_ / "capsule.aero.yaml");
    Write("shot1.yaml", ShotCase("shot1", 10.0, 30.0, 0.0));
    Write("shot2.yaml", ShotCase("shot2", 6.0, 120.0, 200.0));
    const std::string noise = " --sigma-position-m " + data::FormatExact(kSigmaPosition_m) +
                              " --sigma-angle-deg " + data::FormatExact(kSigmaAngle_deg);
    simulate1_ =
        Run("simulate shot1.yaml -o sim1 --range-data shot1.csv --shot-id shot1 "
            "--noise-seed 11" +
            noise);
    simulate2_ =
        Run("simulate shot2.yaml -o sim2 --range-data shot2.csv --shot-id shot2 "
            "--noise-seed 12 --no-roll" +
            noise);
    Write("fit.yaml", FitCase());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    ASSERT_TRUE(fs::exists(kAerofit)) << "build the aerofit target first: " << kAerofit;
    ASSERT_EQ(simulate1_.status, 0) << simulate1_.err;
    ASSERT_EQ(simulate2_.status, 0) << simulate2_.err;
  }

  static std::string Path(const std::string& name) { return (dir_ / name).string(); }
  static void Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }

  /// Runs aerofit with `args` in the suite's directory.
  static RunResult Run(const std::string& args) { return testing::RunAerofit(dir_, args); }

  static Json ParseJsonFile(const std::string& name) {
    Json j;
    std::string error;
    const std::string text = Read(Path(name));
    EXPECT_TRUE(JsonParser(text).Parse(&j, &error)) << name << ": invalid JSON: " << error;
    return j;
  }

  // Per shot and channel (residuals.csv format): count and RMS of the residual.
  using ChannelRms = std::map<std::string, std::map<std::string, std::pair<int, double>>>;
  static ChannelRms ResidualRms(const std::string& name) {
    std::ifstream in(Path(name));
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(
        line,
        "shot,station,line,t_s,channel,measured,simulated,residual,sigma,normalized_residual");
    ChannelRms rms;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) cells.push_back(cell);
      if (!line.empty() && line.back() == ',') cells.push_back("");
      EXPECT_EQ(cells.size(), 10u) << line;
      if (cells.size() != 10 || cells[7].empty()) continue;
      auto& [n, sum] = rms[cells[0]][cells[4]];
      const double r = std::stod(cells[7]);
      ++n;
      sum += r * r;
    }
    for (auto& [shot, channels] : rms)
      for (auto& [channel, v] : channels) v.second = std::sqrt(v.second / v.first);
    return rms;
  }

  static inline fs::path dir_;
  static inline RunResult simulate1_, simulate2_;
};

TEST_F(AppFit, SimulateWritesNoisyRangeData) {
  const auto shots1 = data::ReadRangeData(Path("shot1.csv"), "");
  ASSERT_EQ(shots1.size(), 1u);
  EXPECT_EQ(shots1[0].shot, "shot1");
  ASSERT_EQ(shots1[0].stations.size(), 30u);
  const auto& s = shots1[0].stations[0];
  EXPECT_EQ(s.station, 1);
  EXPECT_NEAR(s.value[data::kRangeX], 2.0, 5 * kSigmaPosition_m);
  EXPECT_EQ(s.sigma[data::kRangeX], kSigmaPosition_m);
  EXPECT_EQ(s.sigma[data::kRangeTheta], kSigmaAngle_deg * data::kRadPerDeg);
  EXPECT_TRUE(s.present[data::kRangePhi]);

  const auto shots2 = data::ReadRangeData(Path("shot2.csv"), "");
  ASSERT_EQ(shots2.size(), 1u);
  for (const auto& st : shots2[0].stations) EXPECT_FALSE(st.present[data::kRangePhi]);
  EXPECT_NE(simulate2_.out.find("shot2.csv"), std::string::npos) << simulate2_.out;
}

TEST_F(AppFit, FitRecoversCoefficientsAndReplayReproducesTheData) {
  const RunResult fit = Run("fit fit.yaml -o fitted");
  ASSERT_EQ(fit.status, 0) << fit.err << fit.out;
  EXPECT_TRUE(fit.err.empty()) << fit.err;
  EXPECT_NE(fit.out.find("C_m0_T[1]"), std::string::npos) << fit.out;
  EXPECT_NE(fit.out.find("termination"), std::string::npos) << fit.out;
  ASSERT_TRUE(fs::exists(Path("fitted/fitted.aero.yaml")));
  ASSERT_TRUE(fs::exists(Path("fitted/fitted_states.yaml")));
  ASSERT_TRUE(fs::exists(Path("fitted/fit_summary.json")));
  ASSERT_TRUE(fs::exists(Path("fitted/residuals.csv")));
  for (const auto& e : fs::directory_iterator(Path("fitted")))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();

  const Json summary = ParseJsonFile("fitted/fit_summary.json");
  EXPECT_TRUE(summary["converged"].boolean);
  EXPECT_EQ(summary["case"].string, "two-shot");
  EXPECT_EQ(summary["reference"]["rate_nondim"].string, "D/2V");
  EXPECT_EQ(summary["reference"]["centre_of_mass_m"]["zeta_m"].number, 0.00025);
  ASSERT_EQ(summary["shots"].items.size(), 2u);
  EXPECT_EQ(summary["shots"].items[1]["residuals"]["phi_deg"]["count"].number, 0);
  EXPECT_EQ(summary["correlation"]["matrix"].items.size(), 2u);
  EXPECT_GT(summary["statistics"]["dof"].number, 0);
  std::map<std::string, std::pair<double, double>> estimate;  // name -> (value, sigma)
  for (const Json& p : summary["parameters"].items) {
    EXPECT_TRUE(p["determined"].boolean) << p["name"].string;
    estimate[p["name"].string] = {p["value"].number, p["sigma"].number};
  }
  ASSERT_EQ(estimate.size(), 2u);

  const dynamics::AeroDatabase<double> db = data::ReadAeroDatabase(Path("fitted/fitted.aero.yaml"));
  const double cm1 = db.c_m0_t.coefficients[1], ca0 = db.c_a_t.coefficients[0];
  EXPECT_EQ(cm1, estimate["C_m0_T[1]"].first);  // written exactly
  EXPECT_EQ(ca0, estimate["C_A_T[0]"].first);
  const double cm_sigma = estimate["C_m0_T[1]"].second, ca_sigma = estimate["C_A_T[0]"].second;
  EXPECT_GT(cm_sigma, 0.0);
  EXPECT_GT(ca_sigma, 0.0);
  EXPECT_LT(cm_sigma, 0.01 * std::abs(kTruthCm0T1));  // the data say something
  EXPECT_LT(ca_sigma, 0.01 * kTruthCAT0);
  EXPECT_NEAR(cm1, kTruthCm0T1, 5 * cm_sigma);
  EXPECT_NEAR(ca0, kTruthCAT0, 5 * ca_sigma);
  // The other terms are the starting database's.
  EXPECT_EQ(db.c_m0_t.coefficients[3], 0.5);
  EXPECT_EQ(db.c_a_t.coefficients[2], -0.35);

  const RunResult replay = Run("replay fit.yaml --aero fitted/fitted.aero.yaml -o replayed");
  ASSERT_EQ(replay.status, 0) << replay.err << replay.out;
  EXPECT_TRUE(fs::exists(Path("replayed/replay_shot1.csv")));
  EXPECT_TRUE(fs::exists(Path("replayed/replay_shot2.csv")));
  const ChannelRms rms = ResidualRms("replayed/replay_residuals.csv");
  ASSERT_EQ(rms.size(), 2u);
  for (const auto& [shot, channels] : rms) {
    EXPECT_EQ(channels.size(), shot == "shot2" ? 5u : 6u) << shot;
    for (const auto& [channel, v] : channels) {
      const double noise = channel.ends_with("_deg") ? kSigmaAngle_deg : kSigmaPosition_m;
      EXPECT_EQ(v.first, 30) << shot << " " << channel;
      EXPECT_LT(v.second, 2 * noise) << shot << " " << channel;
      EXPECT_GT(v.second, 0.3 * noise) << shot << " " << channel;  // not fitted to zero
    }
  }
  // The replay flies what the fit flew: its residuals are the fit's.
  const ChannelRms fit_rms = ResidualRms("fitted/residuals.csv");
  for (const auto& [shot, channels] : rms)
    for (const auto& [channel, v] : channels)
      EXPECT_NEAR(v.second, fit_rms.at(shot).at(channel).second, 1e-6 * v.second)
          << shot << " " << channel;
}

TEST_F(AppFit, MalformedRangeDataIsBadInputAndWritesNothing) {
  std::string csv = Read(Path("shot1.csv"));
  const std::size_t row = csv.find("\nshot1,3,");  // the 3rd station: line 5
  ASSERT_NE(row, std::string::npos);
  std::size_t cell = row;
  for (int k = 0; k < 3; ++k) cell = csv.find(',', cell + 1);  // shot, station, t_s
  csv.insert(cell + 1, "x");                                   // x_m: not a number
  Write("shot1_bad.csv", csv);
  Write("fit_bad.yaml", FitCase("shot1_bad.csv"));
  const RunResult r = Run("fit fit_bad.yaml -o bad/deep");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("aerofit: error: shot1_bad.csv:5: x_m (column 4): ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(Path("bad")));
}

TEST_F(AppFit, OtherIntegratorIsBadInput) {
  Write("fit_rk4.yaml", FitCase("shot1.csv", "  integrator: rk4\n"));
  const RunResult r = Run("fit fit_rk4.yaml -o rk4");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("fit_rk4.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("settings.integrator: "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("rk4")));
}

TEST_F(AppFit, FitThatDoesNotConvergeWritesNoDatabase) {
  Write("fit_short.yaml", FitCase("shot1.csv", "  max_iterations: 1\n"));
  const RunResult r = Run("fit fit_short.yaml -o short --quiet");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_TRUE(r.out.empty()) << r.out;  // --quiet
  EXPECT_NE(r.err.find("did not converge"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("last cost"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("short/fitted.aero.yaml")));
  EXPECT_FALSE(fs::exists(Path("short/fitted_states.yaml")));
  ASSERT_TRUE(fs::exists(Path("short/fit_summary.json")));
  const Json summary = ParseJsonFile("short/fit_summary.json");
  ASSERT_TRUE(summary.Has("converged"));
  EXPECT_FALSE(summary["converged"].boolean);
  EXPECT_EQ(summary["fitted_database"].kind, Json::Kind::kNull);
  EXPECT_FALSE(summary["solver"]["termination"].string.empty());
}

TEST_F(AppFit, ReplayWithoutStatesIsBadInput) {
  const RunResult r = Run("replay fit.yaml --aero capsule.aero.yaml -o noreplay");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("fitted_states.yaml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("noreplay")));
}

}  // namespace app_fit_test
}  // namespace aerofit

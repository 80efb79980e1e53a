// The aerofit executable, run as a user would: exit status, the one-line error, and
// that a failed run leaves nothing behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "aerofit/data/trajectory_writer.hpp"
#include "tests/app_run.hpp"

namespace aerofit {
namespace app_simulate_test {

namespace fs = std::filesystem;

using testing::kAerofit;
using testing::Read;
using testing::RunResult;

constexpr char kAero[] =
    "reference: {length_m: 0.1, area_m2: 0.01, rate_nondim: D/2V,\n"
    "            centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}}\n"
    "static_model: axisymmetric\n"
    "static:\n"
    "  C_A_T: {constant: 1.2}\n"
    "  C_N_T: {polynomial_rad: [0, 2], argument: alpha_t}\n"
    "  C_m0_T: {polynomial_rad: [0, -0.5], argument: alpha_t}\n"
    "dynamic:\n"
    "  C_m_q_plus_alpha_dot: {constant: -3}\n"
    "  C_n_r_minus_beta_dot: {constant: -3}\n";

// A short, fast flight; `theta` and `attitude` let a test make it fail.
std::string Case(const std::string& theta_deg = "5", const std::string& attitude = "quaternion") {
  return "name: small\n"
         "vehicle:\n"
         "  mass_kg: 1.5\n  ixx_kg_m2: 0.002\n  iyy_kg_m2: 0.01\n  izz_kg_m2: 0.01\n"
         "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}\n"
         "environment:\n"
         "  gravity: {preset: earth}\n"
         "  atmosphere: {model: constant, rho_kg_m3: 1.225, speed_of_sound_m_s: 340}\n"
         "aero: aero.yaml\n"
         "initial_state:\n"
         "  position_m: {x_m: 0, y_m: 0, altitude_m: 100}\n"
         "  speed_m_s: 80\n  alpha_deg: 3\n  beta_deg: 1\n"
         "  psi_deg: 0\n  theta_deg: " +
         theta_deg +
         "\n  phi_deg: 0\n"
         "  p_deg_s: 0\n  q_deg_s: 10\n  r_deg_s: 0\n"
         "output: {t_end_s: 0.5, dt_s: 0.1}\n"
         "settings: {attitude: " +
         attitude + "}\n";
}

class AppSimulate : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kAerofit)) << "build the aerofit target first: " << kAerofit;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = testing::FreshTempDir("aerofit_app_" + std::string(info->name()));
    Write("aero.yaml", kAero);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
  }

  /// Runs aerofit with `args` in the test's directory.
  RunResult Run(const std::string& args) const { return testing::RunAerofit(dir_, args); }

  fs::path dir_;
};

TEST_F(AppSimulate, HelpWorks) {
  const RunResult top = Run("--help");
  EXPECT_EQ(top.status, 0) << top.err;
  EXPECT_NE(top.out.find("simulate"), std::string::npos) << top.out;
  const RunResult sub = Run("simulate --help");
  EXPECT_EQ(sub.status, 0) << sub.err;
  EXPECT_NE(sub.out.find("--output"), std::string::npos) << sub.out;
}

TEST_F(AppSimulate, UsageErrorIsBadInput) {
  const RunResult r = Run("simulate");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("aerofit: error: ", 0), 0u) << r.err;
}

TEST_F(AppSimulate, BadCaseExitsTwoWithOneLineAndWritesNothing) {
  std::string text = Case();
  text.replace(text.find("mass_kg: 1.5"), 12, "mass: 1.5");  // line 3
  Write("case.yaml", text);
  const RunResult r = Run("simulate case.yaml -o result/deep");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "aerofit: error: case.yaml:3: vehicle.mass: a unit is required, use mass_kg\n");
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(Path("result")));
  EXPECT_FALSE(fs::exists(Path("out")));
}

// A --shot-id that is not a shot id is echoed cut and escaped (issue 14): an escape
// sequence from the command line never reaches the terminal raw, and a long one is
// cut to 80 bytes.
TEST_F(AppSimulate, BadShotIdIsEchoedEscapedAndCut) {
  Write("case.yaml", Case());
  const RunResult r =
      Run("simulate case.yaml -o out/sim --range-data out/r.csv "
          "--shot-id \"$(printf 'a\\033[31m')\"");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--shot-id: 'a\\x1b[31m' is not a shot id"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << "raw ESC on the terminal";
  const RunResult l = Run("simulate case.yaml -o out/sim --range-data out/r.csv --shot-id " +
                          std::string(200, 'x') + "+");
  EXPECT_EQ(l.status, 2) << l.err;
  EXPECT_NE(l.err.find("(201 bytes in all)"), std::string::npos) << l.err;
  EXPECT_LT(l.err.size(), 250u) << l.err;
  EXPECT_FALSE(fs::exists(Path("out")));
}

TEST_F(AppSimulate, GoodCaseWritesTrajectoryAndSummary) {
  Write("case.yaml", Case());
  const RunResult r = Run("simulate case.yaml -o result/small");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("result/small/trajectory.csv"), std::string::npos) << r.out;

  std::ifstream csv(Path("result/small/trajectory.csv"));
  std::string header;
  std::getline(csv, header);
  std::string expected;
  for (const std::string& c : data::TrajectoryColumns())
    expected += (expected.empty() ? "" : ",") + c;
  EXPECT_EQ(header, expected);
  EXPECT_EQ(header.rfind("t_s,x_m,y_m,z_m,h_m,u_m_s,", 0), 0u);
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 6);  // 0, 0.1, ..., 0.5

  const std::string summary = Read(Path("result/small/simulate_summary.json"));
  EXPECT_NE(summary.find("\"case\": \"small\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"rate_nondim\": \"D/2V\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"samples\": 6"), std::string::npos) << summary;
  for (const auto& e : fs::directory_iterator(Path("result/small")))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

TEST_F(AppSimulate, DefaultOutputFolderIsOutSlashName) {
  Write("case.yaml", Case());
  const RunResult r = Run("simulate case.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(Path("out/small/trajectory.csv")));
  EXPECT_TRUE(fs::exists(Path("out/small/simulate_summary.json")));
}

// theta = 90 deg is the singularity of the Euler-angle form: the integration fails
// (status 1) and, as for bad input, nothing is written.
TEST_F(AppSimulate, FailedIntegrationExitsOneAndWritesNothing) {
  Write("case.yaml", Case("90", "euler"));
  const RunResult r = Run("simulate case.yaml -o result/small");
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_EQ(r.err.rfind("aerofit: error: small: integration failed", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(Path("result")));
}

// A flight below its table atmosphere's lowest node holds the end values and says so,
// in the printed summary and in simulate_summary.json (issue 14, item 4).
TEST_F(AppSimulate, FlightBelowTheTableAtmosphereSaysSo) {
  Write("air.csv", "h_m,rho_kg_m3,a_m_s\n200,1.2,340\n400,1.18,339\n");
  std::string text = Case();
  const std::string constant =
      "atmosphere: {model: constant, rho_kg_m3: 1.225, speed_of_sound_m_s: 340}";
  text.replace(text.find(constant), constant.size(), "atmosphere: {model: table, file: air.csv}");
  Write("case.yaml", text);
  const RunResult r = Run("simulate case.yaml -o result");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("  warning: the flight went down to h = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("below the lowest altitude of the table atmosphere (0.2 km); its end "
                       "values were held there"),
            std::string::npos)
      << r.out;
  const std::string json = Read(Path("result/simulate_summary.json"));
  EXPECT_NE(json.find("\"atmosphere_warning\": \"the flight went down to h = "), std::string::npos)
      << json;
  // Inside its range: no warning, and null in the summary.
  Write("case.yaml", Case());
  const RunResult inside = Run("simulate case.yaml -o inside");
  ASSERT_EQ(inside.status, 0) << inside.out << inside.err;
  EXPECT_EQ(inside.out.find("warning"), std::string::npos) << inside.out;
  EXPECT_NE(Read(Path("inside/simulate_summary.json")).find("\"atmosphere_warning\": null"),
            std::string::npos);
}

// A case at 200 km with US 1976 is refused (it extrapolated to a negative
// temperature and ended "state became non-finite" with no cause).
TEST_F(AppSimulate, Us1976At200KmIsBadInput) {
  std::string text = Case();
  const std::string constant =
      "atmosphere: {model: constant, rho_kg_m3: 1.225, speed_of_sound_m_s: 340}";
  text.replace(text.find(constant), constant.size(), "atmosphere: {model: us1976}");
  text.replace(text.find("altitude_m: 100"), 15, "altitude_m: 200000");
  Write("case.yaml", text);
  const RunResult r = Run("simulate case.yaml -o result");
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("case.yaml:13: initial_state.position_m.altitude_m: altitude 200 km is "
                       "outside the US 1976 atmosphere"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(Path("result")));
}

}  // namespace app_simulate_test
}  // namespace aerofit

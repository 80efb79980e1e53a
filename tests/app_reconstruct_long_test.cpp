// `aerofit reconstruct` run as a user would, on the example case
// cases/capsule_descent (a 60 s descent from Mach 3 to 0.8, 100 Hz IMU with biases,
// 1 Hz position; docs/capsule-descent-case.md): it converges, every fitted Mach
// node the flight covers is within 3 sigma of the truth database kept beside the
// case, the sensor biases within 3 sigma of their truth (truth/sensors.yaml), the
// trajectory file has its 1-sigma columns, and bad input writes nothing. Labelled
// long (~20 s in Release).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "data/aero_database_io.hpp"
#include "data/fit_case.hpp"
#include "tests/json_reader.hpp"

namespace aerofit {
namespace {

namespace fs = std::filesystem;
const std::string kAerofit = AEROFIT_BINARY_DIR "/app/aerofit";
const fs::path kCase = fs::path(AEROFIT_SOURCE_DIR) / "cases" / "capsule_descent";

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int RunAerofit(const std::string& args, const fs::path& dir) {
  const std::string cmd = "'" + kAerofit + "' " + args + " >'" + (dir / "stdout.txt").string() +
                          "' 2>'" + (dir / "stderr.txt").string() + "'";
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

class AppReconstruct : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("aerofit_reconstruct_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    status_ = RunAerofit("reconstruct '" + (kCase / "capsule_descent.yaml").string() + "' -o '" +
                             (dir_ / "out").string() + "' --quiet",
                         dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
  static int status_;
};
fs::path AppReconstruct::dir_;
int AppReconstruct::status_ = -1;

TEST_F(AppReconstruct, RecoversTheTruthDatabaseAndBiases) {
  ASSERT_EQ(status_, 0) << Read(dir_ / "stderr.txt");
  testing::Json summary;
  std::string error;
  ASSERT_TRUE(
      testing::JsonParser(Read(dir_ / "out" / "reconstruct_summary.json")).Parse(&summary, &error))
      << error;
  EXPECT_TRUE(summary["converged"].boolean);
  EXPECT_NEAR(summary["statistics"]["reduced_chi_square"].number, 1.0, 0.05);
  const auto truth =
      data::ReadAeroDatabase((kCase / "truth" / "capsule_descent.aero.yaml").string());
  // The database written reads back.
  EXPECT_NO_THROW(data::ReadAeroDatabase((dir_ / "out" / "reconstructed.aero.yaml").string()));
  int checked = 0;
  for (const auto& p : summary["parameters"].items) {
    if (!p["determined"].boolean || p["held_by_regularisation"].boolean) continue;
    // "C_A_T[3]": the curve and the node.
    const std::string name = p["name"].string;
    const std::string curve = name.substr(0, name.find('['));
    const int node = std::stoi(name.substr(name.find('[') + 1));
    const dynamics::Curve<double>* t = data::CurveByName(truth, curve);
    ASSERT_NE(t, nullptr) << curve;
    const double truth_value = t->values[node];
    EXPECT_LT(std::abs(p["value"].number - truth_value), 3 * p["sigma"].number)
        << name << ": " << p["value"].number << " +- " << p["sigma"].number << ", truth "
        << truth_value;
    ++checked;
  }
  EXPECT_GE(checked, 15);

  const YAML::Node sensors = YAML::LoadFile((kCase / "truth" / "sensors.yaml").string());
  const auto& flight = summary["flights"].items.at(0);
  const char* gyro[3] = {"p", "q", "r"};
  const char* accel[3] = {"ax", "ay", "az"};
  for (int a = 0; a < 3; ++a) {
    const double g = sensors["imu"]["gyro_bias_deg_s"][gyro[a]].as<double>() * M_PI / 180;
    EXPECT_LT(std::abs(flight["gyro_bias_rad_s"].items.at(a).number - g),
              3 * flight["gyro_bias_sigma_rad_s"].items.at(a).number)
        << gyro[a];
    const double b = sensors["imu"]["accel_bias_m_s2"][accel[a]].as<double>();
    EXPECT_LT(std::abs(flight["accelerometer_bias_m_s2"].items.at(a).number - b),
              3 * flight["accelerometer_bias_sigma_m_s2"].items.at(a).number)
        << accel[a];
  }
}

TEST_F(AppReconstruct, TrajectoryHasItsSigmas) {
  ASSERT_EQ(status_, 0);
  std::ifstream in(dir_ / "out" / "trajectory_descent.csv");
  std::string header, row;
  ASSERT_TRUE(std::getline(in, header));
  for (const char* col : {"h_sigma_m", "speed_sigma_m_s", "mach_sigma", "alpha_t_sigma_deg"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  int rows = 0;
  while (std::getline(in, row)) ++rows;
  EXPECT_GT(rows, 5000);  // every sample of the 100 Hz IMU
}

TEST_F(AppReconstruct, MissingDataFileIsBadInputAndWritesNothing) {
  const fs::path bad = dir_ / "bad";
  fs::create_directories(bad);
  std::string text = Read(kCase / "capsule_descent.yaml");
  const std::string from = "data: descent.csv";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "data: missing.csv");
  std::ofstream(bad / "case.yaml") << text;
  fs::copy_file(kCase / "start.aero.yaml", bad / "start.aero.yaml");
  for (const auto& e : fs::directory_iterator(kCase))
    if (e.path().extension() == ".csv" && e.path().filename().string().rfind("start.", 0) == 0)
      fs::copy_file(e.path(), bad / e.path().filename());
  EXPECT_EQ(RunAerofit("reconstruct '" + (bad / "case.yaml").string() + "' -o '" +
                           (bad / "out").string() + "'",
                       bad),
            2);
  EXPECT_NE(Read(bad / "stderr.txt").find("missing.csv"), std::string::npos)
      << Read(bad / "stderr.txt");
  EXPECT_FALSE(fs::exists(bad / "out"));
}

}  // namespace
}  // namespace aerofit

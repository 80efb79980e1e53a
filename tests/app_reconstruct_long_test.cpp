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

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/fit_case.hpp"
#include "aerofit/dynamics/wind.hpp"
#include "tests/json_reader.hpp"

namespace aerofit {
namespace app_reconstruct_long_test {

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

// cases/capsule_descent_wind: the same descent through a wind shear (east 5 to 39 m/s,
// north -10 to +10 m/s, truth/wind.csv) that the case does not know; the
// reconstruction estimates the north and east profile at 6 nodes beside the
// database and the biases (issue 13, item 3).
//  - at every node inside the flown altitudes, the estimated wind is within 3 sigma
//    of the truth profile there;
//  - every fitted Mach node the flight covers is within 3 sigma of the truth, and
//    within its sigma of the windless reconstruction of cases/capsule_descent (the
//    same noise, no wind): estimating the wind does not move the database.
// Both reconstructions run here (about 70 s in Release).
TEST(AppReconstructWind, EstimatesTheShearAndLeavesTheDatabase) {
  const fs::path dir = fs::temp_directory_path() / ("aerofit_wind_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path wind_case = fs::path(AEROFIT_SOURCE_DIR) / "cases" / "capsule_descent_wind";
  ASSERT_EQ(RunAerofit("reconstruct '" + (wind_case / "capsule_descent_wind.yaml").string() +
                           "' -o '" + (dir / "wind").string() + "' --quiet",
                       dir),
            0)
      << Read(dir / "stderr.txt");
  ASSERT_EQ(RunAerofit("reconstruct '" + (kCase / "capsule_descent.yaml").string() + "' -o '" +
                           (dir / "calm").string() + "' --quiet",
                       dir),
            0)
      << Read(dir / "stderr.txt");
  testing::Json wind, calm;
  std::string error;
  ASSERT_TRUE(
      testing::JsonParser(Read(dir / "wind" / "reconstruct_summary.json")).Parse(&wind, &error))
      << error;
  ASSERT_TRUE(
      testing::JsonParser(Read(dir / "calm" / "reconstruct_summary.json")).Parse(&calm, &error))
      << error;
  EXPECT_NEAR(wind["statistics"]["reduced_chi_square"].number, 1.0, 0.05);

  // The truth profile, as the simulation flew it (the table's C1 interpolant).
  dynamics::Wind<double> truth;
  {
    std::ifstream in(wind_case / "truth" / "wind.csv");
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#' || line[0] == 'h') continue;
      std::stringstream cells(line);
      double v[4];
      char comma;
      cells >> v[0] >> comma >> v[1] >> comma >> v[2] >> comma >> v[3];
      truth.altitude_m.push_back(v[0]);
      truth.north_m_s.push_back(v[1]);
      truth.east_m_s.push_back(v[2]);
      truth.down_m_s.push_back(v[3]);
    }
  }
  ASSERT_GE(truth.altitude_m.size(), 4u);
  // The flown altitudes, from the best-estimate trajectory.
  double h_min = 1e9, h_max = -1e9;
  {
    std::ifstream in(dir / "wind" / "trajectory_descent.csv");
    std::string header, row;
    std::getline(in, header);
    int h_col = 0;
    for (std::stringstream hs(header); std::getline(hs, row, ',');) {
      if (row == "h_m") break;
      ++h_col;
    }
    while (std::getline(in, row)) {
      std::stringstream rs(row);
      std::string cell;
      for (int c = 0; c <= h_col; ++c) std::getline(rs, cell, ',');
      h_min = std::min(h_min, std::stod(cell));
      h_max = std::max(h_max, std::stod(cell));
    }
  }
  const testing::Json& w = wind["flights"].items.at(0)["wind"];
  int checked = 0;
  for (std::size_t k = 0; k < w["altitude_m"].items.size(); ++k) {
    const double h = w["altitude_m"].items[k].number;
    if (h < h_min || h > h_max) continue;
    const dynamics::Vec3<double> t = truth.Evaluate(h).velocity_planet_m_s;
    const char* names[2] = {"north", "east"};
    for (int c = 0; c < 2; ++c) {
      const double v = w[std::string(names[c]) + "_m_s"].items[k].number;
      const double sigma = w[std::string(names[c]) + "_sigma_m_s"].items[k].number;
      ASSERT_GT(sigma, 0.0) << names[c] << " at " << h;
      EXPECT_LT(std::abs(v - t[c]), 3 * sigma)
          << names[c] << " at " << h << " m: " << v << " +- " << sigma << ", truth " << t[c];
      ++checked;
    }
  }
  EXPECT_GE(checked, 8);  // 30, 35, 40 and 45 km lie inside the flown 25.5-48 km

  // The database: against the truth (3 sigma), and against the windless one (its sigma).
  const auto truth_db =
      data::ReadAeroDatabase((kCase / "truth" / "capsule_descent.aero.yaml").string());
  int compared = 0;
  for (std::size_t i = 0; i < wind["parameters"].items.size(); ++i) {
    const testing::Json& p = wind["parameters"].items[i];
    const testing::Json& q = calm["parameters"].items.at(i);
    ASSERT_EQ(p["name"].string, q["name"].string);
    if (!p["determined"].boolean || p["held_by_regularisation"].boolean) continue;
    if (!q["determined"].boolean || q["held_by_regularisation"].boolean) continue;
    const std::string name = p["name"].string;
    const dynamics::Curve<double>* t = data::CurveByName(truth_db, name.substr(0, name.find('[')));
    ASSERT_NE(t, nullptr) << name;
    const double truth_value = t->values[std::stoi(name.substr(name.find('[') + 1))];
    EXPECT_LT(std::abs(p["value"].number - truth_value), 3 * p["sigma"].number)
        << name << ": " << p["value"].number << " +- " << p["sigma"].number << ", truth "
        << truth_value;
    EXPECT_LT(std::abs(p["value"].number - q["value"].number), p["sigma"].number)
        << name << ": with the wind estimated " << p["value"].number << " +- " << p["sigma"].number
        << ", windless " << q["value"].number;
    ++compared;
  }
  EXPECT_GE(compared, 15);
  fs::remove_all(dir);
}

}  // namespace app_reconstruct_long_test
}  // namespace aerofit

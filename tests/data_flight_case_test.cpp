// The flight case (docs/flight-case.md): the shipped capsule descent reads with
// everything converted and resolved (free Mach nodes, tie, biases, segments, fitted
// channels and their sigmas, the initial guess), and so does its wind variant with
// its wind_estimate block; their truth files agree with the commands that made their
// data; and each bad input gives one InputError at the right file, line and key.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

#include "data/case_file.hpp"
#include "data/flight_case.hpp"
#include "data/input_error.hpp"
#include "data/numbers.hpp"
#include "dynamics/rotation.hpp"
#include "tests/test_lines.hpp"

namespace aerofit {
namespace {

namespace fs = std::filesystem;
using dynamics::Curve;

constexpr double kDeg = data::kRadPerDeg;
const fs::path kCaseDir = fs::path(AEROFIT_SOURCE_DIR) / "cases/capsule_descent";

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(FlightCaseCapsuleDescent, Reads) {
  const data::FlightCase c = data::ReadFlightCase((kCaseDir / "capsule_descent.yaml").string());
  EXPECT_EQ(c.name, "capsule_descent");
  EXPECT_EQ(c.model.body.properties.mass_kg, 70.0);
  EXPECT_EQ(c.model.r_cm_m, Eigen::Vector3d(0, 0, 0.004));
  EXPECT_EQ(c.aero_database_path, (kCaseDir / "start.aero.yaml").string());

  ASSERT_EQ(c.free.size(), 3u);
  EXPECT_EQ(c.free[0].coefficient, "C_A_T");
  EXPECT_EQ(c.free[0].terms, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8}));  // terms: all
  EXPECT_EQ(c.free[0].initial, c.model.aero.c_a_t.values);                    // the starting table
  EXPECT_EQ(c.model.aero.c_a_t.form, Curve<double>::Form::kTable);
  EXPECT_EQ(c.model.aero.c_a_t.nodes.front(), 0.6);  // Mach
  EXPECT_EQ(c.model.aero.c_a_t.nodes.back(), 3.5);
  EXPECT_EQ(c.free[0].initial[0], 1.2);
  EXPECT_EQ(c.free[1].coefficient, "C_m_q_plus_alpha_dot");
  EXPECT_EQ(c.free[1].terms.size(), 9u);
  EXPECT_EQ(c.free[2].coefficient, "C_m0_T");
  EXPECT_EQ(c.free[2].terms, (std::vector<int>{2, 7, 12, 17, 22}));
  EXPECT_EQ(c.free[2].initial[0], -0.0104);  // Mach 0.6, alpha_t 10 deg
  EXPECT_TRUE(std::isinf(c.free[1].lower[0]));
  EXPECT_TRUE(c.tie_yaw_to_pitch);
  EXPECT_EQ(c.model.aero.c_n_r_minus_beta_dot.values, c.model.aero.c_m_q_plus_alpha_dot.values);

  EXPECT_EQ(c.regularisation_weight, 1.0);
  EXPECT_TRUE(c.gyro_bias);
  EXPECT_TRUE(c.accel_bias);
  EXPECT_FALSE(c.density_scale_free);
  EXPECT_EQ(c.density_scale_initial, 1.0);
  EXPECT_EQ(c.segment_count, 20);

  for (int ch = 0; ch < data::kFlightChannels; ++ch) {
    const bool fitted = ch == data::kFlightX || ch == data::kFlightY || ch == data::kFlightZ ||
                        (ch >= data::kFlightP && ch <= data::kFlightAz);
    EXPECT_EQ(c.fitted[ch], fitted) << data::kFlightChannelSiNames[ch];
    if (!fitted) {
      EXPECT_EQ(c.default_sigma[ch], 0.0);
    }
  }
  EXPECT_EQ(c.default_sigma[data::kFlightX], 5.0);
  EXPECT_EQ(c.default_sigma[data::kFlightQ], 0.02 * kDeg);
  EXPECT_EQ(c.default_sigma[data::kFlightAz], 0.01);

  ASSERT_TRUE(c.initial_state.has_value());
  EXPECT_EQ((*c.initial_state)[dynamics::kPositionIndex + 2], -48200.0);
  EXPECT_EQ(c.settings.max_iterations, 100);
  EXPECT_EQ(c.settings.simulation.relative_tolerance, 1e-9);

  ASSERT_EQ(c.flights.size(), 1u);
  const data::FlightCaseFlight& f = c.flights[0];
  EXPECT_EQ(f.id, "descent");
  EXPECT_EQ(f.data_path, (kCaseDir / "descent.csv").string());
  ASSERT_EQ(f.data.rows.size(), 6001u);  // 0 to 60 s at 100 Hz
  EXPECT_EQ(f.data.rows.front().t_s, 0.0);
  EXPECT_EQ(f.data.rows.back().t_s, 60.0);
  EXPECT_EQ(f.data.Count(data::kFlightQ), 6001);
  EXPECT_EQ(f.data.Count(data::kFlightX), 61);  // 1 Hz
  ASSERT_TRUE(f.initial_state.has_value());     // the case's
  EXPECT_EQ(*f.initial_state, *c.initial_state);
  for (const data::FlightDataRow& r : f.data.rows)
    for (int ch = 0; ch < data::kFlightChannels; ++ch)
      if (r.present[ch]) {
        ASSERT_EQ(r.sigma[ch], c.default_sigma[ch]) << "line " << r.line;
      }
  EXPECT_FALSE(c.wind_estimate.given);  // the wind (none) is held
  // 9 + 9 + 5 terms, 3 + 3 biases, 20 segments x 12.
  EXPECT_EQ(data::FlightCaseParameterCount(c), 23 + 6 + 240);
}

// The wind variant (docs/capsule-descent-case.md, "The wind variant"): the same
// reconstruction, the environment without the truth's wind, and a wind_estimate
// block over the flown altitudes.
TEST(FlightCaseCapsuleDescent, WindVariantReads) {
  const fs::path dir = fs::path(AEROFIT_SOURCE_DIR) / "cases/capsule_descent_wind";
  const data::FlightCase c = data::ReadFlightCase((dir / "capsule_descent_wind.yaml").string());
  const data::FlightCase base = data::ReadFlightCase((kCaseDir / "capsule_descent.yaml").string());
  EXPECT_EQ(c.name, "capsule_descent_wind");
  EXPECT_TRUE(c.model.wind.IsZero());  // the reconstruction does not know the wind
  const data::WindEstimate& w = c.wind_estimate;
  ASSERT_TRUE(w.given);
  EXPECT_EQ(w.altitude_m, (std::vector<double>{25000, 30000, 35000, 40000, 45000, 50000}));
  EXPECT_EQ(w.free, (std::array<bool, 3>{true, true, false}));
  EXPECT_EQ(w.smoothness_m_s, 5.0);
  // Everything else as the case without wind.
  ASSERT_EQ(c.free.size(), base.free.size());
  for (std::size_t i = 0; i < c.free.size(); ++i) {
    EXPECT_EQ(c.free[i].coefficient, base.free[i].coefficient);
    EXPECT_EQ(c.free[i].terms, base.free[i].terms);
    EXPECT_EQ(c.free[i].initial, base.free[i].initial);
  }
  EXPECT_EQ(c.tie_yaw_to_pitch, base.tie_yaw_to_pitch);
  EXPECT_EQ(c.regularisation_weight, base.regularisation_weight);
  EXPECT_EQ(c.gyro_bias, base.gyro_bias);
  EXPECT_EQ(c.accel_bias, base.accel_bias);
  EXPECT_EQ(c.density_scale_free, base.density_scale_free);
  EXPECT_EQ(c.segment_count, base.segment_count);
  EXPECT_EQ(c.fitted, base.fitted);
  EXPECT_EQ(c.default_sigma, base.default_sigma);
  ASSERT_TRUE(c.initial_state.has_value());
  EXPECT_EQ(*c.initial_state, *base.initial_state);
  ASSERT_EQ(c.flights.size(), 1u);
  EXPECT_EQ(c.flights[0].data.rows.size(), 6001u);  // 0 to 60 s at 100 Hz
  // The base case's parameters and 2 components x 6 nodes of the one flight.
  EXPECT_EQ(data::FlightCaseParameterCount(c), data::FlightCaseParameterCount(base) + 12);
  // The truth flies a profile on the estimated nodes, with no vertical wind, and
  // the capsule and the entry state of the descent's truth.
  const data::CaseFile truth = data::ReadCase((dir / "truth/descent.yaml").string());
  const data::CaseFile base_truth = data::ReadCase((kCaseDir / "truth/descent.yaml").string());
  EXPECT_EQ(truth.model.wind.altitude_m, w.altitude_m);
  EXPECT_EQ(truth.model.wind.down_m_s, std::vector<double>(w.altitude_m.size(), 0.0));
  EXPECT_TRUE(base_truth.model.wind.IsZero());
  EXPECT_EQ(truth.initial_state, base_truth.initial_state);
  EXPECT_EQ(truth.model.aero.c_a_t.values, base_truth.model.aero.c_a_t.values);
}

// The truth of the sensors (truth/sensors.yaml) is what make_data.sh gave simulate,
// and the case's header and the truth case's header say the same command; so for
// the wind variant in `dir`, measured by the same sensors.
void ExpectTruthAgreesWithTheCommands(const fs::path& dir, const std::string& case_file) {
  SCOPED_TRACE(dir.string());
  const YAML::Node truth = YAML::LoadFile((kCaseDir / "truth/sensors.yaml").string());
  auto three = [&](const char* group, const char* a, const char* b, const char* c) {
    const YAML::Node g = truth["imu"][group];
    return data::FormatExact(g[a].as<double>()) + "," + data::FormatExact(g[b].as<double>()) + "," +
           data::FormatExact(g[c].as<double>());
  };
  const std::string gyro = "--gyro-bias-deg-s=" + three("gyro_bias_deg_s", "p", "q", "r");
  const std::string accel = "--accel-bias-m-s2=" + three("accel_bias_m_s2", "ax", "ay", "az");
  const std::string gyro_noise =
      "--gyro-noise-deg-s " + data::FormatExact(truth["imu"]["gyro_noise_deg_s"].as<double>());
  const std::string accel_noise =
      "--accel-noise-m-s2 " + data::FormatExact(truth["imu"]["accel_noise_m_s2"].as<double>());
  const std::string position =
      "--position-noise-m " + data::FormatExact(truth["position"]["noise_m"].as<double>());
  const std::string seed = "--noise-seed " + std::to_string(truth["noise_seed"].as<int>());
  for (const std::string& file :
       {std::string("make_data.sh"), case_file, std::string("truth/descent.yaml")}) {
    SCOPED_TRACE(file);
    const std::string text = ReadText(dir / file);
    for (const std::string& option : {gyro, accel, gyro_noise, accel_noise, position, seed})
      EXPECT_NE(text.find(option), std::string::npos) << option;
  }
  // The flight case's sigmas are the noise levels.
  const data::FlightCase c = data::ReadFlightCase((dir / case_file).string());
  EXPECT_EQ(c.default_sigma[data::kFlightP], truth["imu"]["gyro_noise_deg_s"].as<double>() * kDeg);
  EXPECT_EQ(c.default_sigma[data::kFlightAx], truth["imu"]["accel_noise_m_s2"].as<double>());
  EXPECT_EQ(c.default_sigma[data::kFlightZ], truth["position"]["noise_m"].as<double>());
}

TEST(FlightCaseCapsuleDescent, TruthAgreesWithTheCommandsThatMadeTheData) {
  ExpectTruthAgreesWithTheCommands(kCaseDir, "capsule_descent.yaml");
  const fs::path wind = fs::path(AEROFIT_SOURCE_DIR) / "cases/capsule_descent_wind";
  ExpectTruthAgreesWithTheCommands(wind, "capsule_descent_wind.yaml");
  // The wind variant's truth flies the wind table.
  const std::string truth = ReadText(wind / "truth/descent.yaml");
  EXPECT_NE(truth.find("wind: {model: table, file: wind.csv}"), std::string::npos);
}

// --- bad input ----------------------------------------------------------------------

// Line numbers below refer to this text (1-based). The aero database is the
// shipped start.aero.yaml, named by its absolute path (@AERO@).
const std::vector<std::string> kCase = {
    "name: flight-test",                                       // 1
    "vehicle:",                                                // 2
    "  mass_kg: 70",                                           // 3
    "  ixx_kg_m2: 5",                                          // 4
    "  iyy_kg_m2: 3.6",                                        // 5
    "  izz_kg_m2: 3.6",                                        // 6
    "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0.004}",  // 7
    "environment:",                                            // 8
    "  gravity: {preset: earth}",                              // 9
    "  atmosphere: {model: us1976}",                           // 10
    "aero: @AERO@",                                            // 11
    "free:",                                                   // 12
    "  - {coefficient: C_A_T, terms: all}",                    // 13
    "  - {coefficient: C_m_q_plus_alpha_dot, terms: [3, 4]}",  // 14
    "tie_yaw_to_pitch: true",                                  // 15
    "regularisation: {weight: 0.5}",                           // 16
    "biases: {gyro: true, accelerometer: false}",              // 17
    "density_scale: {free: true, initial: 0.9}",               // 18
    "segments: {count: 2}",                                    // 19
    "sigmas:",                                                 // 20
    "  x_m: 5",                                                // 21
    "  z_m: 5",                                                // 22
    "  q_rad_s: 0.001",                                        // 23
    "  ax_m_s2: 0.01",                                         // 24
    "initial_state:",                                          // 25
    "  position_m: {x_m: 0, y_m: 0, altitude_m: 30000}",       // 26
    "  speed_m_s: 500",                                        // 27
    "  alpha_deg: 2",                                          // 28
    "  psi_deg: 0",                                            // 29
    "  theta_deg: -30",                                        // 30
    "  phi_deg: 0",                                            // 31
    "  p_deg_s: 0",                                            // 32
    "  q_deg_s: 0",                                            // 33
    "  r_deg_s: 0",                                            // 34
    "settings: {max_iterations: 7}",                           // 35
    "flights:",                                                // 36
    "  - {id: one, data: one.csv}",                            // 37
    "  - id: two",                                             // 38
    "    data: two.csv",                                       // 39
    "    initial_state:",                                      // 40
    "      t0_s: 1",                                           // 41
    "      position_m: {x_m: 0, y_m: 0, z_m: -29000}",         // 42
    "      speed_m_s: 400",                                    // 43
    "      psi_deg: 0",                                        // 44
    "      theta_deg: -40",                                    // 45
    "      phi_deg: 0",                                        // 46
    "      p_deg_s: 0",                                        // 47
    "      q_deg_s: 0",                                        // 48
    "      r_deg_s: 0",                                        // 49
};

using aerofit::testing::Lines;

/// A 10 Hz IMU (q, ax) with position every 10th row, `rows` rows from t0.
std::string ImuData(double t0, int rows, bool with_z = true) {
  std::string s = "t_s,x_m,y_m,z_m,q_deg_s,ax_m_s2,sigma_q_deg_s\n";
  for (int k = 0; k < rows; ++k) {
    s += data::FormatExact(t0 + k / 10.0);
    if (k % 10 == 0)
      s += "," + std::to_string(k * 50) + ",0," + (with_z ? "-30000" : "");
    else
      s += ",,,";
    s += ",1.5,-12," + std::string(k == 3 ? "0.5" : "") + "\n";
  }
  return s;
}

class FlightCaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("aerofit_flight_case_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    case_ = Lines{kCase};
    case_.Set(11, "aero: " + (kCaseDir / "start.aero.yaml").string());
    Write("one.csv", ImuData(0.0, 40));
    Write("two.csv", ImuData(1.0, 30));
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return Path(name);
  }
  data::FlightCase Read() { return data::ReadFlightCase(Write("case.yaml", case_.Text())); }

  data::InputError ReadError() {
    try {
      Read();
    } catch (const data::InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no InputError thrown";
    return data::InputError("", -1, "", "");
  }

  void Expect(const data::InputError& e, int line, const std::string& key,
              const std::string& message_part, const std::string& file = "case.yaml") const {
    EXPECT_EQ(e.file(), Path(file)) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(e.message().find(message_part), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }

  fs::path dir_;
  Lines case_;
};

TEST_F(FlightCaseTest, ReadsEverythingConverted) {
  const data::FlightCase c = Read();
  EXPECT_EQ(c.name, "flight-test");
  ASSERT_EQ(c.free.size(), 2u);
  EXPECT_EQ(c.free[0].terms.size(), 9u);
  EXPECT_EQ(c.free[1].terms, (std::vector<int>{3, 4}));
  EXPECT_EQ(c.regularisation_weight, 0.5);
  EXPECT_TRUE(c.gyro_bias);
  EXPECT_FALSE(c.accel_bias);
  EXPECT_TRUE(c.density_scale_free);
  EXPECT_EQ(c.density_scale_initial, 0.9);
  EXPECT_EQ(c.segment_count, 2);
  EXPECT_TRUE(c.fitted[data::kFlightQ]);
  EXPECT_FALSE(c.fitted[data::kFlightY]);  // in the file, not fitted
  EXPECT_EQ(c.default_sigma[data::kFlightQ], 0.001);
  EXPECT_EQ(c.settings.max_iterations, 7);
  ASSERT_EQ(c.flights.size(), 2u);
  const data::FlightCaseFlight& one = c.flights[0];
  EXPECT_EQ(one.data.rows.size(), 40u);
  EXPECT_EQ(one.data.rows[0].sigma[data::kFlightQ], 0.001);       // the default
  EXPECT_EQ(one.data.rows[3].sigma[data::kFlightQ], 0.5 * kDeg);  // the row's own
  EXPECT_EQ(one.data.rows[0].sigma[data::kFlightX], 5.0);
  EXPECT_EQ(one.data.rows[0].sigma[data::kFlightY], 0.0);  // not fitted: as in the file
  ASSERT_TRUE(one.initial_state.has_value());              // the case's
  EXPECT_EQ((*one.initial_state)[dynamics::kPositionIndex + 2], -30000.0);
  EXPECT_NEAR((*one.initial_state)[dynamics::kVelocityIndex + 2], 500 * std::sin(2 * kDeg), 1e-12);
  ASSERT_TRUE(c.flights[1].initial_state.has_value());  // its own
  EXPECT_EQ((*c.flights[1].initial_state)[dynamics::kPositionIndex + 2], -29000.0);
  EXPECT_FALSE(c.wind_estimate.given);
  EXPECT_EQ(c.wind_estimate.free, (std::array<bool, 3>{}));
  // 9 + 2 terms, 3 gyro biases, 1 density scale, 2 flights x 2 segments x 12.
  EXPECT_EQ(data::FlightCaseParameterCount(c), 11 + 3 + 1 + 48);
}

// `wind_estimate:` the nodes, the free components and the smoothness, read as given.
TEST_F(FlightCaseTest, WindEstimateBlock) {
  case_.lines.push_back("wind_estimate:");                                // 50
  case_.lines.push_back("  altitude_m: [15000, 20000, 25000, 30000.5]");  // 51
  case_.lines.push_back("  components: [down, north, east]");             // 52
  case_.lines.push_back("  smoothness_m_s: 2.0");                         // 53
  const data::FlightCase c = Read();
  const data::WindEstimate& w = c.wind_estimate;
  EXPECT_TRUE(w.given);
  EXPECT_EQ(w.line, 50);
  EXPECT_EQ(w.altitude_m, (std::vector<double>{15000, 20000, 25000, 30000.5}));
  EXPECT_EQ(w.free, (std::array<bool, 3>{true, true, true}));
  EXPECT_EQ(w.smoothness_m_s, 2.0);
  // As ReadsEverythingConverted, and 3 components x 4 nodes for each of 2 flights.
  EXPECT_EQ(data::FlightCaseParameterCount(c), 11 + 3 + 1 + 48 + 24);

  case_.Set(52, "  components: [east]");
  EXPECT_EQ(Read().wind_estimate.free, (std::array<bool, 3>{false, true, false}));
  EXPECT_EQ(data::FlightCaseParameterCount(Read()), 11 + 3 + 1 + 48 + 8);
}

// Without `components` north and east are free; without `smoothness_m_s` there is no
// smoothing. A flow mapping reads the same.
TEST_F(FlightCaseTest, WindEstimateDefaults) {
  case_.lines.push_back("wind_estimate: {altitude_m: [20000, 30000]}");  // 50
  const data::WindEstimate w = Read().wind_estimate;
  EXPECT_TRUE(w.given);
  EXPECT_EQ(w.line, 50);
  EXPECT_EQ(w.altitude_m, (std::vector<double>{20000, 30000}));
  EXPECT_EQ(w.free, (std::array<bool, 3>{true, true, false}));  // north, east
  EXPECT_EQ(w.smoothness_m_s, 0.0);
}

TEST_F(FlightCaseTest, WindEstimateBadInput) {
  const Lines good = case_;
  auto block = [&](const std::vector<std::string>& lines) {
    case_ = good;
    case_.lines.push_back("wind_estimate:");  // 50
    for (const std::string& l : lines) case_.lines.push_back(l);
  };
  // The nodes: at least 2, finite, strictly increasing (the element at its line).
  block({"  altitude_m: [15000]"});
  Expect(ReadError(), 51, "wind_estimate.altitude_m", "at least 2 nodes, got 1");
  block({"  altitude_m: []"});
  Expect(ReadError(), 51, "wind_estimate.altitude_m", "at least 2 nodes, got 0");
  block({"  components: [north]"});
  Expect(ReadError(), 50, "wind_estimate.altitude_m", "missing (required)");
  block({"  altitude_m: 15000"});
  Expect(ReadError(), 51, "wind_estimate.altitude_m", "expected a list of numbers");
  block({"  altitude_m:",  // 51
         "    - 15000",    // 52
         "    - 20000",    // 53
         "    - 20000"});  // 54
  Expect(ReadError(), 54, "wind_estimate.altitude_m[2]",
         "must be strictly increasing: 20000 follows 20000");
  block({"  altitude_m:",  // 51
         "    - 15000",    // 52
         "    - 25000",    // 53
         "    - 20000"});  // 54
  Expect(ReadError(), 54, "wind_estimate.altitude_m[2]",
         "must be strictly increasing: 20000 follows 25000");
  block({"  altitude_m:",  // 51
         "    - 15000",    // 52
         "    - .inf"});   // 53
  Expect(ReadError(), 53, "wind_estimate.altitude_m[1]", "expected a finite number, got '.inf'");
  block({"  altitude_m: [15000, .nan]"});
  Expect(ReadError(), 51, "wind_estimate.altitude_m[1]", "expected a finite number, got '.nan'");

  // The components: north, east, down, each once, at least one.
  block({"  altitude_m: [15000, 20000]", "  components: [north, up]"});
  Expect(ReadError(), 52, "wind_estimate.components[1]",
         "unknown component 'up': use north, east or down");
  block({"  altitude_m: [15000, 20000]", "  components: [North]"});
  Expect(ReadError(), 52, "wind_estimate.components[0]", "unknown component 'North'");
  block({"  altitude_m: [15000, 20000]",  // 51
         "  components:",                 // 52
         "    - east",                    // 53
         "    - down",                    // 54
         "    - east"});                  // 55
  Expect(ReadError(), 55, "wind_estimate.components[2]",
         "east given twice (first at components[0])");
  block({"  altitude_m: [15000, 20000]", "  components: []"});
  Expect(ReadError(), 52, "wind_estimate.components", "empty: name at least one");
  block({"  altitude_m: [15000, 20000]", "  components: east"});
  Expect(ReadError(), 52, "wind_estimate.components", "expected a list of components");
  block({"  altitude_m: [15000, 20000]", "  components: [[east]]"});
  Expect(ReadError(), 52, "wind_estimate.components[0]", "expected a component name");

  // The smoothness: finite and > 0 when given.
  block({"  altitude_m: [15000, 20000]", "  smoothness_m_s: 0"});
  Expect(ReadError(), 52, "wind_estimate.smoothness_m_s", "must be positive");
  block({"  altitude_m: [15000, 20000]", "  smoothness_m_s: -2"});
  Expect(ReadError(), 52, "wind_estimate.smoothness_m_s", "must be positive");
  block({"  altitude_m: [15000, 20000]", "  smoothness_m_s: .inf"});
  Expect(ReadError(), 52, "wind_estimate.smoothness_m_s", "expected a finite number");
  block({"  altitude_m: [15000, 20000]", "  smoothness_m_s: .nan"});
  Expect(ReadError(), 52, "wind_estimate.smoothness_m_s", "expected a finite number");

  // Unknown and repeated keys.
  block({"  altitude_m: [15000, 20000]", "  smoothness: 2"});
  Expect(ReadError(), 52, "wind_estimate.smoothness", "smoothness_m_s");
  block({"  altitude_m: [15000, 20000]", "  nodes_m: [1, 2]"});
  Expect(ReadError(), 52, "wind_estimate.nodes_m", "unknown key");
  block({"  altitude_m: [15000, 20000]", "  altitude_m: [15000, 30000]"});
  Expect(ReadError(), 52, "wind_estimate.altitude_m", "repeated");
  case_ = good;
  case_.lines.push_back("wind_estimates: {altitude_m: [15000, 20000]}");
  Expect(ReadError(), 50, "wind_estimates", "did you mean wind_estimate?");
  case_ = good;
  case_.lines.push_back("wind_estimate: [15000, 20000]");
  Expect(ReadError(), 50, "wind_estimate", "");
}

TEST_F(FlightCaseTest, NoInitialStateOrOptionalBlocks) {
  for (int line = 34; line >= 25; --line) case_.Erase(line);  // initial_state
  for (int line = 19; line >= 16; --line) case_.Erase(line);  // regularisation ... segments
  const data::FlightCase c = Read();
  EXPECT_FALSE(c.initial_state.has_value());
  EXPECT_FALSE(c.flights[0].initial_state.has_value());
  EXPECT_TRUE(c.flights[1].initial_state.has_value());
  EXPECT_EQ(c.regularisation_weight, 0.0);
  EXPECT_FALSE(c.gyro_bias);
  EXPECT_FALSE(c.density_scale_free);
  EXPECT_EQ(c.density_scale_initial, 1.0);
  EXPECT_EQ(c.segment_count, 1);
}

// The dispersions block of a fit case (docs/fit-case.md), for aerofit disperse, is
// read the same way; the reconstruction ignores it.
TEST_F(FlightCaseTest, DispersionsBlock) {
  EXPECT_FALSE(Read().dispersions.given);
  case_.lines.push_back("dispersions:");                                // 50
  case_.lines.push_back("  aero: none");                                // 51
  case_.lines.push_back("  initial_state: {attitude_deg: [1, 0, 2]}");  // 52
  case_.lines.push_back("  density_relative: 0.05");                    // 53
  case_.lines.push_back("  wind: {down_m_s: 0.5}");                     // 54
  const data::Dispersions d = Read().dispersions;
  EXPECT_TRUE(d.given);
  EXPECT_EQ(d.line, 50);
  EXPECT_FALSE(d.aero_from_fit);
  EXPECT_EQ(d.attitude_rad, (std::array<double, 3>{1 * kDeg, 0, 2 * kDeg}));
  EXPECT_EQ(d.density_relative, 0.05);
  EXPECT_EQ(d.wind_ned_m_s, (std::array<double, 3>{0, 0, 0.5}));
  case_.Set(53, "  density_relative: -0.05");
  Expect(ReadError(), 53, "dispersions.density_relative", "must be a positive 1-sigma");
}

TEST_F(FlightCaseTest, UnknownKeys) {
  case_.Set(19, "segment: {count: 2}");
  Expect(ReadError(), 19, "segment", "did you mean segments?");
  case_ = Lines{kCase};
  case_.Set(11, "aero: " + (kCaseDir / "start.aero.yaml").string());
  case_.Set(17, "biases: {gyros: true}");
  Expect(ReadError(), 17, "biases.gyros", "did you mean gyro?");
  case_.Set(17, "biases: {gyro: true}");
  case_.Set(37, "  - {id: one, data: one.csv, conditions: {}}");
  Expect(ReadError(), 37, "flights[0].conditions", "unknown key");
}

TEST_F(FlightCaseTest, SigmaKeys) {
  case_.Set(23, "  q: 0.001");
  Expect(ReadError(), 23, "sigmas.q", "a unit is required, use q_deg_s or q_rad_s");
  case_.Set(23, "  q_deg: 0.001");
  Expect(ReadError(), 23, "sigmas.q_deg", "unit not accepted here, use q_deg_s or q_rad_s");
  case_.Set(23, "  position_m: 5");
  Expect(ReadError(), 23, "sigmas.position_m", "not a flight-data channel");
  case_.Set(23, "  q_rad_s: 0");
  Expect(ReadError(), 23, "sigmas.q_rad_s", "must be positive");
  case_.Set(23, "  q_rad_s: 0.001");
  case_.Insert(24, "  q_deg_s: 0.05");
  Expect(ReadError(), 24, "sigmas.q_deg_s", "give q_rad_s or q_deg_s, not both");
}

TEST_F(FlightCaseTest, FittedChannelNotInAFlightsFile) {
  case_.Insert(24, "  phi_deg: 0.1");
  Expect(ReadError(), 38, "flights[0].data",
         "flight one: the fitted channel phi_deg (sigmas.phi_deg, line 24) has no column in " +
             Path("one.csv"));
  case_ = Lines{kCase};
  case_.Set(11, "aero: " + (kCaseDir / "start.aero.yaml").string());
  Write("two.csv", ImuData(1.0, 30, /*with_z=*/false));  // a z_m column, all empty
  Expect(ReadError(), 39, "flights[1].data",
         "fitted channel z_m (sigmas.z_m, line 22) has no value");
}

TEST_F(FlightCaseTest, BadBlocks) {
  case_.Set(16, "regularisation: {weight: -1}");
  Expect(ReadError(), 16, "regularisation.weight", "must not be negative");
  case_.Set(16, "regularisation: {weight: 0}");
  case_.Set(18, "density_scale: {free: true, initial: 0}");
  Expect(ReadError(), 18, "density_scale.initial", "must be positive");
  case_.Set(18, "density_scale: {free: false}");
  case_.Set(17, "biases: {gyro: true, accelerometer: true}");
  case_.Set(24, "  x_m: 5");  // no accelerometer channel left
  case_.Set(21, "  y_m: 5");
  Expect(ReadError(), 17, "biases.accelerometer", "needs an accelerometer channel to fit");
  case_.Set(17, "biases: {gyro: true}");
  case_.Set(24, "  ax_m_s2: 0.01");
  case_.Set(23, "  vx_m_s: 1");
  Expect(ReadError(), 17, "biases.gyro", "needs a gyro channel to fit");
  case_.Set(23, "  q_rad_s: 0.001");
  case_.Set(21, "  x_m: 5");
  case_.Set(18, "density_scale: {free: maybe}");
  Expect(ReadError(), 18, "density_scale.free", "");
  case_.Set(18, "density_scale: {free: false}");
  case_.Set(19, "segments: {count: 0}");
  Expect(ReadError(), 19, "segments.count", "must be from 1");
  case_.Set(19, "segments: {count: 1.5}");
  Expect(ReadError(), 19, "segments.count", "");
  case_.Set(19, "segments: {count: 1}");
  case_.Set(13, "  - {coefficient: C_A_T, terms: most}");
  Expect(ReadError(), 13, "free[0].terms", "expected a list of term indices, or all");
  case_.Set(13, "  - {coefficient: C_A_T, terms: [9]}");
  Expect(ReadError(), 13, "free[0].terms[0]", "term 9 of C_A_T does not exist");
  case_.Set(13, "  - {coefficient: C_n_r_minus_beta_dot}");
  Expect(ReadError(), 13, "free[0].coefficient", "tie_yaw_to_pitch makes");
}

TEST_F(FlightCaseTest, Flights) {
  case_.Set(37, "  - {id: two, data: one.csv}");
  Expect(ReadError(), 38, "flights[1].id", "repeated (first at line 37)");
  case_.Set(37, "  - {id: 'a b', data: one.csv}");
  Expect(ReadError(), 37, "flights[0].id", "letters, digits");
  case_.Set(37, "  - {id: one, data: missing.csv}");
  Expect(ReadError(), 0, "", "cannot read file", "missing.csv");
  case_.Set(37, "  - {id: one, data: one.csv}");
  Write("one.csv", "t_s,q_deg_s\n0,1\n0.1,1\n0.2,1\n0.3,1\n5,1\n");  // the file is checked
  Expect(ReadError(), 6, "t_s (column 1)", "a gap in the data", "one.csv");
  for (int line = 49; line >= 36; --line) case_.Erase(line);
  case_.Insert(36, "flights: []");
  Expect(ReadError(), 36, "flights", "at least one");
}

TEST_F(FlightCaseTest, InitialStateTimeIsTheFirstSample) {
  case_.Set(41, "      t0_s: 1.5");
  Expect(ReadError(), 41, "flights[1].initial_state.t0_s",
         "the initial state is at the first sample of flight two, t = 1 s");
  case_.Set(41, "      t0_s: 1");
  case_.Insert(26, "  t0_s: 0");  // the case's applies to flight one at 0 s: fine
  EXPECT_NO_THROW(Read());
  case_.Set(26, "  t0_s: 0.5");
  Expect(ReadError(), 26, "initial_state.t0_s", "first sample of flight one, t = 0 s");
  case_.Set(26, "  speed: 3");
  Expect(ReadError(), 26, "initial_state.speed", "");
}

TEST_F(FlightCaseTest, FewerSamplesThanParameters) {
  // One flight of 10 rows: 10 q + 10 ax + 1 x + 1 z = 22 values, its 2 segments alone
  // have 24 state parameters.
  Write("one.csv", ImuData(0.0, 10));
  Expect(ReadError(), 37, "flights[0].id", "flight one has 22 values of the fitted channels");
  // Enough for each flight's states (16 values, 12 parameters with 1 segment), but
  // not with the 11 aero terms and 4 others.
  Write("one.csv", ImuData(0.0, 7));
  Write("two.csv", ImuData(1.0, 7));
  case_.Set(19, "segments: {count: 1}");
  Expect(ReadError(), 12, "free", "the reconstruction has 39 parameters");
}

// --- static pressure and GNSS ------------------------------------------------------

/// 40 rows at 10 Hz of q, ax, x, a static pressure and a GNSS fix in every row at
/// the site (39.39 N, 75.5 W), 1e-5 deg of latitude apart, except: the fixes of
/// rows 5 and 6 repeat row 4's (stale), rows 10-12 have 4 satellites (sparse below
/// 6), row 20 no satellite count (kept), row 30 no height (no down).
std::string SensorData(double t0) {
  std::string s = "t_s,q_deg_s,ax_m_s2,x_m,p_pa,lat_deg,lon_deg,gnss_h_m,gnss_satellites\n";
  for (int k = 0; k < 40; ++k) {
    const int fix = (k == 5 || k == 6) ? 4 : k;
    s += data::FormatExact(t0 + k / 10.0) + ",1.5,-12," +
         (k % 10 == 0 ? std::to_string(k * 50) : "") + ",1200," +
         data::FormatExact(39.39 + 1e-5 * fix) + ",-75.5," +
         (k == 30 ? "" : data::FormatExact(30000.0 - fix)) + "," +
         (k == 20                ? ""
          : (k >= 10 && k <= 12) ? "4"
                                 : "9") +
         "\n";
  }
  return s;
}

TEST_F(FlightCaseTest, GnssFixesConvertedAtTheSiteStaleAndSparseDroppedAndCounted) {
  Write("one.csv", SensorData(0.0));
  Write("two.csv", SensorData(1.0));
  case_.Set(16, "site: {latitude_deg: 39.39, longitude_deg: -75.5, elevation_m: 0}");
  case_.Set(18, "gnss: {min_satellites: 6, latency_s: {free: true, initial: 0.1}}");
  case_.Set(22, "  gnss_n_m: 3");
  const data::FlightCase c = Read();
  EXPECT_TRUE(c.gnss.site_given);
  EXPECT_EQ(c.gnss.min_satellites, 6);
  EXPECT_TRUE(c.gnss.latency_free);
  EXPECT_EQ(c.gnss.latency_initial_s, 0.1);
  for (const auto& f : c.flights) {
    EXPECT_EQ(f.gnss_counts.fixes, 40);
    EXPECT_EQ(f.gnss_counts.stale, 2);   // rows 5, 6
    EXPECT_EQ(f.gnss_counts.sparse, 3);  // rows 10, 11, 12
    EXPECT_EQ(f.gnss_counts.used, 35);
    EXPECT_EQ(f.data.Count(data::kFlightGnssNorth), 35);
    EXPECT_EQ(f.data.Count(data::kFlightGnssDown), 34);  // row 30 has no height
    // Row 0 is at the site, 30 km up: straight up along the normal, to rounding.
    const auto& r0 = f.data.rows[0];
    EXPECT_NEAR(r0.value[data::kFlightGnssNorth], 0.0, 1e-6);
    EXPECT_NEAR(r0.value[data::kFlightGnssEast], 0.0, 1e-6);
    EXPECT_NEAR(r0.value[data::kFlightGnssDown], -30000.0, 1e-6);
    EXPECT_FALSE(f.data.rows[5].present[data::kFlightGnssNorth]);
    EXPECT_FALSE(f.data.rows[11].present[data::kFlightGnssNorth]);
    EXPECT_TRUE(f.data.rows[20].present[data::kFlightGnssNorth]);
    // 7e-5 deg of latitude: 1850.39 m per arc-minute at 39.39 N (M = 6361163 m, the
    // check in data_flight_data_test), 30 km up (M + h) / M = 1.00472 longer: 7.8084 m
    // (the chord's projection shorter by 1e-9 of it), to 1 mm.
    EXPECT_NEAR(f.data.rows[7].value[data::kFlightGnssNorth],
                7e-5 * 60 * 1850.39 * (6361163.0 + 30000.0 - 7) / 6361163.0, 1e-3);
    EXPECT_EQ(f.data.rows[7].sigma[data::kFlightGnssNorth], 3.0);  // the case's default
    EXPECT_EQ(f.data.rows[1].value[data::kFlightStaticPressure], 1200.0);
  }
}

TEST_F(FlightCaseTest, GnssWithoutASiteIsBadInput) {
  Write("one.csv", SensorData(0.0));
  Write("two.csv", SensorData(1.0));
  // Fitted without a site: the case's sigmas.
  case_.Set(22, "  gnss_n_m: 3");
  Expect(ReadError(), 20, "sigmas", "GNSS channels are fitted but the case has no site:");
  // Not fitted, but in the file: the file's lat_deg column.
  case_.Set(22, "  z_m: 5");
  const data::InputError e = ReadError();
  EXPECT_EQ(e.file(), Path("one.csv"));
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.key(), "lat_deg (column 6)");
  EXPECT_NE(e.message().find("GNSS fixes need a site:"), std::string::npos) << e.what();
  case_.Set(16, "site: {latitude_deg: 91, longitude_deg: 0}");
  Expect(ReadError(), 16, "site.latitude_deg", "must be in [-90, 90] deg");
  case_.Set(16, "site: {latitude_deg: 39, longitude_deg: 0}");
  case_.Set(18, "gnss: {latency_s: {free: true}}");
  Expect(ReadError(), 18, "gnss.latency_s", "a free latency needs a GNSS channel fitted");
}

TEST_F(FlightCaseTest, StaticSourceBlock) {
  Write("one.csv", SensorData(0.0));
  Write("two.csv", SensorData(1.0));
  case_.Set(16, "site: {latitude_deg: 39.39, longitude_deg: -75.5}");
  case_.Set(17,
            "static_source: {k: {free: true, initial: [0.01, 0.02]}, mach_nodes: [0.5, 2], "
            "lag_s: 0.05}");
  Expect(ReadError(), 17, "static_source.k", "a free K needs the static pressure fitted");
  case_.Set(22, "  p_hpa: 0.05");
  data::FlightCase c = Read();
  EXPECT_TRUE(c.static_source.k_free);
  EXPECT_EQ(c.static_source.mach_nodes, (std::vector<double>{0.5, 2.0}));
  EXPECT_EQ(c.static_source.k_initial, (std::vector<double>{0.01, 0.02}));
  EXPECT_EQ(c.static_source.lag_s, 0.05);
  EXPECT_EQ(c.default_sigma[data::kFlightStaticPressure], 5.0);  // hPa to Pa
  case_.Set(17, "static_source: {k: 0.03}");                     // held, one K
  c = Read();
  EXPECT_FALSE(c.static_source.k_free);
  EXPECT_EQ(c.static_source.k_initial, (std::vector<double>{0.03}));
  case_.Set(17, "static_source: {k: {initial: [0.01]}, mach_nodes: [0.5, 2]}");
  Expect(ReadError(), 17, "static_source.k.initial", "give one K per Mach node (2)");
  case_.Set(17, "static_source: {mach_nodes: [2, 0.5]}");
  Expect(ReadError(), 17, "static_source.mach_nodes[1]", "strictly increasing");
  case_.Set(17, "static_source: {lag_s: -1}");
  Expect(ReadError(), 17, "static_source.lag_s", "must be from 0");
}

// The atmosphere table's optional pressure column and the stated base pressure
// (docs/case-format.md, "Static pressure"): read into the model, and bad input at
// the table's cell or the case's key.
TEST_F(FlightCaseTest, AtmosphereTablePressure) {
  Write("air.csv",
        "h_m,rho_kg_m3,a_m_s,p_pa\n0,1.225,340.3,101325\n20000,0.088,295.1,5529\n"
        "50000,0.001,329.8,80\n");
  case_.Set(10, "  atmosphere: {model: table, file: air.csv}");
  data::FlightCase c = Read();
  EXPECT_NEAR(c.model.atmosphere.Pressure(20000.0), 5529.0, 1e-9);
  EXPECT_NEAR(c.model.atmosphere.Pressure(0.0), 101325.0, 1e-9);
  case_.Set(10, "  atmosphere: {model: table, file: air.csv, base_pressure_pa: 100000}");
  Expect(ReadError(), 10, "environment.atmosphere.base_pressure_pa", "give one or the other");
  Write("air.csv", "h_m,rho_kg_m3,a_m_s,p_pa\n0,1.225,340.3,101325\n20000,0.088,295.1,0\n");
  case_.Set(10, "  atmosphere: {model: table, file: air.csv}");
  Expect(ReadError(), 3, "p_pa (column 4)", "pressure must be positive", "air.csv");
  // Without the column: the hydrostatic integral from the stated first-row pressure.
  Write("air.csv", "h_m,rho_kg_m3,a_m_s\n0,1.225,340.3\n20000,0.088,295.1\n");
  case_.Set(10, "  atmosphere: {model: table, file: air.csv, base_pressure_pa: 100000}");
  c = Read();
  EXPECT_EQ(c.model.atmosphere.Pressure(0.0), 100000.0);
  EXPECT_LT(c.model.atmosphere.Pressure(10000.0), 100000.0);
  case_.Set(10,
            "  atmosphere: {model: constant, rho_kg_m3: 1.2, speed_of_sound_m_s: 340, "
            "base_pressure_pa: -5}");
  Expect(ReadError(), 10, "environment.atmosphere.base_pressure_pa", "must be positive");
}

}  // namespace
}  // namespace aerofit

// The flight case (docs/flight-case.md): the shipped capsule descent reads with
// everything converted and resolved (free Mach nodes, tie, biases, segments, fitted
// channels and their sigmas, the initial guess), and so does its wind variant with
// its wind_estimate block; their truth files agree with the commands that made their
// data; and each bad input gives one InputError at the right file, line and key. The
// `imu:` block: its axis map and quaternion against matrices worked out by hand, and
// its bad input (not a rotation, an unknown axis letter, ...) at its key.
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

#include "aerofit/data/case_file.hpp"
#include "aerofit/data/flight_case.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/dynamics/rotation.hpp"
#include "aerofit/jobs/reconstruct_inputs.hpp"
#include "tests/test_lines.hpp"

namespace aerofit {
namespace data_flight_case_test {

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

// A log as recorded (`sensors:`, aerofit/data/sensor_log.hpp): two files with their own clocks
// and units, a text column, a sign; merged at their common times, cut to the window,
// converted to SI by the factors of the units' definitions (1 ft = 0.3048 m, 1 g =
// 9.80665 m/s^2, exact; deg to rad).
class SensorLogTest : public FlightCaseTest {
 protected:
  void SetUp() override {
    FlightCaseTest::SetUp();
    for (int n = 49; n >= 37; --n) case_.Erase(n);
    const std::vector<std::string> flight = {
        "  - id: one",                                        // 37
        "    window_s: {from: 2.0, to: 7.95}",                // 38
        "    sensors:",                                       // 39
        "      - file: imu.csv",                              // 40
        "        time: {column: ts_ms, unit: ms}",            // 41
        "        columns:",                                   // 42
        "          Gy: {channel: q, unit: deg/s, sign: -1}",  // 43
        "          Ax: {channel: ax, unit: g}",               // 44
        "      - file: pos.csv",                              // 45
        "        time: {column: time, unit: s}",              // 46
        "        columns:",                                   // 47
        "          north_ft: {channel: x, unit: ft}",         // 48
        "          down_ft: {channel: z, unit: ft}",          // 49
    };
    for (std::size_t k = 0; k < flight.size(); ++k) case_.Insert(37 + k, flight[k]);
    std::string imu = "ts_ms,id,Gx,Gy,Gz,Ax,Ay,Az\n";
    for (int k = 0; k < 100; ++k)
      imu += std::to_string(100 * k) + ",IMU0,0.5," + data::FormatExact(Gy(k)) + ",0," +
             data::FormatExact(Ax(k)) + ",0,-1\n";
    Write("imu.csv", imu);
    std::string pos = "time,north_ft,east_ft,down_ft\n";
    for (int k = 0; k < 10; ++k)
      pos += std::to_string(k) + "," + data::FormatExact(North(k)) + ",0," +
             data::FormatExact(-90000.0 + 10.0 * k) + "\n";
    Write("pos.csv", pos);
  }
  static double Gy(int k) { return 0.25 * k - 3.0; }
  static double Ax(int k) { return -1.0 - 0.01 * k; }
  static double North(int k) { return 1000.0 * k; }
};

TEST_F(SensorLogTest, MergesTheFilesInTheWindowInSiUnits) {
  const data::FlightCase c = Read();
  ASSERT_EQ(c.flights.size(), 1u);
  const data::FlightData& d = c.flights[0].data;
  // IMU rows at 0.1 s, 2.0 to 7.9 s: 60; the 1 Hz fixes at 2..7 s fall on IMU rows.
  ASSERT_EQ(d.rows.size(), 60u);
  for (std::size_t i = 0; i < d.rows.size(); ++i) {
    const int k = 20 + static_cast<int>(i);
    const data::FlightDataRow& r = d.rows[i];
    EXPECT_NEAR(r.t_s, 0.1 * k, 1e-12);
    EXPECT_EQ(r.line, k + 2);  // the IMU file's line (header at 1)
    ASSERT_TRUE(r.present[data::kFlightQ] && r.present[data::kFlightAx]);
    EXPECT_NEAR(r.value[data::kFlightQ], -Gy(k) * kDeg, 1e-15);
    EXPECT_NEAR(r.value[data::kFlightAx], 9.80665 * Ax(k), 1e-13);
    EXPECT_FALSE(r.present[data::kFlightP]);  // Gx is not named
    const bool fix = k % 10 == 0;
    EXPECT_EQ(r.present[data::kFlightX], fix) << k;
    if (fix) {
      EXPECT_NEAR(r.value[data::kFlightX], 0.3048 * North(k / 10), 1e-9);
      EXPECT_NEAR(r.value[data::kFlightZ], 0.3048 * (-90000.0 + 10.0 * (k / 10)), 1e-9);
    }
  }
  ASSERT_EQ(c.flights[0].log_files.size(), 2u);
  EXPECT_EQ(c.flights[0].log_files[0].rows_read, 100);
  EXPECT_EQ(c.flights[0].log_files[0].rows_in_window, 60);
  EXPECT_EQ(c.flights[0].log_files[1].rows_in_window, 6);
  EXPECT_NEAR(c.flights[0].log_files[1].median_step_s, 1.0, 1e-12);
}

TEST_F(SensorLogTest, BadInputIsOneLineAtItsFileLineAndKey) {
  case_.Set(43, "          Gy: {channel: q, unit: deg/sec}");
  Expect(ReadError(), 43, "flights[0].sensors[0].columns.Gy.unit",
         "unit 'deg/sec' not known for q: use deg/s, rad/s");
  case_.Set(43, "          Gy: {channel: roll_rate, unit: deg/s}");
  Expect(ReadError(), 43, "flights[0].sensors[0].columns.Gy.channel", "unknown channel");
  case_.Set(43, "          Gy: {channel: q, unit: deg/s, sign: 2}");
  Expect(ReadError(), 43, "flights[0].sensors[0].columns.Gy.sign", "must be 1 or -1");
  case_.Set(43, "          Gy: {channel: ax, unit: m/s^2}");
  Expect(ReadError(), 44, "flights[0].sensors[0].columns.Ax.channel", "already given by");
  case_.Set(43, "          Gq: {channel: q, unit: deg/s}");
  Expect(ReadError(), 1, "Gq", "missing column", "imu.csv");
  case_.Set(43, "          Gy: {channel: q, unit: deg/s}");
  Write("pos.csv", "time,north_ft,east_ft,down_ft\n0,0,0,-9\n2,0,0,-9\n1,0,0,-9\n");
  Expect(ReadError(), 4, "time (column 1)", "time does not increase", "pos.csv");
  case_.Set(38, "    window_s: {from: 20, to: 30}");
  Write("pos.csv", "time,north_ft,east_ft,down_ft\n0,0,0,-9\n");
  Expect(ReadError(), 40, "flights[0].sensors", "has no row in the flight's window");
  case_.Set(38, "    data: one.csv");
  Expect(ReadError(), 38, "flights[0].data", "give either data");
}

// MakeReconstructInputs' error (the names are checked against the reconstruction's
// parameters there), or a failure when there is none.
data::InputError InputsError(const data::FlightCase& c) {
  try {
    jobs::MakeReconstructInputs(c, false);
  } catch (const data::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return data::InputError("", -1, "", "");
}

// `priors:` holds and priors, in the unit each name carries, converted to SI; a hold
// leaves the parameter count; the names reach the reconstruction's options.
TEST_F(FlightCaseTest, PriorsReadConverted) {
  case_.lines.push_back("priors:");                                                           // 50
  case_.lines.push_back("  - {parameter: one gyro bias q_deg_s, value: 0.1, sigma: 0.05}");   // 51
  case_.lines.push_back("  - {parameter: two density scale, held: 1.1}");                     // 52
  case_.lines.push_back("  - {parameter: one initial altitude_m, value: 30000, sigma: 10}");  // 53
  case_.lines.push_back("  - {parameter: 'C_A_T[0]', value: 1.0, sigma: 0.2}");               // 54
  case_.lines.push_back("  - {parameter: two initial theta_deg, value: -40, sigma: 2}");      // 55
  const data::FlightCase c = Read();
  ASSERT_EQ(c.priors.size(), 5u);
  EXPECT_EQ(c.priors[0].line, 51);
  EXPECT_EQ(c.priors[0].given_name, "one gyro bias q_deg_s");
  EXPECT_EQ(c.priors[0].name, "one gyro bias q_rad_s");
  EXPECT_FALSE(c.priors[0].held);
  EXPECT_DOUBLE_EQ(c.priors[0].value, 0.1 * kDeg);
  EXPECT_DOUBLE_EQ(c.priors[0].sigma, 0.05 * kDeg);
  EXPECT_TRUE(c.priors[1].held);
  EXPECT_EQ(c.priors[1].value, 1.1);
  EXPECT_EQ(c.priors[2].name, "one initial altitude_m");
  EXPECT_EQ(c.priors[4].name, "two initial theta_rad");
  // The case's count (ReadsEverythingConverted) less the one hold.
  EXPECT_EQ(data::FlightCaseParameterCount(c), 11 + 3 + 1 + 48 - 1);
  const jobs::ReconstructInputs in = jobs::MakeReconstructInputs(c, false);
  ASSERT_EQ(in.options.priors.size(), 5u);
  EXPECT_EQ(in.options.priors[3].name, "C_A_T[0]");
  EXPECT_TRUE(in.options.priors[1].held);
  // validate holds the aero and the density scale: their priors drop out there.
  EXPECT_EQ(jobs::MakeReconstructInputs(c, false, false).options.priors.size(), 3u);
}

// Each bad prior is its one line: a sigma not positive or not finite, held with a
// prior, a parameter named twice, a name that is none (with the name meant), an
// attitude angle held.
TEST_F(FlightCaseTest, PriorsBadInput) {
  case_.lines.push_back("priors:");                                                      // 50
  case_.lines.push_back("  - {parameter: one gyro bias q_deg_s, value: 0, sigma: -1}");  // 51
  Expect(ReadError(), 51, "priors[0].sigma", "must be positive");
  case_.Set(51, "  - {parameter: one gyro bias q_deg_s, value: 0, sigma: 0}");
  Expect(ReadError(), 51, "priors[0].sigma", "must be positive");
  case_.Set(51, "  - {parameter: one gyro bias q_deg_s, value: 0, sigma: .inf}");
  Expect(ReadError(), 51, "priors[0].sigma", "finite");
  case_.Set(51, "  - {parameter: one gyro bias q_deg_s, value: 0}");
  Expect(ReadError(), 51, "priors[0].sigma", "missing");
  case_.Set(51, "  - {parameter: one gyro bias q_deg_s, held: 0, sigma: 1}");
  Expect(ReadError(), 51, "priors[0].sigma", "not both");
  case_.Set(51, "  - {parameter: one gyro bias q_deg_s, value: 0, sigma: 1, mean: 2}");
  Expect(ReadError(), 51, "priors[0].mean", "");
  case_.Set(51, "  - {parameter: one gyro bias q_deg_s, value: 0, sigma: 1}");
  case_.lines.push_back("  - {parameter: one gyro bias q_rad_s, held: 0}");  // 52
  Expect(ReadError(), 52, "priors[1].parameter", "given twice (first at line 51)");
  case_.Set(52, "  - {parameter: one gyro bais q_deg_s, held: 0}");
  data::FlightCase c = Read();  // the names are the reconstruction's: checked there
  Expect(InputsError(c), 52, "priors[1].parameter", "did you mean one gyro bias q_rad_s?");
  case_.Set(52, "  - {parameter: three density scale, value: 1, sigma: 0.1}");
  c = Read();
  Expect(InputsError(c), 52, "priors[1].parameter", "is no parameter of this reconstruction");
  case_.Set(52, "  - {parameter: one initial theta_deg, held: -30}");
  c = Read();
  Expect(InputsError(c), 52, "priors[1].parameter", "cannot be held");
  case_.Set(52, "  - {parameter: one accel bias x_m_s2, held: 0}");  // accelerometer: false
  c = Read();
  Expect(InputsError(c), 52, "priors[1].parameter", "is no parameter of this reconstruction");
  case_.Set(52, "  - {parameter: one initial altitude_m, value: 30000, sigma: 10}");
  case_.Set(51, "  - {parameter: one initial z_m, held: -30000}");
  c = Read();
  Expect(InputsError(c), 52, "priors[1].parameter", "is -'one initial z_m' (line 51)");
}

// `initial_state.speed_m_s` is the speed over the ground, `airspeed_m_s` the airspeed
// (issue 22, item 8): in a steady wind W the same speed and angles give velocities
// over the ground that differ by exactly W (planet axes), whatever the attitude; one
// of the two keys, not both. Independent truth: the wind as written in the case.
TEST_F(FlightCaseTest, InitialSpeedOverTheGroundOrAirspeed) {
  case_.Set(8,
            "environment: {gravity: {preset: earth}, atmosphere: {model: us1976}, wind: "
            "{model: steady, north_m_s: 3, east_m_s: -7.5, down_m_s: 0.5}}");
  case_.Set(9, "#").Set(10, "#");  // the line numbers stay
  const data::FlightCase ground = Read();
  case_.Set(27, "  airspeed_m_s: 500");
  const data::FlightCase air = Read();
  ASSERT_TRUE(ground.initial_state && air.initial_state);
  auto v_planet = [](const dynamics::QuaternionState<double>& x) {
    return Eigen::Vector3d(dynamics::BodyToPlanet<double, 13>(x) * x.segment<3>(3));
  };
  const Eigen::Vector3d dv = v_planet(*air.initial_state) - v_planet(*ground.initial_state);
  // Rounding of a 500 m/s vector through two rotations: 1e-12 m/s.
  EXPECT_NEAR(dv[0], 3.0, 1e-12);
  EXPECT_NEAR(dv[1], -7.5, 1e-12);
  EXPECT_NEAR(dv[2], 0.5, 1e-12);
  // The airspeed is the one given: |V_B - T_BP^T W| = 500.
  const Eigen::Vector3d w(3.0, -7.5, 0.5);
  EXPECT_NEAR((v_planet(*air.initial_state) - w).norm(), 500.0, 1e-9);
  EXPECT_NEAR(v_planet(*ground.initial_state).norm(), 500.0, 1e-9);
  case_.Set(27, "  speed_m_s: 500").Insert(28, "  airspeed_m_s: 500");
  Expect(ReadError(), 28, "initial_state.airspeed_m_s", "one of them");
}

/// A 10 Hz IMU with all six channels (resting on an 84 deg rail: ax = g sin(84),
/// az = -g cos(84)) and position every 10th row, `rows` rows from t0.
std::string SixChannelImuData(double t0, int rows) {
  std::string s = "t_s,x_m,z_m,p_deg_s,q_deg_s,r_deg_s,ax_m_s2,ay_m_s2,az_m_s2\n";
  for (int k = 0; k < rows; ++k) {
    s += data::FormatExact(t0 + k / 10.0) + (k % 10 == 0 ? ",0,0" : ",,");
    s += ",0.1,0.2,-0.1,9.753,0.0,-1.025\n";
  }
  return s;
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

// `start:` the strapdown start's rail (degrees to radians), its rest, and the fitted
// window; fit_from_s per flight overrides the case's.
TEST_F(FlightCaseTest, StartBlock) {
  for (int line = 49; line >= 40; --line) case_.Erase(line);  // flight two's initial_state
  for (int line = 34; line >= 25; --line) case_.Erase(line);  // the case's
  case_.Set(24, "  ax_m_s2: 0.01");
  Write("one.csv", SixChannelImuData(-0.5, 40));
  Write("two.csv", SixChannelImuData(-0.5, 40));
  case_.Set(28, "  - {id: two, data: two.csv, fit_from_s: 1.0}");  // 28
  case_.Erase(29);
  case_.lines.push_back("start:");                                                         // 29
  case_.lines.push_back("  strapdown:");                                                   // 30
  case_.lines.push_back("    rail: {elevation_deg: 84, heading_deg: 184, length_m: 11}");  // 31
  case_.lines.push_back("    rest_until_s: -0.05");                                        // 32
  case_.lines.push_back("  fit_from_s: 1.5");                                              // 33
  const data::FlightCase c = Read();
  ASSERT_TRUE(c.strapdown.given);
  EXPECT_EQ(c.strapdown.line, 30);
  EXPECT_NEAR(c.strapdown.rail_elevation_rad, 84 * kDeg, 1e-15);
  EXPECT_NEAR(c.strapdown.rail_heading_rad, 184 * kDeg, 1e-15);
  EXPECT_EQ(c.strapdown.rail_length_m, 11.0);
  ASSERT_TRUE(c.strapdown.rest_until_s.has_value());
  EXPECT_EQ(*c.strapdown.rest_until_s, -0.05);
  EXPECT_EQ(c.strapdown.liftoff_threshold_m_s2, 2.0);
  EXPECT_TRUE(c.strapdown.position_aiding);
  ASSERT_TRUE(c.flights[0].fit_from_s.has_value());
  EXPECT_EQ(*c.flights[0].fit_from_s, 1.5);       // the case's
  EXPECT_EQ(*c.flights[1].fit_from_s, 1.0);       // its own
  EXPECT_EQ(c.flights[0].data.rows.size(), 40u);  // every row is kept for the strapdown
  // What the reconstruction gets: the window's rows, fitted channels only, to fit;
  // every row with every channel for the strapdown.
  const jobs::ReconstructInputs in = jobs::MakeReconstructInputs(c, false);
  ASSERT_EQ(in.flights.size(), 2u);
  const auto& f = in.flights[0];
  ASSERT_EQ(f.samples.size(), 20u);  // t = 1.5 .. 3.4
  EXPECT_EQ(f.samples.front().t_s, 1.5);
  EXPECT_FALSE(f.samples.front().present[data::kFlightP]);  // not fitted
  EXPECT_TRUE(f.samples.front().present[data::kFlightQ]);
  ASSERT_EQ(f.start_samples.size(), 40u);
  EXPECT_EQ(f.start_samples.front().t_s, -0.5);
  EXPECT_TRUE(f.start_samples.front().present[data::kFlightP]);
  EXPECT_TRUE(f.start_samples.front().present[data::kFlightAz]);
  EXPECT_NEAR(f.start_samples.front().value[data::kFlightP], 0.1 * kDeg, 1e-15);
  EXPECT_EQ(in.flights[1].samples.size(), 25u);  // its own window, from 1.0 s
  ASSERT_TRUE(in.options.strapdown.has_value());
  EXPECT_NEAR(in.options.strapdown->rail.elevation_rad, 84 * kDeg, 1e-15);
  EXPECT_EQ(in.options.strapdown->rail.length_m, 11.0);
  EXPECT_EQ(in.options.strapdown->rest_until_s, -0.05);
  EXPECT_TRUE(in.options.strapdown->position_aiding);

  const Lines good = case_;
  case_.Set(31, "    rail: {elevation_deg: 0, heading_deg: 184, length_m: 11}");
  Expect(ReadError(), 31, "start.strapdown.rail.elevation_deg", "above 0 and at most 90");
  case_.Set(31, "    rail: {elevation_deg: 84, heading_deg: 184, length_m: -1}");
  Expect(ReadError(), 31, "start.strapdown.rail.length_m", "must be positive");
  case_.Set(31, "    rail: {elevation_deg: 84, heading_deg: 184, length_m: 0}");
  Expect(ReadError(), 31, "start.strapdown.rail.length_m", "must be positive");
  case_.Set(31, "    rail: {elevation_deg: 84, heading_deg: 184}");
  Expect(ReadError(), 31, "start.strapdown.rail.length_m", "missing");
  case_ = good;
  case_.Set(33, "  fit_from_s: 10");
  Expect(ReadError(), 33, "start.fit_from_s", "after its last row");
  case_ = good;
  Write("one.csv", ImuData(0.0, 40));  // q and ax only
  Expect(ReadError(), 27, "flights[0].data", "needs the gyros and accelerometers");
}

// A strapdown start and an initial_state: one or the other.
TEST_F(FlightCaseTest, StartStrapdownAndInitialStateRefused) {
  case_.lines.push_back("start:");                                                         // 50
  case_.lines.push_back("  strapdown:");                                                   // 51
  case_.lines.push_back("    rail: {elevation_deg: 84, heading_deg: 184, length_m: 11}");  // 52
  Expect(ReadError(), 52, "start.strapdown.rail", "give initial_state (line 25) or");
}

// --- the IMU as mounted (docs/flight-case.md, "imu") ---------------------------------

// The axis map against matrices worked out by hand: row i of body_from_sensor is the
// signed sensor axis named for body axis i, so v_body = M v_sensor.
TEST(ImuMounting, AxisMapIsTheHandComputedRotation) {
  Eigen::Matrix3d m;
  int bad = 7;
  // Hedy: the flight computer's -Y points to the nose, X to the right wing, Z down.
  ASSERT_EQ(data::BodyFromSensorAxes({"-Y", "X", "Z"}, &m, &bad), "");
  Eigen::Matrix3d hedy;
  hedy << 0, -1, 0,  //
      1, 0, 0,       //
      0, 0, 1;
  EXPECT_EQ(m, hedy);
  // A roll rate about the nose (body p = 1) is read by the sensor's Y axis as -1,
  // and a pitch rate (body q = 1) by its X axis: v_sensor = M^T v_body.
  EXPECT_EQ(m.transpose() * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, 0));
  EXPECT_EQ(m.transpose() * Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(1, 0, 0));
  // A cyclic permutation: body x = sensor Z, body y = sensor X, body z = sensor Y.
  ASSERT_EQ(data::BodyFromSensorAxes({"Z", "+X", "Y"}, &m, &bad), "");
  Eigen::Matrix3d cyclic;
  cyclic << 0, 0, 1,  //
      1, 0, 0,        //
      0, 1, 0;
  EXPECT_EQ(m, cyclic);
  // Upside down about the nose: y and z flipped.
  ASSERT_EQ(data::BodyFromSensorAxes({"X", "-Y", "-Z"}, &m, &bad), "");
  EXPECT_EQ(m, Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix());
  // The quaternion of the Hedy mounting: M is a turn of +90 deg about z (sensor -Y
  // onto body x, sensor X onto body y), q = (cos 45, 0, 0, sin 45), to the rounding
  // of cos 45 deg.
  const double c = std::sqrt(0.5);
  ASSERT_EQ(data::BodyFromSensorQuaternion({c, 0, 0, c}, &m), "");
  EXPECT_LT((m - hedy).cwiseAbs().maxCoeff(), 1e-15) << m;
  // Not rotations.
  EXPECT_NE(data::BodyFromSensorAxes({"Y", "X", "Z"}, &m, &bad).find("reflection (det -1)"),
            std::string::npos);
  EXPECT_EQ(bad, -1);
  EXPECT_NE(data::BodyFromSensorAxes({"X", "X", "Z"}, &m, &bad).find("each of X, Y, Z"),
            std::string::npos);
  EXPECT_EQ(bad, 1);
  EXPECT_NE(data::BodyFromSensorAxes({"X", "Y", "W"}, &m, &bad).find("unknown sensor axis 'W'"),
            std::string::npos);
  EXPECT_EQ(bad, 2);
  EXPECT_NE(data::BodyFromSensorQuaternion({1, 0, 0, 0.1}, &m).find("not a unit quaternion"),
            std::string::npos);
}

TEST_F(FlightCaseTest, ImuBlockReads) {
  case_.lines.push_back("imu:");                                                    // 50
  case_.lines.push_back("  axes: {x: -Y, y: X, z: Z}");                             // 51
  case_.lines.push_back("  position_m: {xi_m: 0.25, eta_m: -0.01, zeta_m: 0.03}");  // 52
  case_.lines.push_back("  scale_factors: {gyro: true, accelerometer: false}");     // 53
  case_.lines.push_back("  time_offset: {gyro: {free: true}, accelerometer: {held_s: 0.002}}");
  const data::FlightCase c = Read();
  ASSERT_TRUE(c.imu.given);
  Eigen::Matrix3d hedy;
  hedy << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_EQ(c.imu.body_from_sensor, hedy);
  // The lever arm from the centre of mass (0, 0, 0.004 from the same datum).
  EXPECT_EQ(c.imu.lever_arm_body_m, Eigen::Vector3d(0.25, -0.01, 0.03 - 0.004));
  EXPECT_TRUE(c.imu.gyro_scale);
  EXPECT_FALSE(c.imu.accel_scale);
  EXPECT_TRUE(c.imu.gyro_time_offset.free);
  EXPECT_EQ(c.imu.gyro_time_offset.value_s, 0.0);
  EXPECT_FALSE(c.imu.accel_time_offset.free);
  EXPECT_EQ(c.imu.accel_time_offset.value_s, 0.002);
  // As ReadsEverythingConverted, plus per flight 3 gyro scale factors and 1 time offset.
  EXPECT_EQ(data::FlightCaseParameterCount(c), 11 + 3 + 1 + 48 + 2 * 4);
}

TEST_F(FlightCaseTest, ImuBadInput) {
  const Lines good = case_;
  auto block = [&](const std::vector<std::string>& lines) {
    case_ = good;
    case_.lines.push_back("imu:");  // 50
    for (const std::string& l : lines) case_.lines.push_back(l);
  };
  block({"  axes: {x: -Y, y: X, z: W}"});
  Expect(ReadError(), 51, "imu.axes.z", "unknown sensor axis 'W'");
  block({"  axes: {x: -y, y: X, z: Z}"});
  Expect(ReadError(), 51, "imu.axes.x", "unknown sensor axis '-y'");
  block({"  axes: {x: Y, y: X, z: Z}"});  // a reflection
  Expect(ReadError(), 51, "imu.axes", "is a reflection (det -1), not a rotation");
  block({"  axes: {x: X, y: X, z: Z}"});
  Expect(ReadError(), 51, "imu.axes.y", "each of X, Y, Z must be used once");
  block({"  axes: {x: X, y: Y}"});
  Expect(ReadError(), 51, "imu.axes.z", "missing");
  block({"  quaternion: {w: 0.9, x: 0, y: 0, z: 0.1}"});
  Expect(ReadError(), 51, "imu.quaternion", "not a unit quaternion");
  block({"  axes: {x: X, y: Y, z: Z}", "  quaternion: {w: 1, x: 0, y: 0, z: 0}"});
  Expect(ReadError(), 52, "imu.quaternion", "not both");
  block({"  position_m: {xi_m: 0, eta_m: 0}"});
  Expect(ReadError(), 51, "imu.position_m.zeta_m", "missing");
  block({"  time_offset: {gyro: {free: true, held_s: 0.1}}"});
  Expect(ReadError(), 51, "imu.time_offset.gyro.held_s", "a free time offset is not held");
  block({"  time_offset: {gyro: {initial_s: 0.1}}"});
  Expect(ReadError(), 51, "imu.time_offset.gyro.initial_s", "give held_s, or free: true");
  block({"  lever_arm: {xi_m: 0}"});
  Expect(ReadError(), 51, "imu.lever_arm", "");
  // A scale factor needs its sensor's channel fitted (the case fits q and ax only).
  block({"  scale_factors: {accelerometer: true}"});
  case_.Set(24, "  x_m: 5");
  case_.Set(21, "  y_m: 5");
  Expect(ReadError(), 51, "imu.scale_factors.accelerometer",
         "needs an accelerometer channel to fit");
}

// The Hedy case (cases/hedy) reads its flight computer's log as recorded: the rows of
// imu.csv up to the window's end, each value the file's own (sensor axes: the mounting
// is the case's imu block), in SI. The file is parsed here by plain code, a second path.
TEST(HedyCase, ReadsTheLogAsRecorded) {
  const fs::path dir = fs::path(AEROFIT_SOURCE_DIR) / "cases" / "hedy";
  const data::FlightCase c = data::ReadFlightCase((dir / "hedy.yaml").string());
  ASSERT_EQ(c.flights.size(), 1u);
  const data::FlightData& d = c.flights[0].data;
  std::ifstream in(dir / "imu.csv");
  std::string line;
  std::getline(in, line);  // ts,id,Ax,Ay,Az,Gx,Gy,Gz
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> cells;
    std::stringstream ss(line);
    std::string cell;
    for (int k = 0; std::getline(ss, cell, ','); ++k)
      cells.push_back(k == 1 ? 0.0 : std::stod(cell));  // column 1 is the id, IMU0
    if (cells[0] <= 33.9) rows.push_back(cells);
  }
  // The IMU's rows (the barometer shares their times; the GNSS rows fall between).
  std::vector<const data::FlightDataRow*> imu_rows;
  for (const data::FlightDataRow& r : d.rows)
    if (r.present[data::kFlightAx]) imu_rows.push_back(&r);
  ASSERT_EQ(imu_rows.size(), rows.size());
  ASSERT_EQ(c.flights[0].log_files.at(0).rows_in_window, static_cast<long>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); i += 97) {
    const data::FlightDataRow& r = *imu_rows[i];
    EXPECT_TRUE(r.present[data::kFlightStaticPressure]);
    EXPECT_EQ(r.t_s, rows[i][0]);
    EXPECT_EQ(r.value[data::kFlightAx], rows[i][2]);
    EXPECT_EQ(r.value[data::kFlightAy], rows[i][3]);
    EXPECT_EQ(r.value[data::kFlightAz], rows[i][4]);
    EXPECT_NEAR(r.value[data::kFlightP], rows[i][5] * kDeg, 1e-15);
    EXPECT_NEAR(r.value[data::kFlightQ], rows[i][6] * kDeg, 1e-15);
    EXPECT_NEAR(r.value[data::kFlightR], rows[i][7] * kDeg, 1e-15);
  }
  // On the rail the accelerometer's -Y reads +g sin(84 deg) (README): the case's
  // mounting maps it to body x.
  EXPECT_NEAR(-imu_rows.front()->value[data::kFlightAy], 9.80665 * std::sin(84 * kDeg), 0.4);
  EXPECT_EQ(imu_rows.front()->value[data::kFlightStaticPressure], 99619.0);  // baro.csv, line 2
  // GNSS: 123 rows in the file (to 36 s), fewer to 33.9 s; the repeated ones dropped.
  const auto& n = c.flights[0].gnss_counts;
  EXPECT_GT(n.fixes, 100);
  EXPECT_GT(n.stale, 0);
  EXPECT_EQ(n.used + n.stale + n.sparse, n.fixes);
  // The ERA5 atmosphere: a table on its 17 levels, the pad 164 m above sea level.
  ASSERT_EQ(c.model.atmosphere.table_altitude_m.size(), 17u);
  EXPECT_LT(c.model.atmosphere.table_altitude_m.front(), 0.0);  // 1000 hPa below the pad
  EXPECT_GT(c.model.atmosphere.table_altitude_m.back(), 6000.0);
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

}  // namespace data_flight_case_test
}  // namespace aerofit

// `aerofit simulate CASE.yaml --flight-data OUT.csv`, run as a user would. The key
// check is independent of the code that writes the accelerometer: with no noise and
// no bias, the written specific force must equal the planet-frame velocity of the
// trajectory, differentiated by central differences, minus gravity, rotated into
// body axes — the definition "aerodynamic force / mass, gravity excluded" checked
// against the kinematics. Also: the gyros are the body rates, the rates and columns
// asked for, biases and noise of the stated levels, byte-reproducible noise, the IMU
// as mounted (axes, a lever arm checked against finite differences of the rates,
// scale factors, time offsets), and the one-line errors of bad options.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "aerofit/data/flight_data.hpp"
#include "aerofit/data/geodetic.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/dynamics/atmosphere.hpp"
#include "aerofit/dynamics/rotation.hpp"
#include "tests/app_run.hpp"

namespace aerofit {
namespace app_flight_data_test {

namespace fs = std::filesystem;

using testing::kAerofit;
using testing::Read;
using testing::RunResult;
constexpr double kDeg = data::kRadPerDeg;
constexpr double kG = 9.80665;  // gravity: preset earth

// A 1 m capsule descending through 20 km at 600 m/s, 5 deg off its trim, pitching
// at 3.5 Hz: a strong, quickly varying specific force. Its database is written here,
// so that the test depends on no case file.
const char* const kAero =
    "reference:\n"
    "  length_m: 1.0\n"
    "  area_m2: 0.7853981633974483\n"
    "  rate_nondim: D/2V\n"
    "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0.01}\n"
    "static_model: axisymmetric\n"
    "static:\n"
    "  C_A_T: {polynomial_mach: [1.2, 0.2], argument: mach}\n"
    "  C_N_T: {polynomial_rad: [0, 0.10], argument: alpha_t}\n"
    "  C_m0_T: {polynomial_rad: [0, -0.12], argument: alpha_t}\n"
    "dynamic:\n"
    "  C_lp: {constant: -0.01}\n"
    "  C_m_q_plus_alpha_dot: {constant: -0.2}\n"
    "  C_n_r_minus_beta_dot: {constant: -0.2}\n";

const char* const kCase =
    "name: flight_data_check\n"
    "vehicle:\n"
    "  mass_kg: 50\n"
    "  ixx_kg_m2: 4.0\n"
    "  iyy_kg_m2: 3.0\n"
    "  izz_kg_m2: 3.0\n"
    "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0.01}\n"
    "environment:\n"
    "  gravity: {preset: earth}\n"
    "  atmosphere: {model: us1976}\n"
    "aero: check.aero.yaml\n"
    "initial_state:\n"
    "  position_m: {x_m: 0, y_m: 0, altitude_m: 20000}\n"
    "  speed_m_s: 600\n"
    "  alpha_t_deg: 5\n"
    "  phi_alpha_t_deg: 30\n"
    "  psi_deg: 10\n"
    "  theta_deg: -30\n"
    "  phi_deg: 20\n"
    "  p_deg_s: 10\n"
    "  q_deg_s: 5\n"
    "  r_deg_s: -3\n"
    "output:\n"
    "  t_end_s: 2.0\n"
    "  dt_s: 0.001\n"
    "settings:\n"
    "  integrator: dop853\n"
    "  relative_tolerance: 1.0e-12\n"
    "  absolute_tolerance: 1.0e-12\n";

/// trajectory.csv as columns of numbers (the text column `event` left out).
std::map<std::string, std::vector<double>> ReadTrajectory(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) names.push_back(cell);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::size_t j = 0;
    for (std::string cell; std::getline(row, cell, ','); ++j)
      if (names.at(j) != "event") columns[names[j]].push_back(std::stod(cell));
  }
  return columns;
}

class AppFlightData : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testing::FreshTempDir("aerofit_app_flight_data");
    std::ofstream(dir_ / "check.aero.yaml") << kAero;
    std::ofstream(dir_ / "check.yaml") << kCase;
    clean_ =
        Run("simulate check.yaml -o sim --flight-data clean.csv --imu-rate-hz 1000 "
            "--position-rate-hz 10 --altitude-rate-hz 20");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    ASSERT_TRUE(fs::exists(kAerofit)) << "build the aerofit target first: " << kAerofit;
    ASSERT_EQ(clean_.status, 0) << clean_.err;
  }

  static std::string Path(const std::string& name) { return (dir_ / name).string(); }

  static RunResult Run(const std::string& args) { return testing::RunAerofit(dir_, args); }

  static fs::path dir_;
  static RunResult clean_;
};

fs::path AppFlightData::dir_;
RunResult AppFlightData::clean_;

/// The row of `f` at time t (to 1e-9 s), or null.
const data::FlightDataRow* RowAt(const data::FlightData& f, double t) {
  const auto it =
      std::lower_bound(f.rows.begin(), f.rows.end(), t - 1e-9,
                       [](const data::FlightDataRow& r, double v) { return r.t_s < v; });
  return it != f.rows.end() && std::fabs(it->t_s - t) <= 1e-9 ? &*it : nullptr;
}

TEST_F(AppFlightData, AccelerometerIsTheKinematicSpecificForce) {
  const data::FlightData f = data::ReadFlightData(Path("clean.csv"));
  auto traj = ReadTrajectory(dir_ / "sim/trajectory.csv");
  const std::vector<double>& t = traj["t_s"];
  const std::size_t n = t.size();
  ASSERT_GT(n, 1000u);

  // Planet-frame velocity of every trajectory row: T_bp (u, v, w), eq (22), with
  // T_bp from the Euler angles, eq (23).
  std::vector<Eigen::Matrix3d> t_bp(n);
  std::vector<Eigen::Vector3d> v_p(n);
  for (std::size_t i = 0; i < n; ++i) {
    t_bp[i] = dynamics::BodyToPlanetFromEuler<double>(
        traj["psi_deg"][i] * kDeg, traj["theta_deg"][i] * kDeg, traj["phi_deg"][i] * kDeg);
    v_p[i] = t_bp[i] * Eigen::Vector3d(traj["u_m_s"][i], traj["v_m_s"][i], traj["w_m_s"][i]);
  }
  // The tolerance, derived: the central difference over a step h errs by
  // h^2/6 |v'''| (|v'''| estimated by third differences, doubled for safety), plus
  // the trajectory's 15 significant digits: ~1e-14 |v| per value over 2h.
  double jerk_rate = 0.0;  // max |v'''|, m/s^4
  for (std::size_t i = 1; i + 2 < n; ++i) {
    const double h = t[i + 1] - t[i];
    const Eigen::Vector3d d3 = v_p[i + 2] - 3.0 * v_p[i + 1] + 3.0 * v_p[i] - v_p[i - 1];
    jerk_rate = std::max(jerk_rate, d3.cwiseAbs().maxCoeff() / (h * h * h));
  }
  const double h = t[1] - t[0];
  const double tolerance = 2.0 * h * h / 6.0 * jerk_rate + 1e-14 * 700.0 / (2.0 * h);
  ASSERT_LT(tolerance, 0.05) << "the check would not see an error of a percent";

  int compared = 0;
  double worst = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const data::FlightDataRow* row = RowAt(f, t[i]);
    if (!row) continue;
    ASSERT_TRUE(row->present[data::kFlightAx]);
    const Eigen::Vector3d a_p = (v_p[i + 1] - v_p[i - 1]) / (t[i + 1] - t[i - 1]);
    // Specific force: what the accelerometer feels, the acceleration less gravity
    // (+Z_P, down), in body axes.
    const Eigen::Vector3d f_body = t_bp[i].transpose() * (a_p - Eigen::Vector3d(0, 0, kG));
    for (int k = 0; k < 3; ++k) {
      const double written = row->value[data::kFlightAx + k];
      EXPECT_NEAR(written, f_body[k], tolerance) << "t = " << t[i] << ", axis " << k;
      worst = std::max(worst, std::fabs(written - f_body[k]));
    }
    // The gyros are the body rates (trajectory: 15 significant digits, deg/s).
    const double rates[] = {traj["p_deg_s"][i], traj["q_deg_s"][i], traj["r_deg_s"][i]};
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(row->value[data::kFlightP + k], rates[k] * kDeg, 1e-12);
    ++compared;
  }
  EXPECT_GT(compared, 1900);
  // A specific force that included gravity would be off by 9.8 m/s^2; one in the
  // wrong frame by tens: far above the tolerance.
  EXPECT_LT(tolerance, kG / 100.0);
  RecordProperty("tolerance_m_s2", std::to_string(tolerance));
  RecordProperty("worst_m_s2", std::to_string(worst));
}

TEST_F(AppFlightData, RatesAndColumns) {
  const data::FlightData f = data::ReadFlightData(Path("clean.csv"));
  ASSERT_EQ(f.rows.size(), 2001u);  // 0 to 2 s at 1 kHz; 10 and 20 Hz fall on IMU rows
  EXPECT_EQ(f.rows.front().t_s, 0.0);
  EXPECT_EQ(f.rows.back().t_s, 2.0);
  EXPECT_EQ(f.Count(data::kFlightP), 2001);
  EXPECT_EQ(f.Count(data::kFlightAz), 2001);
  EXPECT_EQ(f.Count(data::kFlightX), 21);
  EXPECT_EQ(f.Count(data::kFlightAltitude), 41);
  EXPECT_EQ(f.Count(data::kFlightPhi), 0);
  const std::vector<std::string> expected = {"t_s",     "x_m",     "y_m",     "z_m",
                                             "h_m",     "p_deg_s", "q_deg_s", "r_deg_s",
                                             "ax_m_s2", "ay_m_s2", "az_m_s2"};
  EXPECT_EQ(f.columns, expected);
  const data::FlightDataRow& first = f.rows.front();
  EXPECT_EQ(first.value[data::kFlightZ], -20000.0);
  EXPECT_EQ(first.value[data::kFlightAltitude], 20000.0);
  EXPECT_NEAR(first.value[data::kFlightP], 10.0 * kDeg, 1e-15);
  const data::FlightDataRow* tenth = RowAt(f, 0.1);
  ASSERT_NE(tenth, nullptr);
  EXPECT_TRUE(tenth->present[data::kFlightX]);
  EXPECT_FALSE(RowAt(f, 0.001)->present[data::kFlightX]);
  EXPECT_NE(clean_.out.find("clean.csv (flight data, 2001 rows"), std::string::npos) << clean_.out;
  EXPECT_NE(Read(Path("clean.csv")).find("# IMU (p, q, r, ax, ay, az) at 1000 Hz"),
            std::string::npos);
}

TEST_F(AppFlightData, BiasAndNoiseAtTheirLevelsAndReproducible) {
  const std::string args =
      "simulate check.yaml -o sim2 --imu-rate-hz 1000 --position-rate-hz 10 "
      "--altitude-rate-hz 20 --gyro-bias-deg-s=0.5,-0.25,0.125 --accel-bias-m-s2=0.2,-0.1,0.05 "
      "--gyro-noise-deg-s 0.02 --accel-noise-m-s2 0.01 --position-noise-m 5 "
      "--altitude-noise-m 2 --flight-data ";
  const RunResult a = Run(args + "noisy_a.csv --noise-seed 5");
  const RunResult b = Run(args + "noisy_b.csv --noise-seed 5");
  const RunResult c = Run(args + "noisy_c.csv --noise-seed 6");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(Read(Path("noisy_a.csv")), Read(Path("noisy_b.csv")));  // the same seed: same bytes
  EXPECT_NE(Read(Path("noisy_a.csv")), Read(Path("noisy_c.csv")));

  const data::FlightData clean = data::ReadFlightData(Path("clean.csv"));
  const data::FlightData noisy = data::ReadFlightData(Path("noisy_a.csv"));
  ASSERT_EQ(clean.rows.size(), noisy.rows.size());
  struct Expected {
    int channel;
    double bias, sigma;  // SI
  };
  const Expected expected[] = {{data::kFlightP, 0.5 * kDeg, 0.02 * kDeg},
                               {data::kFlightQ, -0.25 * kDeg, 0.02 * kDeg},
                               {data::kFlightR, 0.125 * kDeg, 0.02 * kDeg},
                               {data::kFlightAx, 0.2, 0.01},
                               {data::kFlightAy, -0.1, 0.01},
                               {data::kFlightAz, 0.05, 0.01},
                               {data::kFlightX, 0.0, 5.0},
                               {data::kFlightZ, 0.0, 5.0},
                               {data::kFlightAltitude, 0.0, 2.0}};
  for (const Expected& e : expected) {
    SCOPED_TRACE(data::kFlightChannelSiNames[e.channel]);
    double sum = 0.0, sum2 = 0.0;
    long count = 0;
    for (std::size_t i = 0; i < clean.rows.size(); ++i) {
      if (!clean.rows[i].present[e.channel]) continue;
      ASSERT_TRUE(noisy.rows[i].present[e.channel]);
      const double d = noisy.rows[i].value[e.channel] - clean.rows[i].value[e.channel];
      sum += d;
      sum2 += d * d;
      ++count;
    }
    const double mean = sum / count;
    const double sd = std::sqrt(sum2 / count - mean * mean);
    // 5-sigma bounds of the sample mean and standard deviation.
    EXPECT_NEAR(mean, e.bias, 5.0 * e.sigma / std::sqrt(count));
    EXPECT_NEAR(sd, e.sigma, 5.0 * e.sigma / std::sqrt(2.0 * count));
  }
}

// The shipped descent.csv of cases/capsule_descent and of cases/capsule_descent_wind
// is what the case's make_data.sh makes. Bytes are compared only as numbers to 1e-6
// (relative, or absolute below 1): another CPU, optimisation level or the sanitizer
// build rounds the integration's last bits differently, and over 60 s of pitching
// that grows to ~2e-9 (measured: the ASan build, q at 40 s); 1e-6 is still far below
// the noise in every channel (0.02 deg/s = 3.5e-4 rad/s, 0.01 m/s^2, 5 m), so the
// data are the same data (the noise itself is the same draws).
TEST_F(AppFlightData, CapsuleDescentDataIsWhatMakeDataMakes) {
  const fs::path cases = fs::path(AEROFIT_SOURCE_DIR) / "cases";
  for (const char* name : {"capsule_descent", "capsule_descent_wind"}) {
    SCOPED_TRACE(name);
    const fs::path dir = cases / name;
    // The case's folder beside capsule_descent's truth, which the wind variant's
    // truth names (../../capsule_descent/truth/).
    const fs::path made = dir_ / "made" / name;
    fs::create_directories(made);
    fs::copy(dir / "make_data.sh", made / "make_data.sh");
    fs::copy(dir / "truth", made / "truth", fs::copy_options::recursive);
    if (!fs::exists(dir_ / "made" / "capsule_descent" / "truth"))
      fs::copy(cases / "capsule_descent" / "truth", dir_ / "made" / "capsule_descent" / "truth",
               fs::copy_options::recursive);
    const std::string cmd = "sh '" + (made / "make_data.sh").string() + "' '" + kAerofit +
                            "' >/dev/null 2>'" + (made / "stderr.txt").string() + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << Read(made / "stderr.txt");
    const data::FlightData shipped = data::ReadFlightData((dir / "descent.csv").string());
    const data::FlightData again = data::ReadFlightData((made / "descent.csv").string());
    EXPECT_EQ(shipped.columns, again.columns);
    ASSERT_EQ(shipped.rows.size(), again.rows.size());
    for (std::size_t i = 0; i < shipped.rows.size(); ++i) {
      ASSERT_EQ(shipped.rows[i].t_s, again.rows[i].t_s);
      ASSERT_EQ(shipped.rows[i].present, again.rows[i].present);
      for (int c = 0; c < data::kFlightChannels; ++c)
        ASSERT_NEAR(shipped.rows[i].value[c], again.rows[i].value[c],
                    1e-6 * std::max(1.0, std::fabs(shipped.rows[i].value[c])))
            << "line " << shipped.rows[i].line << " " << data::kFlightChannelSiNames[c];
    }
  }
}

TEST_F(AppFlightData, BadOptionsAreOneLineErrors) {
  struct Bad {
    std::string args;
    std::string message;
  };
  const Bad bad[] = {
      {"--flight-data x.csv --imu-rate-hz -1", "--imu-rate-hz: must be finite and not negative"},
      {"--flight-data x.csv --imu-rate-hz 0 --position-rate-hz 0", "all 0"},
      {"--flight-data x.csv --gyro-bias-deg-s 1,2", "--gyro-bias-deg-s: give three numbers"},
      {"--flight-data x.csv --accel-noise-m-s2 -0.1", "--accel-noise-m-s2: must be finite"},
      {"--flight-data x.csv --range-data x.csv", "names the file of --range-data"},
      {"--imu-rate-hz 50", "--imu-rate-hz"},  // needs --flight-data
      {"--noise-seed 3", "--noise-seed requires --range-data or --flight-data"},
      {"--flight-data x.csv --imu-axes=Y,X,Z", "--imu-axes: {x: Y, y: X, z: Z} is a reflection"},
      {"--flight-data x.csv --imu-axes=X,X,Z", "--imu-axes: sensor axis X is named for body x"},
      {"--flight-data x.csv --imu-axes=X,Y,W", "--imu-axes: unknown sensor axis 'W'"},
      {"--flight-data x.csv --imu-axes=X,Y", "--imu-axes: give the sensor axes of body x, y and z"},
      {"--flight-data x.csv --imu-quaternion=1,0,0,0.5", "--imu-quaternion: is not a unit"},
      {"--flight-data x.csv --imu-axes=X,Y,Z --imu-quaternion=1,0,0,0", "not both"},
      {"--flight-data x.csv --gyro-scale=0.1,0.2", "--gyro-scale: give three numbers"},
      {"--flight-data x.csv --accel-time-offset-s 2", "--accel-time-offset-s: must be finite"},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.args);
    const RunResult r = Run("simulate check.yaml -o sim_bad " + b.args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err.rfind("aerofit: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(Path("x.csv")));
    EXPECT_FALSE(fs::exists(Path("sim_bad")));
  }
}

// The IMU as mounted (docs/flight-data.md, "The IMU as mounted"), against the clean
// file of the same flight (an IMU in body axes at the centre of mass):
//  - the mounting -Y, X, Z (body x = -Y_sensor) reads q on the sensor's X, -p on its
//    Y, r on its Z: exactly (a sign and a permutation);
//  - the lever arm r (0.3, 0.05, -0.04 from O, the CM at (0, 0, 0.01)): the
//    accelerometer, rotated back to body axes, less the clean one, is
//    omega_dot x r + omega x (omega x r) with omega the clean gyros and omega_dot
//    their central differences at 1 kHz, independent of the right-hand side's
//    omega_dot that the writer uses.
TEST_F(AppFlightData, MountedImuRotationAndLeverArm) {
  const RunResult run =
      Run("simulate check.yaml -o sim_mounted --flight-data mounted.csv --imu-rate-hz 1000 "
          "--position-rate-hz 10 --altitude-rate-hz 20 --imu-axes=-Y,X,Z "
          "--imu-position-m=0.3,0.05,-0.04");
  ASSERT_EQ(run.status, 0) << run.err;
  const data::FlightData clean = data::ReadFlightData(Path("clean.csv"));
  const data::FlightData m = data::ReadFlightData(Path("mounted.csv"));
  ASSERT_EQ(m.rows.size(), clean.rows.size());
  EXPECT_NE(Read(Path("mounted.csv")).find("# IMU mounting: axes x: -Y, y: X, z: Z;"),
            std::string::npos);
  const Eigen::Vector3d r(0.3, 0.05, -0.04 - 0.01);
  using enum dynamics::FlightChannel;
  auto gyro = [&](std::size_t i) {
    const auto& v = clean.rows[i].value;
    return Eigen::Vector3d(v[kFlightP], v[kFlightQ], v[kFlightR]);
  };
  // The tolerance, derived: the central difference errs by h^2/6 |omega'''|
  // (third differences, doubled), times |r|, plus the rounding of the differenced
  // rates (1e-16 |omega| / h) times |r|.
  const double h = 1e-3;
  double jerk = 0.0;
  for (std::size_t i = 1; i + 2 < clean.rows.size(); ++i)
    jerk = std::max(
        jerk, (gyro(i + 2) - 3 * gyro(i + 1) + 3 * gyro(i) - gyro(i - 1)).cwiseAbs().maxCoeff() /
                  (h * h * h));
  const double tolerance = (2 * h * h / 6 * jerk + 1e-15 / h) * r.norm();
  double worst = 0.0, largest = 0.0;
  for (std::size_t i = 0; i < m.rows.size(); ++i) {
    const auto& w = m.rows[i].value;
    const auto& c = clean.rows[i].value;
    ASSERT_EQ(m.rows[i].t_s, clean.rows[i].t_s);
    EXPECT_EQ(w[kFlightP], c[kFlightQ]);
    EXPECT_EQ(w[kFlightQ], -c[kFlightP]);
    EXPECT_EQ(w[kFlightR], c[kFlightR]);
    if (i == 0 || i + 1 == m.rows.size()) continue;
    const Eigen::Vector3d omega = gyro(i);
    const Eigen::Vector3d omega_dot = (gyro(i + 1) - gyro(i - 1)) / (2 * h);
    const Eigen::Vector3d lever = omega_dot.cross(r) + omega.cross(omega.cross(r));
    // Body from sensor: f_x = -f_Y, f_y = f_X, f_z = f_Z.
    const Eigen::Vector3d f_body(-w[kFlightAy], w[kFlightAx], w[kFlightAz]);
    const Eigen::Vector3d f_cm(c[kFlightAx], c[kFlightAy], c[kFlightAz]);
    worst = std::max(worst, (f_body - f_cm - lever).cwiseAbs().maxCoeff());
    largest = std::max(largest, lever.cwiseAbs().maxCoeff());
  }
  std::printf(
      "lever-arm acceleration up to %.3g m/s^2; off its finite differences by %.3g "
      "(tolerance %.3g)\n",
      largest, worst, tolerance);
  EXPECT_LT(worst, tolerance);
  EXPECT_GT(largest, 100 * tolerance);  // the check sees the lever arm
}

// Scale factors and time offsets: with --gyro-time-offset-s 0.002 and
// --accel-time-offset-s 0.003 at 1 kHz the row at t reads (1 + s) times the clean
// row at t + 2 ms (gyros) and t + 3 ms (accelerometer): the same flight, sampled 2
// and 3 steps later (to the rounding of t + dt against the later row's time, far
// below 1e-12 relative). Rows whose t + dt is past the flight's end have no IMU.
TEST_F(AppFlightData, ScaleFactorsAndTimeOffsets) {
  const RunResult run =
      Run("simulate check.yaml -o sim_scaled --flight-data scaled.csv --imu-rate-hz 1000 "
          "--position-rate-hz 10 --altitude-rate-hz 20 --gyro-scale=0.01,-0.02,0.03 "
          "--accel-scale=0.005,-0.01,0.02 --gyro-time-offset-s 0.002 --accel-time-offset-s 0.003");
  ASSERT_EQ(run.status, 0) << run.err;
  const data::FlightData clean = data::ReadFlightData(Path("clean.csv"));
  const data::FlightData m = data::ReadFlightData(Path("scaled.csv"));
  using enum dynamics::FlightChannel;
  const double gs[3] = {0.01, -0.02, 0.03}, as[3] = {0.005, -0.01, 0.02};
  int compared = 0;
  for (const data::FlightDataRow& row : m.rows) {
    if (!row.present[kFlightP]) continue;
    const data::FlightDataRow* g = RowAt(clean, row.t_s + 0.002);
    const data::FlightDataRow* a = RowAt(clean, row.t_s + 0.003);
    ASSERT_TRUE(g && a) << row.t_s;
    for (int k = 0; k < 3; ++k) {
      const double want_g = (1 + gs[k]) * g->value[kFlightP + k];
      const double want_a = (1 + as[k]) * a->value[kFlightAx + k];
      EXPECT_NEAR(row.value[kFlightP + k], want_g, 1e-12 * std::abs(want_g) + 1e-15) << row.t_s;
      EXPECT_NEAR(row.value[kFlightAx + k], want_a, 1e-12 * std::abs(want_a) + 1e-13) << row.t_s;
    }
    ++compared;
  }
  // 0 to 2 s at 1 kHz, less the last 3 (or 4, by the rounding of t + 0.003) rows.
  EXPECT_GE(compared, 1997);
  EXPECT_LE(compared, 1998);
  EXPECT_EQ(m.Count(kFlightX), 21);  // the position rows are all there
}

// The static port and the GNSS as `simulate --flight-data` writes them, against a
// separate path: the pressure is US 1976's at the trajectory's altitude (h_m) plus
// K q_c, q_c by the isentropic or the general Rayleigh pitot formula (written out
// here) at the trajectory's Mach, with K = 0.03 and no noise (to 1e-9 relative: trajectory.csv
// has 15 significant digits, and the Mach's enter q_c to the 7th power); the GNSS
// fix's latitude, longitude and height, converted back to the site's NED frame,
// are the trajectory's x, y, z (to 1e-6 m: the geodetic round trip's rounding and
// the 15 digits of 1e4 m); the rates give the rows, the columns are the new ones.
TEST_F(AppFlightData, StaticPressureAndGnssColumns) {
  const RunResult r =
      Run("simulate check.yaml -o sim_p --flight-data sensors.csv --imu-rate-hz 0 "
          "--position-rate-hz 0 --pressure-rate-hz 50 --static-source-k 0.03 --gnss-rate-hz 5 "
          "--gnss-site=39.39,-75.5,0");
  ASSERT_EQ(r.status, 0) << r.err;
  const data::FlightData f = data::ReadFlightData(Path("sensors.csv"));
  const std::vector<std::string> expected = {"t_s", "p_pa", "lat_deg", "lon_deg", "gnss_h_m"};
  EXPECT_EQ(f.columns, expected);
  EXPECT_EQ(f.Count(data::kFlightStaticPressure), 101);
  auto traj = ReadTrajectory(dir_ / "sim_p/trajectory.csv");
  const std::vector<double>& t = traj["t_s"];
  const dynamics::Atmosphere us = dynamics::Atmosphere::Us1976();
  const data::Geodetic site{39.39 * kDeg, -75.5 * kDeg, 0.0};
  const double gamma = 1.4;
  int pressures = 0, fixes = 0, subsonic = 0, supersonic = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const data::FlightDataRow* row = RowAt(f, t[i]);
    if (!row) continue;
    if (row->present[data::kFlightStaticPressure]) {
      const double p = us.Pressure(traj["h_m"][i]), m2 = traj["mach"][i] * traj["mach"][i];
      // The check flight slows from Mach 2 to below 1: both of q_c's regimes.
      const double pitot =
          m2 <= 1.0 ? std::pow(1 + (gamma - 1) / 2 * m2, gamma / (gamma - 1))
                    : std::pow((gamma + 1) * (gamma + 1) * m2 / (4 * gamma * m2 - 2 * (gamma - 1)),
                               gamma / (gamma - 1)) *
                          (1 - gamma + 2 * gamma * m2) / (gamma + 1);
      (m2 <= 1.0 ? subsonic : supersonic) += 1;
      const double expected_pa = p + 0.03 * p * (pitot - 1);
      EXPECT_NEAR(row->value[data::kFlightStaticPressure], expected_pa, 1e-9 * expected_pa) << t[i];
      ++pressures;
    }
    if (row->gnss.present) {
      ASSERT_TRUE(row->gnss.has_height);
      const auto ned = data::GeodeticToNed(
          {row->gnss.latitude_rad, row->gnss.longitude_rad, row->gnss.height_m}, site);
      EXPECT_NEAR(ned[0], traj["x_m"][i], 1e-6) << t[i];
      EXPECT_NEAR(ned[1], traj["y_m"][i], 1e-6) << t[i];
      EXPECT_NEAR(ned[2], traj["z_m"][i], 1e-6) << t[i];
      ++fixes;
    }
  }
  EXPECT_EQ(pressures, 101);
  EXPECT_GT(subsonic, 0);
  EXPECT_GT(supersonic, 0);
  EXPECT_EQ(fixes, 11);
  const std::string text = Read(Path("sensors.csv"));
  EXPECT_NE(text.find("# static pressure (p) at 50 Hz"), std::string::npos);
  EXPECT_NE(text.find("# GNSS (lat, lon, WGS-84 height) at 5 Hz"), std::string::npos);
}

TEST_F(AppFlightData, BadPressureAndGnssOptionsAreOneLineErrors) {
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--gnss-rate-hz 5", "--gnss-site: give LAT_DEG,LON_DEG,ELEVATION_M"},
           {"--gnss-rate-hz 5 --gnss-site=91,0,0", "--gnss-site: latitude outside [-90, 90]"},
           {"--pressure-rate-hz -1", "--pressure-rate-hz: must be finite and not negative"},
           {"--pressure-noise-pa -1", "--pressure-noise-pa: must be finite"},
           {"--static-source-k 1.5", "--static-source-k: |K| must be below 1"}}) {
    SCOPED_TRACE(args);
    const RunResult r = Run("simulate check.yaml -o sim_bad --flight-data x.csv " + args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(Path("x.csv")));
  }
}

}  // namespace app_flight_data_test
}  // namespace aerofit

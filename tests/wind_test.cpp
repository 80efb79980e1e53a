// Wind in the forward model (aerofit/dynamics/wind.hpp, docs/model.md "Wind") against
// independent truth:
//  - Galilean invariance: in a steady wind W, a body flies in the air mass as it
//    flies in still air, started with the same air-relative velocity; over the
//    ground it is displaced by W t. This checks the air-relative velocity in every
//    aerodynamic term, and the omega x W_B part of alpha_dot and beta_dot (Case 2),
//    which the capsule's pitch damping (C_m(q+alpha_dot)) feels.
//  - alpha_dot and beta_dot in a shear, against central differences of alpha and
//    beta along the flow x + h x' (the T_BP^T (dW/dh) h' part).
//  - The profile's C1 interpolant and its slope against finite differences.
//  - The case file's wind (docs/case-format.md, "wind"): read as written, and every
//    bad wind one InputError naming the file, the line and the key or column.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "aerofit/data/case_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/dynamics/simulate.hpp"
#include "dynamics/derived.hpp"
#include "dynamics/equations_of_motion.hpp"
#include "dynamics/wind_angles.hpp"

namespace aerofit::dynamics {
namespace wind_test {

data::CaseFile Capsule() {
  return data::ReadCase(std::string(AEROFIT_SOURCE_DIR) + "/cases/capsule/capsule.yaml");
}

TEST(Wind, SteadyWindIsStillAirDisplacedByWindTimesTime) {
  data::CaseFile c = Capsule();
  ASSERT_TRUE(c.model.wind.IsZero());
  ASSERT_FALSE(c.model.aero.c_m_q_plus_alpha_dot.IsZero()) << "the test needs Case 2 damping";
  const Vec3<double> w_planet(12.0, -30.0, 0.0);  // horizontal: the altitudes agree
  c.plan.times_s.clear();                         // the capsule's stations, as times on a grid
  c.plan.stations_x_m.clear();
  for (int k = 1; k <= 50; ++k) c.plan.times_s.push_back(c.t0_s + 0.01 * k);
  c.plan.t_end_s = c.plan.times_s.back();
  c.settings.relative_tolerance = 1e-12;
  c.settings.absolute_tolerance = 1e-12;
  const auto calm = Simulate(c.model, c.t0_s, c.initial_state, c.plan, c.settings);
  VehicleModel<double> windy_model = c.model;
  windy_model.wind = Wind<double>::Steady(w_planet);
  QuaternionState<double> x0 = c.initial_state;
  // The same air-relative velocity: over the ground it is v_air + T_BP^T W.
  const Mat3<double> t_bp = BodyToPlanet<double, kQuaternionStateSize>(x0);
  x0.segment<3>(kVelocityIndex) += t_bp.transpose() * w_planet;
  const auto windy = Simulate(windy_model, c.t0_s, x0, c.plan, c.settings);
  ASSERT_TRUE(calm.ok() && windy.ok());
  // The output grid's samples (the steps differ between the two runs).
  auto grid = [](const SimulationResult& r) {
    std::vector<TrajectorySample<double, kQuaternionStateSize>> g;
    for (const auto& s : r.samples)
      if (s.kind == SampleKind::kTime) g.push_back(s);
    return g;
  };
  const auto calm_grid = grid(calm), windy_grid = grid(windy);
  ASSERT_EQ(calm_grid.size(), windy_grid.size());
  ASSERT_GE(calm_grid.size(), 10u);
  double largest_alpha_dot = 0.0;
  for (std::size_t i = 0; i < calm_grid.size(); ++i) {
    const auto& a = calm_grid[i];
    const auto& b = windy_grid[i];
    ASSERT_EQ(a.t_s, b.t_s);
    const double t = a.t_s - c.t0_s;
    // Integrated separately to rtol 1e-12: agreement to ~1e-9 of each quantity's scale.
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(b.x[k], a.x[k] + w_planet[k] * t, 1e-9 * (1.0 + std::abs(a.x[k]))) << k;
    for (int k = 6; k < 13; ++k) EXPECT_NEAR(b.x[k], a.x[k], 1e-9) << k << " at " << t;
    const auto fa = ComputeFlightQuantities(c.model, a.x);
    const auto fb = ComputeFlightQuantities(windy_model, b.x);
    EXPECT_NEAR(fb.alpha_rad, fa.alpha_rad, 1e-9);
    EXPECT_NEAR(fb.beta_rad, fa.beta_rad, 1e-9);
    EXPECT_NEAR(fb.airspeed_m_s, fa.airspeed_m_s, 1e-9 * fa.airspeed_m_s);
    EXPECT_NEAR(fb.alpha_dot_rad_s, fa.alpha_dot_rad_s,
                1e-7 * (1.0 + std::abs(fa.alpha_dot_rad_s)));
    EXPECT_NEAR(fb.beta_dot_rad_s, fa.beta_dot_rad_s, 1e-7 * (1.0 + std::abs(fa.beta_dot_rad_s)));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(fb.wind_planet_m_s[k], w_planet[k], 0.0);
    largest_alpha_dot = std::max(largest_alpha_dot, std::abs(fa.alpha_dot_rad_s));
  }
  // The capsule pitches: the rates are not trivially zero.
  EXPECT_GT(largest_alpha_dot, 0.1);
}

TEST(Wind, AngleRatesInAShearAreTheDerivativesOfTheAngles) {
  VehicleModel<double> model = Capsule().model;
  // A profile with curvature, crossed by a descending, rolling, pitching body.
  model.wind.altitude_m = {0.0, 1000.0, 2500.0, 4000.0};
  model.wind.north_m_s = {2.0, 8.0, 15.0, 9.0};
  model.wind.east_m_s = {-3.0, 5.0, 22.0, 30.0};
  model.wind.down_m_s = {0.0, 0.5, -1.0, 0.2};
  QuaternionState<double> x;
  x << 0.0, 0.0, -1800.0, 180.0, 12.0, -25.0, 1.5, -0.4, 0.7, 0.0, 0.0, 0.0, 1.0;
  const Eigen::Quaterniond q = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX());
  x.segment<4>(kAttitudeIndex) << q.x(), q.y(), q.z(), q.w();
  QuaternionState<double> xdot;
  RhsWorkspace<double> ws;
  ASSERT_TRUE((EvaluateRhs<double, kQuaternionStateSize>(model, x, &xdot, &ws)));
  ASSERT_GT(xdot[2], 50.0) << "the body must cross the shear";  // descending: Z_P' > 0
  auto angles = [&](const QuaternionState<double>& y) {
    return ComputeWindAngles<double>(AirVelocityBody<double, kQuaternionStateSize>(model, y));
  };
  const double h = 1e-6;
  const auto plus = angles(x + h * xdot), minus = angles(x - h * xdot);
  const double alpha_dot = (plus.alpha_rad - minus.alpha_rad) / (2 * h);
  const double beta_dot = (plus.beta_rad - minus.beta_rad) / (2 * h);
  // Central differences: truncation O(h^2) ~ 1e-12, round-off ~ 1e-16 / h = 1e-10.
  EXPECT_NEAR(ws.angle_rates.alpha_dot_rad_s, alpha_dot, 1e-8);
  EXPECT_NEAR(ws.angle_rates.beta_dot_rad_s, beta_dot, 1e-8);
  // The shear's part is far above that tolerance: without it the rates would be off.
  const auto sample = model.wind.Evaluate(-x[2]);
  const double h_dot = -xdot[2];
  EXPECT_GT((sample.shear_planet_per_s * h_dot).norm() / ws.flow.angles.airspeed_m_s, 1e-3);
}

TEST(Wind, ProfileSlopeIsTheDerivativeOfItsValue) {
  Wind<double> w;
  w.altitude_m = {0.0, 1000.0, 2500.0, 4000.0, 4100.0};
  w.north_m_s = {2.0, 8.0, 15.0, 9.0, 9.5};
  w.east_m_s = {-3.0, 5.0, 22.0, 30.0, 31.0};
  w.down_m_s = {0.0, 0.5, -1.0, 0.2, 0.0};
  for (double h : {10.0, 999.0, 1001.0, 1700.0, 3999.0, 4050.0}) {
    const auto s = w.Evaluate(h);
    const double d = 1e-4;
    const auto up = w.Evaluate(h + d), down = w.Evaluate(h - d);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(s.shear_planet_per_s[k],
                  (up.velocity_planet_m_s[k] - down.velocity_planet_m_s[k]) / (2 * d), 1e-7)
          << "h " << h << " component " << k;
  }
  // The nodes are interpolated exactly; outside, the end values are held, slope 0.
  EXPECT_DOUBLE_EQ(w.Evaluate(2500.0).velocity_planet_m_s[1], 22.0);
  EXPECT_DOUBLE_EQ(w.Evaluate(-50.0).velocity_planet_m_s[0], 2.0);
  EXPECT_EQ(w.Evaluate(5000.0).shear_planet_per_s.norm(), 0.0);
  // A steady wind: the same at every altitude, no shear.
  const auto steady = Wind<double>::Steady({1.0, 2.0, 3.0});
  EXPECT_EQ(steady.Evaluate(12345.0).velocity_planet_m_s, Vec3<double>(1.0, 2.0, 3.0));
  EXPECT_EQ(steady.Evaluate(12345.0).shear_planet_per_s.norm(), 0.0);
}

TEST(Wind, InvalidProfilesAreRefused) {
  Wind<double> w;
  w.altitude_m = {0.0, 100.0};
  w.north_m_s = {1.0, 2.0};
  w.east_m_s = {1.0};
  w.down_m_s = {0.0, 0.0};
  std::string error;
  EXPECT_FALSE(w.IsValid(&error));
  EXPECT_NE(error.find("north, east and down"), std::string::npos) << error;
  w.east_m_s = {1.0, 2.0};
  w.altitude_m = {100.0, 100.0};
  EXPECT_FALSE(w.IsValid(&error));
  EXPECT_NE(error.find("increasing"), std::string::npos) << error;
  w.altitude_m = {0.0, 100.0};
  w.down_m_s = {0.0, std::nan("")};
  EXPECT_FALSE(w.IsValid(&error));
  EXPECT_NE(error.find("finite"), std::string::npos) << error;
}

}  // namespace wind_test
}  // namespace aerofit::dynamics

namespace aerofit::data {
namespace wind_test {

namespace fs = std::filesystem;

class WindCase : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aerofit_wind_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path nesc = fs::path(AEROFIT_SOURCE_DIR) / "cases/nesc07";
    fs::copy(nesc / "sphere.aero.yaml", dir_ / "sphere.aero.yaml");
    std::ifstream in(nesc / "nesc07.yaml");
    std::string line;
    while (std::getline(in, line)) {
      if (line.find("wind:") != std::string::npos && line.find("model") != std::string::npos)
        line = "  WIND";
      if (line.rfind("aero:", 0) == 0) line = "aero: sphere.aero.yaml";
      template_ += line + "\n";
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// The case with `wind` in place of its wind line (line 28 of the file).
  std::string Case(const std::string& wind) {
    std::string text = template_;
    text.replace(text.find("  WIND"), 6, wind);
    const fs::path p = dir_ / "case.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
  int WindLine() const {
    int n = 1;
    for (char ch : template_.substr(0, template_.find("  WIND"))) n += ch == '\n';
    return n;
  }
  std::string Table(const std::string& csv) {
    std::ofstream(dir_ / "wind.csv") << csv;
    return Case("  wind: {model: table, file: wind.csv}");
  }
  InputError ErrorOf(const std::string& path) {
    try {
      ReadCase(path);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no error for " << path;
    return InputError("", 0, "", "");
  }

  fs::path dir_;
  std::string template_;
};

TEST_F(WindCase, SteadyAndTableAreRead) {
  const CaseFile steady =
      ReadCase(Case("  wind: {model: steady, north_m_s: 1, east_m_s: -2, down_m_s: 0.5}"));
  ASSERT_EQ(steady.model.wind.altitude_m.size(), 1u);
  EXPECT_EQ(steady.model.wind.Evaluate(3000.0).velocity_planet_m_s, Eigen::Vector3d(1, -2, 0.5));
  const CaseFile table =
      ReadCase(Table("h_m,north_m_s,east_m_s,down_m_s\n0,0,-6,0\n5000,1,4,0\n9000,2,10,0\n"));
  ASSERT_EQ(table.model.wind.altitude_m.size(), 3u);
  EXPECT_EQ(table.model.wind.Evaluate(5000.0).velocity_planet_m_s, Eigen::Vector3d(1, 4, 0));
  // No wind key: no wind.
  EXPECT_TRUE(ReadCase(Case("")).model.wind.IsZero());
}

TEST_F(WindCase, SteadyWithoutAComponentNamesIt) {
  const InputError e = ErrorOf(Case("  wind: {model: steady, north_m_s: 1, east_m_s: 2}"));
  EXPECT_EQ(e.line(), WindLine());
  EXPECT_NE(e.key().find("down_m_s"), std::string::npos) << e.what();
}

TEST_F(WindCase, UnknownModelIsRefusedAtItsKey) {
  const InputError e = ErrorOf(Case("  wind: {model: gusty}"));
  EXPECT_EQ(e.line(), WindLine());
  EXPECT_NE(e.key().find("model"), std::string::npos) << e.what();
}

TEST_F(WindCase, TableNotIncreasingNamesTheRowAndColumn) {
  const InputError e =
      ErrorOf(Table("h_m,north_m_s,east_m_s,down_m_s\n0,0,-6,0\n5000,1,4,0\n5000,2,10,0\n"));
  EXPECT_NE(e.file().find("wind.csv"), std::string::npos) << e.what();
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(e.key().find("h_m"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("increasing"), std::string::npos) << e.what();
}

TEST_F(WindCase, TableWithoutAComponentColumnNamesIt) {
  const InputError e = ErrorOf(Table("h_m,north_m_s,east_m_s\n0,0,-6\n5000,1,4\n"));
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.key(), "down_m_s");
}

TEST_F(WindCase, TableWithANonFiniteOrEmptyCellNamesIt) {
  for (const std::string cell : {"nan", "inf", ""}) {
    const InputError e = ErrorOf(
        Table("h_m,north_m_s,east_m_s,down_m_s\n0,0,-6,0\n5000,1," + cell + ",0\n9000,2,10,0\n"));
    EXPECT_EQ(e.line(), 3) << cell << ": " << e.what();
    EXPECT_NE(e.key().find("east_m_s"), std::string::npos) << cell << ": " << e.what();
  }
}

}  // namespace wind_test
}  // namespace aerofit::data

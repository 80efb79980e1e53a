// Models outside their range (issue 14, item 4): US 1976 and a table atmosphere hold
// their end values, a case starting outside US 1976 is refused, and a failed
// integration names its last state and the likely cause.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "aerofit/data/case_file.hpp"
#include "aerofit/data/flight_case.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/dynamics/atmosphere.hpp"
#include "aerofit/dynamics/simulate.hpp"
#include "tests/test_models.hpp"

namespace aerofit {
namespace models_out_of_range_test {

namespace fs = std::filesystem;
using dynamics::Atmosphere;
constexpr double kDeg = M_PI / 180.0;

// Above 86 km the seven layers end; extrapolated, the last one reached a negative
// temperature above about 183 km. Held, every altitude above has the top's values.
TEST(ModelsOutOfRange, Us1976HoldsItsTopValuesAbove86Km) {
  const Atmosphere atm = Atmosphere::Us1976();
  double low_m = 0.0, high_m = 0.0;
  ASSERT_TRUE(atm.DefinedRange(&low_m, &high_m));
  EXPECT_EQ(low_m, -5000.0);
  EXPECT_NEAR(high_m, 86000.0, 0.05);  // 84,852 m geopotential
  const auto top = atm.Evaluate(high_m);
  // The standard's printed values at 86 km (Table I): 6.9578e-6 kg/m^3, 274.10 m/s.
  EXPECT_NEAR(top.density_kg_m3, 6.9578e-6, 1e-10);
  EXPECT_NEAR(top.speed_of_sound_m_s, 274.10, 0.01);
  for (const double h_m : {86001.0, 120e3, 183e3, 200e3, 1e6, 1e9}) {
    const auto s = atm.Evaluate(h_m);
    EXPECT_EQ(s.density_kg_m3, top.density_kg_m3) << h_m;
    EXPECT_EQ(s.speed_of_sound_m_s, top.speed_of_sound_m_s) << h_m;
    double p = 0, t = 0;
    atm.Us1976State(h_m, &p, &t);
    EXPECT_NEAR(t, 186.946, 1e-3) << h_m;  // the top's molecular-scale temperature
  }
  // Held values do not change with altitude: a zero derivative under Jets.
  using J = ceres::Jet<double, 1>;
  const auto sj = atm.Evaluate(J(200e3, 0));
  EXPECT_EQ(sj.density_kg_m3.v[0], 0.0);
  EXPECT_EQ(sj.speed_of_sound_m_s.v[0], 0.0);
  // Inside, unchanged: the derivative is the layer's.
  EXPECT_LT(atm.Evaluate(J(80e3, 0)).density_kg_m3.v[0], 0.0);
}

// The standard's tables begin at -5 km; below, the values there hold. Extrapolated,
// -346 km gave 15,936 kg/m^3. The values at -5 km from the first layer's closed form
// (T_M = T0 + L H, P = P0 (T0 / T_M)^(g0 M0 / (R* L)), H = r0 Z / (r0 + Z)).
TEST(ModelsOutOfRange, Us1976HoldsItsBottomValuesBelowMinus5Km) {
  using namespace dynamics::us1976;
  const Atmosphere atm = Atmosphere::Us1976();
  const auto bottom = atm.Evaluate(-5000.0);
  const double h = kEarthRadius_m * -5000.0 / (kEarthRadius_m - 5000.0);
  const double t = 288.15 - 0.0065 * h;
  const double p = 101325.0 * std::pow(288.15 / t, kG0_m_s2 * kMolarMass_kg_kmol /
                                                       (kGasConstant_J_kmol_K * -0.0065));
  const double r = kGasConstant_J_kmol_K / kMolarMass_kg_kmol;
  EXPECT_NEAR(bottom.density_kg_m3, p / (r * t), 1e-12);
  EXPECT_NEAR(bottom.speed_of_sound_m_s, std::sqrt(1.4 * r * t), 1e-9);
  EXPECT_NEAR(bottom.density_kg_m3, 1.9311, 1e-4);
  // -7000 km lies below -r0, where the geopotential formula changes sign.
  for (const double h_m : {-5001.0, -20e3, -346e3, -7e6}) {
    const auto s = atm.Evaluate(h_m);
    EXPECT_EQ(s.density_kg_m3, bottom.density_kg_m3) << h_m;
    EXPECT_EQ(s.speed_of_sound_m_s, bottom.speed_of_sound_m_s) << h_m;
  }
}

// A table holds its end values (aerofit/dynamics/hermite.hpp), as docs/case-format.md says.
TEST(ModelsOutOfRange, TableAtmosphereHoldsItsEndValues) {
  const Atmosphere atm =
      Atmosphere::Table({0.0, 1000.0, 3000.0}, {1.2, 1.1, 0.9}, {340.0, 336.0, 328.0});
  std::string error;
  ASSERT_TRUE(atm.IsValid(&error)) << error;
  double low_m = 0.0, high_m = 0.0;
  ASSERT_TRUE(atm.DefinedRange(&low_m, &high_m));
  EXPECT_EQ(low_m, 0.0);
  EXPECT_EQ(high_m, 3000.0);
  for (const double h_m : {-1.0, -500.0, -1e6}) {
    EXPECT_NEAR(atm.Evaluate(h_m).density_kg_m3, 1.2, 1e-15) << h_m;
    EXPECT_EQ(atm.Evaluate(h_m).speed_of_sound_m_s, 340.0) << h_m;
  }
  for (const double h_m : {3000.5, 1e5, 1e9}) {
    EXPECT_NEAR(atm.Evaluate(h_m).density_kg_m3, 0.9, 1e-15) << h_m;
    EXPECT_EQ(atm.Evaluate(h_m).speed_of_sound_m_s, 328.0) << h_m;
  }
  double ignored_low = 0.0, ignored_high = 0.0;
  EXPECT_FALSE(Atmosphere::Constant(1.2, 340).DefinedRange(&ignored_low, &ignored_high));
  EXPECT_FALSE(Atmosphere::Exponential(1.2, 7200, 340).DefinedRange(&ignored_low, &ignored_high));
}

// The failure text names the state and, from it, the likely cause.
TEST(ModelsOutOfRange, FailedStateNamesDensityOutOfRange) {
  auto model = testing::CapsuleModel();
  model.atmosphere = Atmosphere::Exponential(1.225, 7200.0, 340.0);
  auto x = testing::InitialState(50.0, 0, 0, 0, 0, 0, 0, 0, 0);
  x[2] = 346e3;  // 346 km underground: 1.225 exp(48) kg/m^3
  const std::string text = dynamics::DescribeFailedState(model, 12.5, x);
  EXPECT_NE(text.find("t = 12.5 s: h = -346 km, V = 50 m/s"), std::string::npos) << text;
  EXPECT_NE(text.find("likely cause: the density of the exponential atmosphere"), std::string::npos)
      << text;
  EXPECT_NE(text.find("is out of range"), std::string::npos) << text;
}

TEST(ModelsOutOfRange, FailedStateNamesAlphaTotalNear180Deg) {
  const auto model = testing::CapsuleModel();
  const double v = 100.0;
  const auto x = testing::InitialState(v * std::cos(170 * kDeg), 0, v * std::sin(170 * kDeg), 0, 0,
                                       0, 0, 0, 0);
  const std::string text = dynamics::DescribeFailedState(model, 1.0, x);
  EXPECT_NE(text.find("alpha_T = 170 deg,"), std::string::npos) << text;
  EXPECT_NE(text.find("likely cause: alpha_T = 170 deg is near 180 deg"), std::string::npos)
      << text;
  // The capsule's C_N_T = 0.1 alpha_T: 0.314 at 180 deg, so its normal force jumps.
  EXPECT_NE(text.find("C_N_T = 0.3142"), std::string::npos) << text;
}

// End to end: a coefficient that is NaN makes the state non-finite; the message says
// which coefficient.
TEST(ModelsOutOfRange, SimulateNamesANonFiniteCoefficient) {
  auto model = testing::CapsuleModel();
  model.aero.c_m0_t = dynamics::Curve<double>::Constant(std::nan(""));
  const auto x0 = testing::InitialState(100.0, 0, 5.0, 0, 0, 0, 0, 0, 0);
  dynamics::OutputPlan plan;
  plan.t_end_s = 0.1;
  const auto r = dynamics::Simulate(model, 0.0, x0, plan, dynamics::SimulationSettings());
  ASSERT_FALSE(r.ok());
  // It stops at once (it ran 10^7 steps with t = NaN, "too many steps", in 12 s).
  EXPECT_EQ(r.status, dynamics::IntegrationStatus::kNonFinite) << r.termination;
  EXPECT_LT(r.rhs_evaluations, 10) << r.termination;
  EXPECT_NE(r.termination.find("at the last accepted state (t = 0 s: h = 1 km"), std::string::npos)
      << r.termination;
  EXPECT_NE(r.termination.find("likely cause: non-finite static coefficient C_m, C_n"),
            std::string::npos)
      << r.termination;
}

// A case that starts outside US 1976's range is refused, naming the altitude's line.
TEST(ModelsOutOfRange, CaseStartingAbove86KmWithUs1976IsRefused) {
  const fs::path dir = fs::temp_directory_path() / "aerofit_models_out_of_range";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "aero.yaml") << "reference: {length_m: 0.1, area_m2: 0.01, rate_nondim: "
                                      "D/2V,\n"
                                      "            centre_of_mass_m: {xi_m: 0, eta_m: 0, "
                                      "zeta_m: 0}}\n"
                                      "static_model: axisymmetric\n"
                                      "static:\n"
                                      "  C_A_T: {constant: 1.2}\n"
                                      "  C_N_T: {constant: 0}\n"
                                      "  C_m0_T: {constant: 0}\n";
  const auto write_case = [&](const std::string& position) {
    std::ofstream(dir / "case.yaml")
        << "name: high\n"
           "vehicle:\n"
           "  mass_kg: 1.5\n  ixx_kg_m2: 0.002\n  iyy_kg_m2: 0.01\n  izz_kg_m2: 0.01\n"
           "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}\n"
           "environment:\n"
           "  gravity: {preset: earth}\n"
           "  atmosphere: {model: us1976}\n"
           "aero: aero.yaml\n"
           "initial_state:\n"
           "  position_m:\n"
           "    x_m: 0\n"
           "    y_m: 0\n"
           "    " +
               position +
               "\n"
               "  speed_m_s: 7000\n  alpha_deg: 0\n  beta_deg: 0\n"
               "  psi_deg: 0\n  theta_deg: 0\n  phi_deg: 0\n"
               "  p_deg_s: 0\n  q_deg_s: 0\n  r_deg_s: 0\n"
               "output: {t_end_s: 1, dt_s: 0.1}\n";
  };
  const std::string path = (dir / "case.yaml").string();
  write_case("altitude_m: 80000");
  EXPECT_NO_THROW(data::ReadCase(path));
  write_case("altitude_m: 200000");
  try {
    data::ReadCase(path);
    ADD_FAILURE() << "200 km with us1976 was accepted";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.line(), 16) << e.what();
    EXPECT_EQ(e.key(), "initial_state.position_m.altitude_m") << e.what();
    EXPECT_NE(e.message().find("altitude 200 km is outside the US 1976 atmosphere (-5 to 86 km)"),
              std::string::npos)
        << e.what();
  }
  write_case("z_m: 346000");  // underground
  try {
    data::ReadCase(path);
    ADD_FAILURE() << "-346 km with us1976 was accepted";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.line(), 16) << e.what();
    EXPECT_EQ(e.key(), "initial_state.position_m.z_m") << e.what();
  }
  fs::remove_all(dir);
}

TEST(ModelsOutOfRange, FlightCaseStartingAbove86KmWithUs1976IsRefused) {
  // cases/capsule_descent (US 1976, a nominal entry state at 48.2 km) with its
  // initial state put at 200 km: refused at that key, as a simulate case is.
  const fs::path src = fs::path(AEROFIT_SOURCE_DIR) / "cases" / "capsule_descent";
  const fs::path dir = fs::temp_directory_path() / "aerofit_flight_out_of_range";
  fs::remove_all(dir);
  fs::copy(src, dir, fs::copy_options::recursive);
  std::ifstream in(dir / "capsule_descent.yaml");
  std::stringstream text;
  text << in.rdbuf();
  in.close();
  std::string yaml = text.str();
  const std::string nominal = "altitude_m: 48200}";
  const std::size_t at = yaml.find(nominal);
  ASSERT_NE(at, std::string::npos);
  const int line = 1 + static_cast<int>(std::count(yaml.begin(), yaml.begin() + at, '\n'));
  EXPECT_NO_THROW(data::ReadFlightCase((dir / "capsule_descent.yaml").string()));
  yaml.replace(at, nominal.size(), "altitude_m: 200000}");
  std::ofstream(dir / "capsule_descent.yaml") << yaml;
  try {
    data::ReadFlightCase((dir / "capsule_descent.yaml").string());
    ADD_FAILURE() << "a flight case starting at 200 km with us1976 was accepted";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), "initial_state.position_m.altitude_m") << e.what();
    EXPECT_NE(e.message().find("altitude 200 km is outside the US 1976 atmosphere"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace models_out_of_range_test
}  // namespace aerofit

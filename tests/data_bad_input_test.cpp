// Every kind of bad input gives one InputError naming the right file, line and key.
// Each test starts from a good case (aero database, table), breaks one line, and
// checks where the error points.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/case_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "data/csv_table.hpp"
#include "tests/test_lines.hpp"

namespace aerofit {
namespace data_bad_input_test {

namespace fs = std::filesystem;

// Line numbers below refer to these texts (1-based).
const std::vector<std::string> kCase = {
    "name: bad",                                                                 // 1
    "vehicle:",                                                                  // 2
    "  mass_kg: 2",                                                              // 3
    "  ixx_kg_m2: 0.01",                                                         // 4
    "  iyy_kg_m2: 0.02",                                                         // 5
    "  izz_kg_m2: 0.02",                                                         // 6
    "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}",                        // 7
    "environment:",                                                              // 8
    "  gravity: {preset: earth}",                                                // 9
    "  atmosphere: {model: constant, rho_kg_m3: 1.2, speed_of_sound_m_s: 340}",  // 10
    "aero: aero.yaml",                                                           // 11
    "initial_state:",                                                            // 12
    "  position_m: {x_m: 0, y_m: 0, altitude_m: 100}",                           // 13
    "  speed_m_s: 50",                                                           // 14
    "  alpha_deg: 2",                                                            // 15
    "  psi_deg: 0",                                                              // 16
    "  theta_deg: 0",                                                            // 17
    "  phi_deg: 0",                                                              // 18
    "  p_deg_s: 0",                                                              // 19
    "  q_deg_s: 0",                                                              // 20
    "  r_deg_s: 0",                                                              // 21
    "output:",                                                                   // 22
    "  t_end_s: 1",                                                              // 23
    "  times_s: [0.25, 0.5, 1]",                                                 // 24
    "settings:",                                                                 // 25
    "  integrator: dopri5",                                                      // 26
};
const std::vector<std::string> kAero = {
    "reference:",                                          // 1
    "  length_m: 0.1",                                     // 2
    "  area_m2: 0.01",                                     // 3
    "  rate_nondim: D/2V",                                 // 4
    "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}",  // 5
    "static_model: axisymmetric",                          // 6
    "static:",                                             // 7
    "  C_A_T: {table: ca.csv}",                            // 8
    "dynamic:",                                            // 9
    "  C_lp: {constant: -0.1}",                            // 10
};
const std::vector<std::string> kTable = {
    "alpha_t_deg,value",  // 1
    "0,1.0",              // 2
    "10,1.1",             // 3
    "20,1.3",             // 4
};

using aerofit::testing::Lines;

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("aerofit_bad_input_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    case_ = Lines{kCase};
    aero_ = Lines{kAero};
    table_ = Lines{kTable};
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
  }

  /// Writes the three files and reads the case; returns the error it must throw.
  data::InputError ReadCaseError() {
    Write("case.yaml", case_.Text());
    Write("aero.yaml", aero_.Text());
    Write("ca.csv", table_.Text());
    return ErrorOf([&] { data::ReadCase(Path("case.yaml")); });
  }

  static data::InputError ErrorOf(const std::function<void()>& f) {
    try {
      f();
    } catch (const data::InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no InputError thrown";
    return data::InputError("", -1, "", "");
  }

  /// Checks where the error points, that `message_part` is in the message, and the
  /// one-line form FILE:LINE: KEY: message.
  void Expect(const data::InputError& e, const std::string& file, int line, const std::string& key,
              const std::string& message_part) const {
    EXPECT_EQ(e.file(), Path(file)) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(e.message().find(message_part), std::string::npos) << e.what();
    std::string prefix = Path(file) + (line > 0 ? ":" + std::to_string(line) : "") + ": ";
    if (!key.empty()) prefix += key + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }

  fs::path dir_;
  Lines case_, aero_, table_;
};

TEST_F(BadInput, GoodFilesRead) {
  Write("case.yaml", case_.Text());
  Write("aero.yaml", aero_.Text());
  Write("ca.csv", table_.Text());
  EXPECT_NO_THROW(data::ReadCase(Path("case.yaml")));
}

TEST_F(BadInput, MissingKey) {
  case_.Erase(3);
  Expect(ReadCaseError(), "case.yaml", 2, "vehicle.mass_kg", "missing");
}

TEST_F(BadInput, MissingBlock) {
  case_.Erase(22).Erase(22).Erase(22);  // the output block
  Expect(ReadCaseError(), "case.yaml", 1, "output", "missing");
}

TEST_F(BadInput, MissingAngle) {
  case_.Erase(17);
  Expect(ReadCaseError(), "case.yaml", 12, "initial_state.theta_deg", "theta_rad");
}

TEST_F(BadInput, UnknownKey) {
  case_.Insert(4, "  colour: red");
  Expect(ReadCaseError(), "case.yaml", 4, "vehicle.colour", "unknown key");
}

TEST_F(BadInput, MisspeltKeyNamesTheNearest) {
  case_.Set(14, "  sped_m_s: 50");
  Expect(ReadCaseError(), "case.yaml", 14, "initial_state.sped_m_s", "did you mean speed_m_s");
}

TEST_F(BadInput, KeyWithoutUnit) {
  case_.Set(3, "  mass: 2");
  Expect(ReadCaseError(), "case.yaml", 3, "vehicle.mass", "a unit is required, use mass_kg");
}

TEST_F(BadInput, RateWithoutUnit) {
  case_.Set(19, "  p: 0");
  Expect(ReadCaseError(), "case.yaml", 19, "initial_state.p", "use p_deg_s or p_rad_s");
}

TEST_F(BadInput, UnitNotAccepted) {
  case_.Set(4, "  ixx_slug_ft2: 0.01");
  Expect(ReadCaseError(), "case.yaml", 4, "vehicle.ixx_slug_ft2", "use ixx_kg_m2");
}

TEST_F(BadInput, RepeatedKey) {
  case_.Insert(4, "  mass_kg: 3");
  Expect(ReadCaseError(), "case.yaml", 4, "vehicle.mass_kg", "repeated");
}

TEST_F(BadInput, BothUnitsOfAnAngle) {
  case_.Insert(16, "  alpha_rad: 0.1");
  Expect(ReadCaseError(), "case.yaml", 16, "initial_state.alpha_rad", "not both");
}

TEST_F(BadInput, AlphaBetaMixedWithTotalAngle) {
  case_.Insert(16, "  alpha_t_deg: 3");
  Expect(ReadCaseError(), "case.yaml", 16, "initial_state.alpha_t_deg", "not both");
}

TEST_F(BadInput, NegativeMass) {
  case_.Set(3, "  mass_kg: -2");
  Expect(ReadCaseError(), "case.yaml", 3, "vehicle.mass_kg", "positive");
}

TEST_F(BadInput, NotANumber) {
  case_.Set(14, "  speed_m_s: fast");
  Expect(ReadCaseError(), "case.yaml", 14, "initial_state.speed_m_s", "'fast'");
}

TEST_F(BadInput, InertiaNotPositiveDefinite) {
  case_.Insert(7, "  ixy_kg_m2: 0.05");  // ixx iyy - ixy^2 < 0
  // At the product that broke it (issue 14, item 5), not at ixx_kg_m2 with key vehicle.
  Expect(ReadCaseError(), "case.yaml", 7, "vehicle.ixy_kg_m2", "not positive definite");
}

TEST_F(BadInput, BadEnum) {
  case_.Set(26, "  integrator: rk45");
  Expect(ReadCaseError(), "case.yaml", 26, "settings.integrator", "dopri5");
}

TEST_F(BadInput, NonMonotonicTimes) {
  case_.Set(24, "  times_s:")
      .Insert(25, "    - 0.25")
      .Insert(26, "    - 0.2")
      .Insert(27, "    - 1");
  Expect(ReadCaseError(), "case.yaml", 26, "output.times_s[1]", "strictly increasing");
}

TEST_F(BadInput, TimeAfterEnd) {
  case_.Set(24, "  times_s: [0.25, 0.5, 2]");
  Expect(ReadCaseError(), "case.yaml", 24, "output.times_s[2]", "t_end_s");
}

TEST_F(BadInput, NonMonotonicStations) {
  case_.Set(24, "  stations_x_m: [5, 10, 10]");
  Expect(ReadCaseError(), "case.yaml", 24, "output.stations_x_m[2]", "strictly increasing");
}

TEST_F(BadInput, TwoOutputKinds) {
  case_.Insert(25, "  dt_s: 0.1");
  Expect(ReadCaseError(), "case.yaml", 22, "output", "exactly one");
}

TEST_F(BadInput, YamlSyntax) {
  case_.Set(14, "  speed_m_s: [50");
  const data::InputError e = ReadCaseError();
  EXPECT_EQ(e.file(), Path("case.yaml"));
  EXPECT_GE(e.line(), 14) << e.what();
  EXPECT_NE(e.message().find("YAML syntax"), std::string::npos) << e.what();
}

TEST_F(BadInput, BlockIsNotAMapping) {
  case_.Set(9, "  gravity: 9.81");
  Expect(ReadCaseError(), "case.yaml", 9, "environment.gravity", "expected a mapping");
}

TEST_F(BadInput, NonMonotonicTable) {
  table_.Set(4, "5,1.3");
  Expect(ReadCaseError(), "ca.csv", 4, "alpha_t_deg (column 1)", "strictly increasing");
}

TEST_F(BadInput, NonNumericCell) {
  table_.Set(3, "10,abc");
  Expect(ReadCaseError(), "ca.csv", 3, "value (column 2)", "'abc' is not a number");
}

TEST_F(BadInput, NanCell) {
  table_.Set(3, "10,nan");
  Expect(ReadCaseError(), "ca.csv", 3, "value (column 2)", "not a finite number");
}

TEST_F(BadInput, InfiniteCell) {
  table_.Set(2, "-inf,1.0");
  Expect(ReadCaseError(), "ca.csv", 2, "alpha_t_deg (column 1)", "not a finite number");
}

TEST_F(BadInput, EmptyCell) {
  table_.Set(3, "10,");
  Expect(ReadCaseError(), "ca.csv", 3, "value (column 2)", "empty cell");
}

TEST_F(BadInput, WrongColumnCount) {
  table_.Set(3, "10,1.1,7");
  // The extra cell's column is named (issue 14, item 5).
  Expect(ReadCaseError(), "ca.csv", 3, "column 3", "3 cells");
}

TEST_F(BadInput, EmptyCsvFile) {
  table_.lines.clear();
  Expect(ReadCaseError(), "ca.csv", 0, "", "empty file");
}

TEST_F(BadInput, TableArgumentWithoutUnit) {
  table_.Set(1, "alpha_t,value");
  Expect(ReadCaseError(), "ca.csv", 1, "alpha_t (column 1)", "use alpha_t_deg or alpha_t_rad");
}

TEST_F(BadInput, TableArgumentUnknown) {
  table_.Set(1, "gamma_deg,value");
  Expect(ReadCaseError(), "ca.csv", 1, "gamma_deg (column 1)", "not a table argument");
}

TEST_F(BadInput, IncompleteMachGrid) {
  table_.lines = {"mach,alpha_t_deg,value", "0.5,0,1", "0.5,10,1.1", "2,0,1.2"};
  Expect(ReadCaseError(), "ca.csv", 1, "", "mach = 2, alpha_t_deg = 10");
}

TEST_F(BadInput, RepeatedGridPoint) {
  table_.lines = {"mach,alpha_t_deg,value", "0.5,0,1", "0.5,10,1.1", "0.5,0,1.2"};
  Expect(ReadCaseError(), "ca.csv", 4, "alpha_t_deg (column 2)", "line 2");
}

TEST_F(BadInput, UnreadableAeroDatabase) {
  case_.Set(11, "aero: missing.yaml");
  Expect(ReadCaseError(), "missing.yaml", 0, "", "cannot read file");
}

TEST_F(BadInput, UnreadableTable) {
  aero_.Set(8, "  C_A_T: {table: nowhere.csv}");
  Expect(ReadCaseError(), "nowhere.csv", 0, "", "cannot read file");
}

TEST_F(BadInput, UnreadableCaseFile) {
  Expect(ErrorOf([&] { data::ReadCase(Path("no_such_case.yaml")); }), "no_such_case.yaml", 0, "",
         "cannot read file");
}

TEST_F(BadInput, CentreOfMassMismatch) {
  case_.Set(7, "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0.001}");
  Expect(ReadCaseError(), "case.yaml", 7, "vehicle.centre_of_mass_m",
         "dynamic coefficients cannot be moved to another centre of mass");
}

TEST_F(BadInput, CurveOfTheOtherStaticModel) {
  aero_.Set(8, "  C_A: {constant: 1}");
  Expect(ReadCaseError(), "aero.yaml", 8, "static.C_A", "belongs to static_model body_axes");
}

TEST_F(BadInput, CurveWithTwoForms) {
  aero_.Set(10, "  C_lp: {constant: -0.1, polynomial_rad: [1], argument: alpha}");
  Expect(ReadCaseError(), "aero.yaml", 10, "dynamic.C_lp", "only one");
}

TEST_F(BadInput, PolynomialWithoutUnit) {
  aero_.Set(10, "  C_lp: {polynomial: [1, 2], argument: alpha}");
  Expect(ReadCaseError(), "aero.yaml", 10, "dynamic.C_lp.polynomial",
         "use polynomial_rad, polynomial_deg or polynomial_mach");
}

TEST_F(BadInput, MachPolynomialInRadians) {
  aero_.Set(10, "  C_lp: {polynomial_rad: [1, 2], argument: mach}");
  Expect(ReadCaseError(), "aero.yaml", 10, "dynamic.C_lp.argument", "polynomial_mach");
}

TEST_F(BadInput, BadRateNondim) {
  aero_.Set(4, "  rate_nondim: D/4V");
  Expect(ReadCaseError(), "aero.yaml", 4, "reference.rate_nondim", "D/2V");
}

TEST_F(BadInput, NonPositiveReferenceArea) {
  aero_.Set(3, "  area_m2: 0");
  Expect(ReadCaseError(), "aero.yaml", 3, "reference.area_m2", "positive");
}

TEST_F(BadInput, AtmosphereTableNotIncreasing) {
  case_.Set(10, "  atmosphere: {model: table, file: air.csv}");
  Write("air.csv", "h_m,rho_kg_m3,a_m_s\n0,1.2,340\n0,1.1,339\n");
  Expect(ReadCaseError(), "air.csv", 3, "h_m (column 1)", "strictly increasing");
}

TEST_F(BadInput, AtmosphereKeyOfAnotherModel) {
  case_.Set(10, "  atmosphere: {model: us1976, rho_kg_m3: 1.2}");
  Expect(ReadCaseError(), "case.yaml", 10, "environment.atmosphere.rho_kg_m3", "unknown key");
}

TEST_F(BadInput, UnsafeCaseName) {
  case_.Set(1, "name: ../escape");
  Expect(ReadCaseError(), "case.yaml", 1, "name", "letters, digits");
}

TEST_F(BadInput, AeroDatabaseAlone) {
  Write("ca.csv", table_.Text());
  Write("db.yaml", aero_.Set(6, "static_model: conical").Text());
  Expect(ErrorOf([&] { data::ReadAeroDatabase(Path("db.yaml")); }), "db.yaml", 6, "static_model",
         "axisymmetric");
}

}  // namespace data_bad_input_test
}  // namespace aerofit

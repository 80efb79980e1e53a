// The fit case (docs/fit-case.md): a complete case with two shots in one CSV reads
// with everything converted and resolved (free terms, tie, sigmas, per-shot
// conditions); each bad input gives one InputError at the right file, line and key;
// the optional dispersions block reads, in SI; the documented example reads.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "aerofit/data/fit_case.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "tests/test_lines.hpp"

namespace aerofit {
namespace data_fit_case_test {

namespace fs = std::filesystem;
using dynamics::Curve;
using dynamics::CurveArgument;

constexpr double kDeg = data::kRadPerDeg;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Line numbers below refer to these texts (1-based).
const std::vector<std::string> kFit = {
    "name: fit-test",                                                            // 1
    "vehicle:",                                                                  // 2
    "  mass_kg: 2",                                                              // 3
    "  ixx_kg_m2: 0.01",                                                         // 4
    "  iyy_kg_m2: 0.02",                                                         // 5
    "  izz_kg_m2: 0.02",                                                         // 6
    "  centre_of_mass_m: {xi_m: 0.1, eta_m: 0, zeta_m: 0}",                      // 7
    "environment:",                                                              // 8
    "  gravity: {preset: earth}",                                                // 9
    "  atmosphere: {model: constant, rho_kg_m3: 1.2, speed_of_sound_m_s: 340}",  // 10
    "aero: aero.yaml",                                                           // 11
    "free:",                                                                     // 12
    "  - coefficient: C_m_q_plus_alpha_dot",                                     // 13
    "    terms: [0, 2]",                                                         // 14
    "    initial: [0.2, -20]",                                                   // 15
    "    lower: [-1, -100]",                                                     // 16
    "    upper: [1, 0]",                                                         // 17
    "  - coefficient: C_m0_T",                                                   // 18
    "    terms: [2, 1]",                                                         // 19
    "  - coefficient: C_lp",                                                     // 20
    "tie_yaw_to_pitch: true",                                                    // 21
    "sigmas:",                                                                   // 22
    "  position_m: 0.001",                                                       // 23
    "  phi_deg: 0.5",                                                            // 24
    "  theta_deg: 0.2",                                                          // 25
    "  psi_rad: 0.004",                                                          // 26
    "sigmas_nominal: false",                                                     // 27
    "loss: {type: cauchy, scale: 2}",                                            // 28
    "settings:",                                                                 // 29
    "  integrator: dopri5",                                                      // 30
    "  max_iterations: 20",                                                      // 31
    "  attitude_initial_guess_stations: 4",                                      // 32
    "shots:",                                                                    // 33
    "  - id: A",                                                                 // 34
    "    data: range.csv",                                                       // 35
    "  - id: B",                                                                 // 36
    "    data: range.csv",                                                       // 37
    "    conditions:",                                                           // 38
    "      rho_kg_m3: 1.1",                                                      // 39
    "      speed_of_sound_m_s: 330",                                             // 40
    "      mass_kg: 2.1",                                                        // 41
    "      iyy_kg_m2: 0.021",                                                    // 42
    "      centre_of_mass_m: {xi_m: 0.11, eta_m: 0, zeta_m: 0}",                 // 43
};
const std::vector<std::string> kAero = {
    "reference:",                                                                // 1
    "  length_m: 0.1",                                                           // 2
    "  area_m2: 0.01",                                                           // 3
    "  rate_nondim: D/2V",                                                       // 4
    "  centre_of_mass_m: {xi_m: 0.1, eta_m: 0, zeta_m: 0}",                      // 5
    "static_model: axisymmetric",                                                // 6
    "static:",                                                                   // 7
    "  C_A_T: {constant: 1.2}",                                                  // 8
    "  C_N_T: {polynomial_rad: [0, 2.5], argument: alpha_t}",                    // 9
    "  C_m0_T: {table: cm.csv}",                                                 // 10
    "dynamic:",                                                                  // 11
    "  C_lp: {constant: -0.1}",                                                  // 12
    "  C_m_q_plus_alpha_dot: {polynomial_rad: [0.3, 0, -25], argument: alpha}",  // 13
};
const std::vector<std::string> kTable = {
    "alpha_t_deg,value",  // 1
    "0,0",                // 2
    "5,-0.05",            // 3
    "10,-0.1",            // 4
    "20,-0.2",            // 5
};
const std::vector<std::string> kRange = {
    "# two shots in one file",                                                             // 1
    "shot,station,t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg,sigma_pos_m,sigma_theta_deg",  // 2
    "A,1,0.00,0,0,-10,0,1,0,,",                                                            // 3
    "A,2,0.01,1,0,-10,,2,0.5,,",                                                           // 4
    "A,3,0.02,2,0,-10,1,3,1,0.002,",                                                       // 5
    "A,4,0.03,3,0,-10,1,2,1,,0.3",                                                         // 6
    "B,1,0.00,0,0,-20,0,-1,0,,",                                                           // 7
    "B,2,0.01,1,0,-20,0,-2,0,,",                                                           // 8
    "B,3,0.02,2,0,-20,0,-3,0,,",                                                           // 9
};

using aerofit::testing::Lines;

class FitCaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("aerofit_fit_case_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fit_ = Lines{kFit};
    aero_ = Lines{kAero};
    table_ = Lines{kTable};
    range_ = Lines{kRange};
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return Path(name);
  }
  void WriteAll() const {
    Write("fit.yaml", fit_.Text());
    Write("aero.yaml", aero_.Text());
    Write("cm.csv", table_.Text());
    Write("range.csv", range_.Text());
  }
  data::FitCase Read() const {
    WriteAll();
    return data::ReadFitCase(Path("fit.yaml"));
  }
  data::InputError ReadError() const {
    WriteAll();
    try {
      data::ReadFitCase(Path("fit.yaml"));
    } catch (const data::InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no InputError thrown";
    return data::InputError("", -1, "", "");
  }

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
  Lines fit_, aero_, table_, range_;
};

TEST_F(FitCaseTest, CompleteCaseReads) {
  const data::FitCase c = Read();
  EXPECT_EQ(c.path, Path("fit.yaml"));
  EXPECT_EQ(c.name, "fit-test");
  EXPECT_EQ(c.aero_database_path, Path("aero.yaml"));
  EXPECT_EQ(c.model.body.properties.mass_kg, 2.0);

  ASSERT_EQ(c.free.size(), 3u);
  const data::FreeCoefficientSpec& damping = c.free[0];
  EXPECT_EQ(damping.coefficient, "C_m_q_plus_alpha_dot");
  EXPECT_EQ(damping.line, 13);
  EXPECT_EQ(damping.terms, (std::vector<int>{0, 2}));
  EXPECT_EQ(damping.initial, (std::vector<double>{0.2, -20}));
  EXPECT_EQ(damping.lower, (std::vector<double>{-1, -100}));
  EXPECT_EQ(damping.upper, (std::vector<double>{1, 0}));
  // Table values, in the order given, starting from the database; no bounds.
  const data::FreeCoefficientSpec& moment = c.free[1];
  EXPECT_EQ(moment.terms, (std::vector<int>{2, 1}));
  EXPECT_EQ(moment.initial, (std::vector<double>{-0.1, -0.05}));
  EXPECT_EQ(moment.lower, (std::vector<double>{-kInf, -kInf}));
  EXPECT_EQ(moment.upper, (std::vector<double>{kInf, kInf}));
  // No terms: all of them (a constant has one).
  EXPECT_EQ(c.free[2].terms, (std::vector<int>{0}));
  EXPECT_EQ(c.free[2].initial, (std::vector<double>{-0.1}));

  // The model starts at the initial values; the yaw curve is the pitch curve in beta.
  EXPECT_EQ(c.model.aero.c_m_q_plus_alpha_dot.coefficients, (std::vector<double>{0.2, 0, -20}));
  EXPECT_TRUE(c.tie_yaw_to_pitch);
  const Curve<double>& yaw = c.model.aero.c_n_r_minus_beta_dot;
  EXPECT_EQ(yaw.form, Curve<double>::Form::kPolynomial);
  EXPECT_EQ(yaw.argument, CurveArgument::kBeta);
  EXPECT_EQ(yaw.coefficients, (std::vector<double>{0.2, 0, -20}));

  EXPECT_EQ(c.default_sigma[0], 0.001);
  EXPECT_EQ(c.default_sigma[1], 0.5 * kDeg);
  EXPECT_EQ(c.default_sigma[2], 0.2 * kDeg);
  EXPECT_EQ(c.default_sigma[3], 0.004);
  EXPECT_FALSE(c.sigmas_nominal);
  EXPECT_EQ(c.loss, "cauchy");
  EXPECT_EQ(c.loss_scale, 2.0);
  EXPECT_EQ(c.settings.simulation.integrator, dynamics::IntegratorKind::kDormandPrince);
  EXPECT_EQ(c.settings.simulation.relative_tolerance, 1e-9);
  EXPECT_EQ(c.settings.max_iterations, 20);
  EXPECT_EQ(c.settings.function_tolerance, 1e-10);
  EXPECT_EQ(c.settings.attitude_initial_guess_stations, 4);

  ASSERT_EQ(c.shots.size(), 2u);
  const data::FitShot& a = c.shots[0];
  const data::FitShot& b = c.shots[1];
  EXPECT_EQ(a.id, "A");
  EXPECT_EQ(a.line, 34);
  EXPECT_EQ(b.id, "B");
  ASSERT_EQ(a.data.stations.size(), 4u);
  ASSERT_EQ(b.data.stations.size(), 3u);
  EXPECT_EQ(a.data.file, Path("range.csv"));
  EXPECT_EQ(b.data.stations[0].line, 7);
  EXPECT_EQ(b.data.stations[2].value[data::kRangeTheta], -3 * kDeg);

  // Sigmas: defaults, row overrides, 0 where nothing was measured.
  const data::RangeStation& a1 = a.data.stations[0];
  EXPECT_EQ(a1.sigma, (std::array<double, 6>{0.001, 0.001, 0.001, 0.5 * kDeg, 0.2 * kDeg, 0.004}));
  EXPECT_EQ(a.data.stations[1].sigma[data::kRangePhi], 0.0);  // roll not read
  EXPECT_EQ(a.data.stations[2].sigma[data::kRangeY], 0.002);
  EXPECT_EQ(a.data.stations[2].sigma[data::kRangeTheta], 0.2 * kDeg);
  EXPECT_EQ(a.data.stations[3].sigma[data::kRangeTheta], 0.3 * kDeg);
  EXPECT_EQ(a.data.stations[3].sigma[data::kRangeX], 0.001);

  // Shot A flies the case's model; shot B its own conditions.
  EXPECT_EQ(a.model.atmosphere.density_kg_m3, 1.2);
  EXPECT_EQ(a.model.body.properties.mass_kg, 2.0);
  EXPECT_EQ(a.model.r_cm_m.x(), 0.1);
  EXPECT_EQ(a.model.aero.c_m_q_plus_alpha_dot.coefficients,
            c.model.aero.c_m_q_plus_alpha_dot.coefficients);
  EXPECT_EQ(b.model.atmosphere.model, dynamics::Atmosphere::Model::kConstant);
  EXPECT_EQ(b.model.atmosphere.density_kg_m3, 1.1);
  EXPECT_EQ(b.model.atmosphere.speed_of_sound_m_s, 330.0);
  EXPECT_EQ(b.model.body.properties.mass_kg, 2.1);
  EXPECT_EQ(b.model.body.properties.iyy_kg_m2, 0.021);
  EXPECT_EQ(b.model.body.properties.izz_kg_m2, 0.02);  // not overridden
  EXPECT_EQ(b.model.body.inertia(1, 1), 0.021);        // the rigid body is rebuilt
  EXPECT_EQ(b.model.r_cm_m.x(), 0.11);
  EXPECT_EQ(b.model.aero.c_lp.coefficients, (std::vector<double>{-0.1}));
}

TEST_F(FitCaseTest, DefaultsWhenBlocksAreLeftOut) {
  // Lines 1-20 (through free), 22-26 (sigmas), 33-37 (shots without conditions).
  std::vector<std::string> lines(kFit.begin(), kFit.begin() + 20);
  lines.insert(lines.end(), kFit.begin() + 21, kFit.begin() + 26);
  lines.insert(lines.end(), kFit.begin() + 32, kFit.begin() + 37);
  fit_.lines = lines;
  const data::FitCase c = Read();
  EXPECT_FALSE(c.tie_yaw_to_pitch);
  EXPECT_TRUE(c.model.aero.c_n_r_minus_beta_dot.IsZero());
  EXPECT_TRUE(c.sigmas_nominal);
  EXPECT_EQ(c.loss, "none");
  EXPECT_EQ(c.settings.simulation.integrator, dynamics::IntegratorKind::kDop853);
  EXPECT_EQ(c.settings.max_iterations, 50);
  EXPECT_EQ(c.settings.attitude_initial_guess_stations, 3);
  ASSERT_EQ(c.shots.size(), 2u);
  EXPECT_EQ(c.shots[1].model.atmosphere.density_kg_m3, 1.2);
}

TEST_F(FitCaseTest, RobustLossScaleDefaultsToThreeSigma) {
  fit_.Set(28, "loss: {type: huber}");
  EXPECT_EQ(Read().loss_scale, 3.0);
}

// A curve the database lacks is freed as a polynomial with form/argument/degree.
TEST_F(FitCaseTest, MissingCurveFreedAsPolynomial) {
  fit_.Insert(21, "  - coefficient: C_l0_T")
      .Insert(22, "    form: polynomial")
      .Insert(23, "    argument: alpha_t")
      .Insert(24, "    degree: 2")
      .Insert(25, "    terms: [0, 2]")
      .Insert(26, "    initial: [0, 0.01]");
  const data::FitCase c = Read();
  ASSERT_EQ(c.free.size(), 4u);
  EXPECT_EQ(c.free[3].terms, (std::vector<int>{0, 2}));
  const Curve<double>& roll = c.model.aero.c_l0_t;
  EXPECT_EQ(roll.form, Curve<double>::Form::kPolynomial);
  EXPECT_EQ(roll.argument, CurveArgument::kAlphaTotal);
  EXPECT_EQ(roll.coefficients, (std::vector<double>{0, 0, 0.01}));
  EXPECT_EQ(c.shots[1].model.aero.c_l0_t.coefficients, roll.coefficients);
}

// A file without a shot column holds one shot, the one that names it.
TEST_F(FitCaseTest, OneShotPerFileWithoutShotColumn) {
  Write("a.csv",
        "station,t_s,x_m,y_m,z_m,theta_deg,psi_deg\n"
        "1,0,0,0,-10,1,0\n2,0.01,1,0,-10,2,0\n3,0.02,2,0,-10,3,0\n");
  fit_.Set(35, "    data: a.csv");
  range_.Erase(6).Erase(5).Erase(4).Erase(3);  // range.csv holds shot B only
  const data::FitCase c = Read();
  EXPECT_EQ(c.shots[0].data.shot, "A");
  EXPECT_EQ(c.shots[0].data.stations.size(), 3u);
  EXPECT_EQ(c.shots[0].data.file, Path("a.csv"));
}

// --- bad input ---

TEST_F(FitCaseTest, UnknownShotIdInCsv) {
  range_.Insert(10, "C,1,0.00,0,0,-20,0,-1,0,,");
  Expect(ReadError(), "range.csv", 10, "shot (column 1)", "unknown shot id 'C'");
}

TEST_F(FitCaseTest, ShotWithNoRows) {
  fit_.Insert(38, "  - id: C").Insert(39, "    data: range.csv");
  Expect(ReadError(), "fit.yaml", 38, "shots[2].id", "no rows of shot C");
}

TEST_F(FitCaseTest, TooFewStations) {
  range_.Erase(9);
  Expect(ReadError(), "range.csv", 8, "station (column 2)",
         "shot B has 2 stations and 12 measured values");
}

TEST_F(FitCaseTest, TooFewMeasuredValues) {
  range_.Set(7, "B,1,0.00,0,,,,-1,,,").Set(8, "B,2,0.01,1,,,,-2,,,");
  Expect(ReadError(), "range.csv", 9, "station (column 2)", "at least 3 stations and 13 measured");
}

TEST_F(FitCaseTest, FewerValuesThanParameters) {
  // 13 + 13 values for 24 state parameters and 5 free terms.
  range_.Set(5, "A,3,0.02,2,0,,,,,,").Erase(6).Set(8, "B,3,0.02,2,,,,,,,");
  Expect(ReadError(), "fit.yaml", 12, "free", "29 parameters");
}

TEST_F(FitCaseTest, UnknownCoefficient) {
  fit_.Set(20, "  - coefficient: C_mqq");
  Expect(ReadError(), "fit.yaml", 20, "free[2].coefficient", "'C_mqq' is not a coefficient");
}

TEST_F(FitCaseTest, CoefficientOfTheOtherStaticModel) {
  fit_.Set(20, "  - coefficient: C_m");
  Expect(ReadError(), "fit.yaml", 20, "free[2].coefficient", "belongs to static_model body_axes");
}

TEST_F(FitCaseTest, CoefficientFreedTwice) {
  fit_.Set(20, "  - coefficient: C_m0_T");
  Expect(ReadError(), "fit.yaml", 20, "free[2].coefficient", "already free (line 18)");
}

TEST_F(FitCaseTest, TermOutOfRange) {
  fit_.Set(19, "    terms: [2, 4]");
  Expect(ReadError(), "fit.yaml", 19, "free[1].terms[1]", "table of 4 nodes");
}

TEST_F(FitCaseTest, TermOfAConstantCurve) {
  fit_.Insert(21, "    terms: [1]");
  Expect(ReadError(), "fit.yaml", 21, "free[2].terms[0]", "form: polynomial");
}

TEST_F(FitCaseTest, TermNotAWholeNumber) {
  fit_.Set(14, "    terms: [0, 1.5]");
  Expect(ReadError(), "fit.yaml", 14, "free[0].terms[1]", "whole number");
}

TEST_F(FitCaseTest, TermGivenTwice) {
  fit_.Set(19, "    terms: [1, 1]");
  Expect(ReadError(), "fit.yaml", 19, "free[1].terms[1]", "given twice");
}

TEST_F(FitCaseTest, WrongNumberOfInitialValues) {
  fit_.Set(15, "    initial: [0.2]");
  Expect(ReadError(), "fit.yaml", 15, "free[0].initial", "1 values for 2 terms");
}

TEST_F(FitCaseTest, LowerAboveUpper) {
  fit_.Set(16, "    lower: [-1, 5]");
  Expect(ReadError(), "fit.yaml", 16, "free[0].lower[1]", "must be below upper 0");
}

TEST_F(FitCaseTest, InitialOutsideBounds) {
  fit_.Set(15, "    initial: [1.5, -20]");
  Expect(ReadError(), "fit.yaml", 15, "free[0].initial[0]", "outside the bounds [-1, 1]");
}

TEST_F(FitCaseTest, DatabaseValueOutsideBounds) {
  fit_.Insert(21, "    upper: [-0.5]");  // C_lp is -0.1
  Expect(ReadError(), "fit.yaml", 21, "free[2].upper[0]", "give initial");
}

TEST_F(FitCaseTest, TiedYawCoefficientFree) {
  fit_.Set(20, "  - coefficient: C_n_r_minus_beta_dot");
  Expect(ReadError(), "fit.yaml", 20, "free[2].coefficient", "tie_yaw_to_pitch");
}

TEST_F(FitCaseTest, TieWithADifferentYawCurve) {
  aero_.lines.push_back("  C_n_r_minus_beta_dot: {polynomial_rad: [0.3, 0, -20], argument: beta}");
  Expect(ReadError(), "fit.yaml", 21, "tie_yaw_to_pitch", "different from C_m_q_plus_alpha_dot");
}

TEST_F(FitCaseTest, TieWithTheSameYawCurveReads) {
  aero_.lines.push_back("  C_n_r_minus_beta_dot: {polynomial_rad: [0.3, 0, -25], argument: beta}");
  EXPECT_NO_THROW(Read());
}

TEST_F(FitCaseTest, FormOnACurveThatIsNotConstant) {
  fit_.Insert(19, "    form: polynomial");
  Expect(ReadError(), "fit.yaml", 19, "free[1].form", "not a constant");
}

TEST_F(FitCaseTest, ArgumentWithoutForm) {
  fit_.Insert(21, "    argument: alpha");
  Expect(ReadError(), "fit.yaml", 21, "free[2].argument", "only with form: polynomial");
}

TEST_F(FitCaseTest, UnknownLoss) {
  fit_.Set(28, "loss: {type: tukey}");
  Expect(ReadError(), "fit.yaml", 28, "loss.type", "not one of: none, huber, cauchy");
}

TEST_F(FitCaseTest, ScaleWithoutRobustLoss) {
  fit_.Set(28, "loss: {type: none, scale: 2}");
  Expect(ReadError(), "fit.yaml", 28, "loss.scale", "no scale");
}

TEST_F(FitCaseTest, SigmaWithoutUnit) {
  fit_.Set(24, "  phi: 0.5");
  Expect(ReadError(), "fit.yaml", 24, "sigmas.phi", "a unit is required, use phi_deg or phi_rad");
}

TEST_F(FitCaseTest, PositionSigmaWithoutUnit) {
  fit_.Set(23, "  position: 0.001");
  Expect(ReadError(), "fit.yaml", 23, "sigmas.position", "use position_m");
}

TEST_F(FitCaseTest, SigmaNotPositive) {
  fit_.Set(26, "  psi_rad: 0");
  Expect(ReadError(), "fit.yaml", 26, "sigmas.psi_rad", "must be positive");
}

TEST_F(FitCaseTest, DefaultSigmaNeeded) {
  fit_.Erase(24);  // phi is measured, and no row gives sigma_phi_deg
  Expect(ReadError(), "fit.yaml", 22, "sigmas.phi_deg", "range.csv line 3 (shot A) measures phi");
}

TEST_F(FitCaseTest, DuplicateShotId) {
  fit_.Set(36, "  - id: A");
  Expect(ReadError(), "fit.yaml", 36, "shots[1].id", "repeated (first at line 34)");
}

TEST_F(FitCaseTest, FileWithoutShotColumnSharedByTwoShots) {
  Write("a.csv", "station,t_s,x_m,y_m,z_m,theta_deg,psi_deg\n1,0,0,0,-10,1,0\n");
  fit_.Set(35, "    data: a.csv").Set(37, "    data: a.csv");
  Expect(ReadError(), "fit.yaml", 37, "shots[1].data", "no shot column");
}

TEST_F(FitCaseTest, AtmosphereConditionNeedsBoth) {
  fit_.Erase(40);
  Expect(ReadError(), "fit.yaml", 38, "shots[1].conditions.speed_of_sound_m_s", "together");
}

TEST_F(FitCaseTest, ConditionsMassNotPositive) {
  fit_.Set(41, "      mass_kg: 0");
  Expect(ReadError(), "fit.yaml", 41, "shots[1].conditions.mass_kg", "must be positive");
}

TEST_F(FitCaseTest, ConditionsInertiaNotPositiveDefinite) {
  fit_.Set(42, "      ixy_kg_m2: 0.05");
  Expect(ReadError(), "fit.yaml", 42, "shots[1].conditions.ixy_kg_m2", "not positive definite");
}

TEST_F(FitCaseTest, UnknownCondition) {
  fit_.Set(41, "      temperature_k: 290");
  Expect(ReadError(), "fit.yaml", 41, "shots[1].conditions.temperature_k", "unknown key");
}

TEST_F(FitCaseTest, CentreOfMassOverrideNeedsAnAxisymmetricDatabase) {
  aero_.Set(6, "static_model: body_axes").Erase(10).Erase(9).Erase(8).Erase(7);
  fit_.Set(18, "  - coefficient: C_mq").Set(19, "    terms: [0]");
  Expect(ReadError(), "fit.yaml", 43, "shots[1].conditions.centre_of_mass_m", "body_axes");
}

TEST_F(FitCaseTest, CentreOfMassDiffersFromTheDatabase) {
  fit_.Set(7, "  centre_of_mass_m: {xi_m: 0.2, eta_m: 0, zeta_m: 0}");
  Expect(ReadError(), "fit.yaml", 7, "vehicle.centre_of_mass_m", "cannot be moved");
}

TEST_F(FitCaseTest, IdasIsNotAFitIntegrator) {
  fit_.Set(30, "  integrator: idas");
  Expect(ReadError(), "fit.yaml", 30, "settings.integrator", "dop853");
}

TEST_F(FitCaseTest, TrustRegionIsLevenbergMarquardtUnlessTheCaseSaysDogleg) {
  EXPECT_EQ(Read().settings.trust_region, "");  // the job's default
  fit_.Insert(31, "  trust_region: dogleg");
  EXPECT_EQ(Read().settings.trust_region, "dogleg");
}

TEST_F(FitCaseTest, UnknownTrustRegionNamesTheChoices) {
  fit_.Insert(31, "  trust_region: newton");
  Expect(ReadError(), "fit.yaml", 31, "settings.trust_region", "levenberg_marquardt or dogleg");
}

TEST_F(FitCaseTest, IntegrationFrameIsAutoUnlessTheCaseSaysWhich) {
  EXPECT_EQ(Read().settings.integration_frame, dynamics::IntegrationFrame::kAuto);
  fit_.Insert(31, "  integration_frame: non_rolling");
  EXPECT_EQ(Read().settings.integration_frame, dynamics::IntegrationFrame::kNonRolling);
  fit_.Set(31, "  integration_frame: body");
  EXPECT_EQ(Read().settings.integration_frame, dynamics::IntegrationFrame::kBody);
}

TEST_F(FitCaseTest, UnknownIntegrationFrameNamesTheChoices) {
  fit_.Insert(31, "  integration_frame: rolling");
  Expect(ReadError(), "fit.yaml", 31, "settings.integration_frame", "auto, body or non_rolling");
}

TEST_F(FitCaseTest, UnknownTopLevelKey) {
  fit_.Insert(12, "initial_state: {}");
  Expect(ReadError(), "fit.yaml", 12, "initial_state", "unknown key");
}

TEST_F(FitCaseTest, NoShots) {
  fit_.lines.resize(32);
  Expect(ReadError(), "fit.yaml", 1, "shots", "missing");
}

TEST_F(FitCaseTest, BadCsvCellIsReportedInTheCsv) {
  range_.Set(8, "B,2,0.01,1,0,-20,0,-2,x,,");
  Expect(ReadError(), "range.csv", 8, "psi_deg (column 9)", "'x' is not a number");
}

// --- dispersions (docs/fit-case.md, "dispersions"; read for aerofit disperse) ------

// Appended to kFit: its lines are 44 to 58.
const std::vector<std::string> kDispersions = {
    "dispersions:",                             // 44
    "  aero: none",                             // 45
    "  initial_state:",                         // 46
    "    position_m: 0.01",                     // 47
    "    velocity_m_s: [0.5, 0.2, 0]",          // 48
    "    rates_deg_s: 5",                       // 49
    "    attitude_rad: [0.001, 0.002, 0.003]",  // 50
    "  density_relative: 0.02",                 // 51
    "  mass_relative: 0.002",                   // 52
    "  inertia_relative: 0.01",                 // 53
    "  centre_of_mass_m: [0.0001, 0, 0]",       // 54
    "  wind:",                                  // 55
    "    north_m_s: 2",                         // 56
    "    east_m_s: 1.5",                        // 57
    "    down_m_s: 0.5",                        // 58
};

class FitCaseDispersionsTest : public FitCaseTest {
 protected:
  void SetUp() override {
    FitCaseTest::SetUp();
    fit_.lines.insert(fit_.lines.end(), kDispersions.begin(), kDispersions.end());
  }
};

using Axes = std::array<double, 3>;

TEST_F(FitCaseDispersionsTest, FullBlockReadsInSi) {
  const data::Dispersions d = Read().dispersions;
  EXPECT_TRUE(d.given);
  EXPECT_EQ(d.line, 44);
  EXPECT_FALSE(d.aero_from_fit);
  EXPECT_EQ(d.position_m, (Axes{0.01, 0.01, 0.01}));  // one number: every axis
  EXPECT_EQ(d.velocity_body_m_s, (Axes{0.5, 0.2, 0}));
  EXPECT_EQ(d.rates_rad_s, (Axes{5 * kDeg, 5 * kDeg, 5 * kDeg}));  // degrees converted
  EXPECT_EQ(d.attitude_rad, (Axes{0.001, 0.002, 0.003}));
  EXPECT_EQ(d.density_relative, 0.02);
  EXPECT_EQ(d.mass_relative, 0.002);
  EXPECT_EQ(d.inertia_relative, 0.01);
  EXPECT_EQ(d.centre_of_mass_m, (Axes{0.0001, 0, 0}));
  EXPECT_EQ(d.wind_ned_m_s, (Axes{2, 1.5, 0.5}));
  EXPECT_TRUE(d.Any());
}

TEST_F(FitCaseDispersionsTest, ListAndScalarFormsInEitherUnit) {
  fit_.Set(47, "    position_m: [0.01, 0.02, 0.03]")
      .Set(48, "    velocity_m_s: 0.5")
      .Set(49, "    rates_rad_s: [0.1, 0, 0.2]")
      .Set(50, "    attitude_deg: [0.2, 0, 0.4]")
      .Set(54, "  centre_of_mass_m: 0.0001");
  const data::Dispersions d = Read().dispersions;
  EXPECT_EQ(d.position_m, (Axes{0.01, 0.02, 0.03}));
  EXPECT_EQ(d.velocity_body_m_s, (Axes{0.5, 0.5, 0.5}));
  EXPECT_EQ(d.rates_rad_s, (Axes{0.1, 0, 0.2}));
  EXPECT_EQ(d.attitude_rad, (Axes{0.2 * kDeg, 0, 0.4 * kDeg}));
  EXPECT_EQ(d.centre_of_mass_m, (Axes{0.0001, 0.0001, 0.0001}));
  fit_.Set(50, "    attitude_deg: 0.2");
  EXPECT_EQ(Read().dispersions.attitude_rad, (Axes{0.2 * kDeg, 0.2 * kDeg, 0.2 * kDeg}));
}

TEST_F(FitCaseDispersionsTest, AbsentBlockIsTheDefault) {
  fit_.lines.resize(43);
  const data::Dispersions d = Read().dispersions;
  EXPECT_FALSE(d.given);
  EXPECT_EQ(d.line, 0);
  EXPECT_TRUE(d.aero_from_fit);
  EXPECT_EQ(d.position_m, (Axes{}));
  EXPECT_EQ(d.rates_rad_s, (Axes{}));
  EXPECT_EQ(d.density_relative, 0.0);
  EXPECT_EQ(d.wind_ned_m_s, (Axes{}));
  EXPECT_TRUE(d.Any());  // aero_from_fit
}

TEST_F(FitCaseDispersionsTest, EmptyBlockDispersesOnlyTheFittedAero) {
  fit_.lines.resize(44);  // "dispersions:" with nothing after it
  data::Dispersions d = Read().dispersions;
  EXPECT_TRUE(d.given);
  EXPECT_EQ(d.line, 44);
  EXPECT_TRUE(d.aero_from_fit);
  EXPECT_EQ(d.position_m, (Axes{}));
  EXPECT_EQ(d.attitude_rad, (Axes{}));
  EXPECT_EQ(d.mass_relative, 0.0);
  EXPECT_EQ(d.centre_of_mass_m, (Axes{}));
  EXPECT_TRUE(d.Any());
  fit_.lines.push_back("  aero: none");
  d = Read().dispersions;
  EXPECT_FALSE(d.aero_from_fit);
  EXPECT_FALSE(d.Any());
  fit_.lines.push_back("  mass_relative: 0.001");
  EXPECT_TRUE(Read().dispersions.Any());
}

TEST_F(FitCaseDispersionsTest, NegativeSigma) {
  fit_.Set(47, "    position_m: -0.01");
  Expect(ReadError(), "fit.yaml", 47, "dispersions.initial_state.position_m",
         "must be a positive 1-sigma");
}

TEST_F(FitCaseDispersionsTest, ZeroScalarSigma) {
  fit_.Set(51, "  density_relative: 0");
  Expect(ReadError(), "fit.yaml", 51, "dispersions.density_relative", "must be a positive 1-sigma");
  fit_.Set(51, "  density_relative: 0.02").Set(57, "    east_m_s: 0");
  Expect(ReadError(), "fit.yaml", 57, "dispersions.wind.east_m_s", "must be a positive 1-sigma");
}

TEST_F(FitCaseDispersionsTest, RelativeSigmaAboveAFifthIsAPercentageWrittenAsOne) {
  fit_.Set(52, "  mass_relative: 2");
  Expect(ReadError(), "fit.yaml", 52, "dispersions.mass_relative", "0.02 for 2 %");
}

TEST_F(FitCaseDispersionsTest, NanSigma) {
  fit_.Set(52, "  mass_relative: .nan");
  Expect(ReadError(), "fit.yaml", 52, "dispersions.mass_relative", "finite");
  fit_.Set(52, "  mass_relative: 0.002").Set(48, "    velocity_m_s: [0.5, .nan, 0]");
  Expect(ReadError(), "fit.yaml", 48, "dispersions.initial_state.velocity_m_s[1]", "finite");
}

TEST_F(FitCaseDispersionsTest, ListOfTwo) {
  fit_.Set(48, "    velocity_m_s: [0.5, 0.2]");
  Expect(ReadError(), "fit.yaml", 48, "dispersions.initial_state.velocity_m_s",
         "a list of 3 [u, v, w], got 2 numbers");
}

TEST_F(FitCaseDispersionsTest, NegativeListComponent) {
  fit_.Set(50, "    attitude_rad: [0.001, -0.002, 0.003]");
  Expect(ReadError(), "fit.yaml", 50, "dispersions.initial_state.attitude_rad[1]",
         "must not be negative");
}

TEST_F(FitCaseDispersionsTest, AllZeroList) {
  fit_.Set(54, "  centre_of_mass_m: [0, 0, 0]");
  Expect(ReadError(), "fit.yaml", 54, "dispersions.centre_of_mass_m", "every component is 0");
}

TEST_F(FitCaseDispersionsTest, NeitherNumberNorList) {
  fit_.Set(47, "    position_m: {x_m: 0.01}");
  Expect(ReadError(), "fit.yaml", 47, "dispersions.initial_state.position_m",
         "expected a positive 1-sigma for every axis or a list of 3 [x, y, z]");
}

TEST_F(FitCaseDispersionsTest, UnknownKeys) {
  fit_.Set(47, "    position: 0.01");
  Expect(ReadError(), "fit.yaml", 47, "dispersions.initial_state.position", "use position_m");
  fit_.Set(47, "    position_m: 0.01").Set(49, "    rates: 5");
  Expect(ReadError(), "fit.yaml", 49, "dispersions.initial_state.rates",
         "use rates_deg_s or rates_rad_s");
  fit_.Set(49, "    rates_deg_s: 5").Set(53, "  temperature_relative: 0.01");
  Expect(ReadError(), "fit.yaml", 53, "dispersions.temperature_relative", "unknown key");
  fit_.Set(53, "  inertia_relative: 0.01").Set(56, "    north: 2");
  Expect(ReadError(), "fit.yaml", 56, "dispersions.wind.north", "use north_m_s");
}

TEST_F(FitCaseDispersionsTest, BothDegreesAndRadians) {
  fit_.Insert(50, "    rates_rad_s: 0.1");  // beside rates_deg_s (49); attitude_rad is now 51
  Expect(ReadError(), "fit.yaml", 50, "dispersions.initial_state.rates_rad_s",
         "give rates_deg_s or rates_rad_s, not both");
  fit_.Erase(50).Insert(51, "    attitude_deg: 0.2");
  Expect(ReadError(), "fit.yaml", 50, "dispersions.initial_state.attitude_rad",
         "give attitude_deg or attitude_rad, not both");
}

TEST_F(FitCaseDispersionsTest, UnknownAero) {
  fit_.Set(45, "  aero: maybe");
  Expect(ReadError(), "fit.yaml", 45, "dispersions.aero", "'maybe' is not one of: fitted, none");
}

TEST_F(FitCaseDispersionsTest, BlockThatIsNotAMapping) {
  fit_.lines.resize(43);
  fit_.lines.push_back("dispersions: 0.01");
  Expect(ReadError(), "fit.yaml", 44, "dispersions", "expected a mapping");
}

// The block of docs/fit-case.md ("dispersions") reads, as it is documented.
TEST_F(FitCaseDispersionsTest, DocumentedBlockReads) {
  std::ifstream in(std::string(AEROFIT_SOURCE_DIR) + "/docs/fit-case.md");
  ASSERT_TRUE(in);
  std::vector<std::string> block;
  std::string line;
  bool in_block = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      if (in_block && !block.empty()) break;
      in_block = !in_block;
    } else if (in_block && (!block.empty() || line == "dispersions:")) {
      block.push_back(line);
    }
  }
  ASSERT_FALSE(block.empty()) << "no dispersions block in docs/fit-case.md";
  fit_.lines.resize(43);
  fit_.lines.insert(fit_.lines.end(), block.begin(), block.end());
  const data::Dispersions d = Read().dispersions;
  EXPECT_TRUE(d.aero_from_fit);
  EXPECT_EQ(d.position_m, (Axes{0.01, 0.01, 0.01}));
  EXPECT_EQ(d.velocity_body_m_s, (Axes{0.5, 0.5, 0.5}));
  EXPECT_EQ(d.rates_rad_s, (Axes{5 * kDeg, 5 * kDeg, 5 * kDeg}));
  EXPECT_EQ(d.attitude_rad, (Axes{0.2 * kDeg, 0.2 * kDeg, 0.2 * kDeg}));
  EXPECT_EQ(d.density_relative, 0.02);
  EXPECT_EQ(d.mass_relative, 0.002);
  EXPECT_EQ(d.inertia_relative, 0.01);
  EXPECT_EQ(d.centre_of_mass_m, (Axes{0.0001, 0.0001, 0.0001}));
  EXPECT_EQ(d.wind_ned_m_s, (Axes{2, 2, 0.5}));
}

// The example of docs/fit-case.md, with its database (docs/aero-database.md) and
// data (docs/range-data.md), reads.
TEST_F(FitCaseTest, DocumentedExampleReads) {
  for (const char* doc : {"/docs/aero-database.md", "/docs/range-data.md", "/docs/fit-case.md"}) {
    std::ifstream in(std::string(AEROFIT_SOURCE_DIR) + doc);
    ASSERT_TRUE(in) << doc;
    std::string line, name, body;
    bool in_block = false;
    while (std::getline(in, line)) {
      if (line.rfind("```", 0) == 0) {
        if (in_block && !name.empty()) Write(name, body);
        in_block = !in_block;
        name.clear();
        body.clear();
      } else if (in_block) {
        if (body.empty() && line.rfind("# file: ", 0) == 0) name = line.substr(8);
        body += line + "\n";
      }
    }
  }
  const data::FitCase c = data::ReadFitCase(Path("capsule_fit.yaml"));
  EXPECT_EQ(c.name, "capsule-range-fit");
  ASSERT_EQ(c.free.size(), 5u);
  EXPECT_EQ(c.model.aero.c_m_q_plus_alpha_dot.coefficients, (std::vector<double>{0.21, 0, -17.5}));
  EXPECT_EQ(c.model.aero.c_n_r_minus_beta_dot.argument, CurveArgument::kBeta);
  EXPECT_EQ(c.model.aero.c_n_r_minus_beta_dot.coefficients,
            c.model.aero.c_m_q_plus_alpha_dot.coefficients);
  EXPECT_EQ(c.free[1].initial, (std::vector<double>{-0.0349, -0.0696}));
  EXPECT_EQ(c.loss, "huber");
  ASSERT_EQ(c.shots.size(), 2u);
  EXPECT_EQ(c.shots[0].data.stations.size(), 6u);
  EXPECT_EQ(c.shots[1].model.atmosphere.density_kg_m3, 0.48);
  EXPECT_EQ(c.shots[1].model.body.properties.mass_kg, 0.0925);
  EXPECT_EQ(c.shots[1].data.stations[4].sigma[data::kRangeTheta], 0.5 * kDeg);
  EXPECT_EQ(c.shots[1].data.stations[3].sigma[data::kRangeTheta], 0.1 * kDeg);
}

// --- spin (docs/fit-case.md, "spin") ---

TEST_F(FitCaseTest, SpinFromTheTwistForEveryShot) {
  fit_.Insert(44, "spin: {twist_calibres_per_turn: 29.4, direction: right}");
  const data::FitCase c = Read();
  ASSERT_EQ(c.shots.size(), 2u);
  for (const auto& s : c.shots) {
    EXPECT_EQ(s.spin.source, data::SpinSpec::Source::kTwist);
    EXPECT_DOUBLE_EQ(s.spin.twist_m_per_turn, 29.4 * 0.1);  // calibres of the database's D
    EXPECT_EQ(s.spin.sigma_fraction, 0.0);                  // held
  }
}

TEST_F(FitCaseTest, AShotsOwnSpinWithAPrior) {
  fit_.Insert(44, "spin: {twist_m_per_turn: 3.0, sigma_percent: 2}");
  fit_.Insert(36, "    spin: {p0_rad_s: 500, sigma_p0_rad_s: 5}");
  const data::FitCase c = Read();
  EXPECT_EQ(c.shots[0].spin.source, data::SpinSpec::Source::kP0);
  EXPECT_DOUBLE_EQ(c.shots[0].spin.p0_rad_s, 500.0);
  EXPECT_DOUBLE_EQ(c.shots[0].spin.sigma_fraction, 0.01);
  EXPECT_EQ(c.shots[1].spin.source, data::SpinSpec::Source::kTwist);
  EXPECT_DOUBLE_EQ(c.shots[1].spin.sigma_fraction, 0.02);
}

TEST_F(FitCaseTest, TwistOfZero) {
  fit_.Insert(44, "spin: {twist_calibres_per_turn: 0}");
  Expect(ReadError(), "fit.yaml", 44, "spin.twist_calibres_per_turn", "must not be zero");
}

TEST_F(FitCaseTest, TwistOfTheWrongSignForTheSpinDirection) {
  fit_.Insert(44, "spin: {twist_m_per_turn: -0.38, direction: right}");
  Expect(ReadError(), "fit.yaml", 44, "spin.twist_m_per_turn", "wrong sign");
}

TEST_F(FitCaseTest, AShotsP0AgainstTheCasesDirection) {
  fit_.Insert(44, "spin:").Insert(45, "  direction: left");
  fit_.Insert(36, "    spin: {p0_rad_s: 500}");
  Expect(ReadError(), "fit.yaml", 36, "shots[0].spin.p0_rad_s", "wrong sign");
}

TEST_F(FitCaseTest, SpinPriorSigmaNotPositive) {
  fit_.Insert(44, "spin: {p0_rad_s: 500, sigma_p0_rad_s: 0}");
  Expect(ReadError(), "fit.yaml", 44, "spin.sigma_p0_rad_s", "must be positive");
}

TEST_F(FitCaseTest, TwistAndP0Together) {
  fit_.Insert(44, "spin: {twist_m_per_turn: 0.38, p0_rad_s: 500}");
  Expect(ReadError(), "fit.yaml", 44, "spin.p0_rad_s", "give one of");
}

}  // namespace data_fit_case_test
}  // namespace aerofit

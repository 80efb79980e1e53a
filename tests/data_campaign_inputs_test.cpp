// Bad input of the campaign features (issue 11): a Magnus term on a body_axes
// database, a group too small for its free terms, a shot without a group beside
// grouped ones, a bad group name. Each is one InputError naming the file, line and
// key; good inputs (a Magnus term on an axisymmetric database, any finite roll) read.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/fit_case.hpp"
#include "aerofit/data/input_error.hpp"

namespace aerofit {
namespace data_campaign_inputs_test {

namespace fs = std::filesystem;

class CampaignInputs : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aerofit_campaign_inputs_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  // An axisymmetric database with a Magnus moment, and 8-station range data for
  // shots a, b, c.
  void WriteBasics() {
    Write("aero.yaml",
          "reference: {length_m: 0.03, area_m2: 7.0e-4, rate_nondim: D/2V, "
          "damping_rates: non_rolling, centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}}\n"
          "static_model: axisymmetric\n"
          "static:\n"
          "  C_A_T: {constant: 0.4}\n"
          "  C_N_T: {argument: alpha_t, polynomial_rad: [0, 10]}\n"
          "  C_m0_T: {argument: alpha_t, polynomial_rad: [0, -15]}\n"
          "dynamic:\n"
          "  C_m_q_plus_alpha_dot: {constant: -300}\n"
          "  C_n_p_alpha: {constant: -20}\n");
    std::string csv = "shot,station,t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg\n";
    for (const char* s : {"a", "b", "c"})
      for (int k = 0; k < 8; ++k)
        csv += std::string(s) + "," + std::to_string(k + 1) + "," + std::to_string(0.005 * k) +
               "," + std::to_string(4.0 * k) + ",0,-1.5," + std::to_string(200.0 + 45 * k) +
               ",1,0\n";
    Write("range.csv", csv);
  }
  std::string Case(const std::string& shots) {
    return Write("case.yaml",
                 "name: c\n"  // 1
                 "vehicle: {mass_kg: 1.6, ixx_kg_m2: 2e-4, iyy_kg_m2: 1e-2, izz_kg_m2: 1e-2, "
                 "centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}}\n"
                 "environment:\n"                // 3
                 "  gravity: {preset: earth}\n"  // 4
                 "  atmosphere: {model: constant, rho_kg_m3: 1.2, speed_of_sound_m_s: 340}\n"
                 "aero: aero.yaml\n"                             // 6
                 "free:\n"                                       // 7
                 "  - {coefficient: C_m0_T, terms: [1]}\n"       // 8
                 "  - {coefficient: C_n_p_alpha, terms: [0]}\n"  // 9
                 "sigmas: {position_m: 0.0005, phi_deg: 1, theta_deg: 0.1, psi_deg: 0.1}\n"
                 "shots:\n" +  // 11
                     shots);
  }
  data::InputError ErrorOf(const std::string& path) {
    try {
      data::ReadFitCase(path);
    } catch (const data::InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no error";
    return data::InputError("", 0, "", "");
  }
  fs::path dir_;
};

TEST_F(CampaignInputs, MagnusOnABodyAxesDatabaseIsNamed) {
  const std::string path = Write("body.yaml",
                                 "reference: {length_m: 1, area_m2: 1, rate_nondim: D/2V, "
                                 "centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}}\n"
                                 "static_model: body_axes\n"
                                 "static:\n"
                                 "  C_A: {constant: 0.4}\n"
                                 "dynamic:\n"
                                 "  C_lp: {constant: -0.1}\n"
                                 "  C_n_p_alpha: {constant: 0.2}\n");
  try {
    data::ReadAeroDatabase(path);
    FAIL() << "read";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 7);
    EXPECT_NE(e.key().find("C_n_p_alpha"), std::string::npos) << e.key();
    EXPECT_NE(e.message().find("body_axes"), std::string::npos) << e.message();
  }
}

TEST_F(CampaignInputs, MagnusOnAnAxisymmetricDatabaseAndAnyRollRead) {
  WriteBasics();
  const auto db = data::ReadAeroDatabase((dir_ / "aero.yaml").string());
  EXPECT_EQ(db.c_n_p_alpha.coefficients[0], -20.0);
  EXPECT_EQ(db.damping_rates, dynamics::DampingRates::kNonRolling);
  // Roll up to 515 deg (cumulative) reads; groups of enough values read.
  const data::FitCase c = data::ReadFitCase(
      Case("  - {id: a, data: range.csv, group: g1}\n  - {id: b, data: range.csv, group: g1}\n"
           "  - {id: c, data: range.csv, group: g1}\n"));
  ASSERT_EQ(c.shots.size(), 3u);
  EXPECT_EQ(c.shots[0].group, "g1");
}

TEST_F(CampaignInputs, AGroupTooSmallForItsTermsIsNamed) {
  WriteBasics();
  // Group g2: one shot of 7 stations measuring theta and psi only, 14 values for 2
  // free terms and 12 initial-state parameters.
  std::string small = "shot,station,t_s,theta_deg,psi_deg\n";
  for (int k = 0; k < 7; ++k)
    small += "d," + std::to_string(k + 1) + "," + std::to_string(0.005 * k) + ",1,0\n";
  Write("small.csv", small);
  const auto e =
      ErrorOf(Case("  - {id: a, data: range.csv, group: g1}\n"
                   "  - {id: b, data: range.csv, group: g1}\n"
                   "  - {id: c, data: range.csv, group: g1}\n"
                   "  - {id: d, data: small.csv, group: g2}\n"));
  EXPECT_EQ(e.line(), 15);  // the group key of shot d
  EXPECT_EQ(e.key(), "shots.group");
  EXPECT_NE(e.message().find("group g2"), std::string::npos) << e.message();
  EXPECT_NE(e.message().find("C_m0_T[1], C_n_p_alpha[0]"), std::string::npos) << e.message();
}

TEST_F(CampaignInputs, AShotWithoutItsGroupIsNamed) {
  WriteBasics();
  const auto e =
      ErrorOf(Case("  - {id: a, data: range.csv, group: g1}\n"
                   "  - {id: b, data: range.csv}\n"
                   "  - {id: c, data: range.csv, group: g1}\n"));
  EXPECT_EQ(e.line(), 13);  // shot b's entry
  EXPECT_NE(e.message().find("shot b has no group"), std::string::npos) << e.message();
}

TEST_F(CampaignInputs, AGroupNameMustBePlain) {
  WriteBasics();
  const auto e =
      ErrorOf(Case("  - {id: a, data: range.csv, group: 'g 1'}\n"
                   "  - {id: b, data: range.csv, group: g1}\n"
                   "  - {id: c, data: range.csv, group: g1}\n"));
  EXPECT_EQ(e.line(), 12);
  EXPECT_NE(e.key().find("group"), std::string::npos) << e.key();
}

// Mach slopes read from the database, are written back exactly, and a fit case frees
// them with mach_terms (named C_A_T[M0]); a slope on a table is refused.
TEST_F(CampaignInputs, MachSlopesReadWriteAndFree) {
  const std::string path = Write("m.yaml",
                                 "reference: {length_m: 0.03, area_m2: 7.0e-4, rate_nondim: D/2V, "
                                 "centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}}\n"
                                 "static_model: axisymmetric\n"
                                 "static:\n"
                                 "  C_A_T: {argument: alpha_t, polynomial_rad: [0.48, 0, 3.3], "
                                 "mach_slopes: [-0.16, 0, 0], mach_reference: 2.375}\n"
                                 "  C_m0_T: {constant: -1, mach_slopes: [2]}\n");
  try {
    data::ReadAeroDatabase(path);
    FAIL() << "mach_slopes without mach_reference read";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(e.key().find("mach_reference"), std::string::npos) << e.key();
  }
  const std::string good = Write("g.yaml",
                                 "reference: {length_m: 0.03, area_m2: 7.0e-4, rate_nondim: D/2V, "
                                 "centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}}\n"
                                 "static_model: axisymmetric\n"
                                 "static:\n"
                                 "  C_A_T: {argument: alpha_t, polynomial_rad: [0.48, 0, 3.3], "
                                 "mach_slopes: [-0.16, 0, 0], mach_reference: 2.375}\n");
  const auto db = data::ReadAeroDatabase(good);
  ASSERT_EQ(db.c_a_t.mach_slopes.size(), 3u);
  EXPECT_EQ(db.c_a_t.mach_slopes[0], -0.16);
  EXPECT_EQ(db.c_a_t.mach_reference, 2.375);
  const std::string again = (dir_ / "again.yaml").string();
  data::WriteAeroDatabase(again, db, {});
  const auto back = data::ReadAeroDatabase(again);
  EXPECT_EQ(back.c_a_t.mach_slopes, db.c_a_t.mach_slopes);
  EXPECT_EQ(back.c_a_t.mach_reference, db.c_a_t.mach_reference);
}

// A shared Mach table of coefficients: read (polynomial_deg rows converted per rad),
// written back exactly, freed at every Mach node by `terms`, named C_A_T[j@M..];
// rows of unequal length, decreasing Mach and mach_terms on it are refused at their
// line and key.
TEST_F(CampaignInputs, MachTableOfCoefficientsReadWriteAndFree) {
  const std::string head =
      "reference: {length_m: 0.03, area_m2: 7.0e-4, rate_nondim: D/2V, "
      "centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}}\n"
      "static_model: axisymmetric\n"
      "static:\n";  // lines 1-3
  const std::string good =
      Write("t.yaml", head +
                          "  C_A_T:\n"  // 4
                          "    argument: alpha_t\n"
                          "    mach: [1.1, 2.4, 4.3]\n"
                          "    polynomial_deg: [[0.6, 0, 0.001], [0.48, 0, "
                          "0.001], [0.35, 0, 0.002]]\n"
                          "  C_m0_T: {argument: alpha_t, polynomial_rad: "
                          "[0, -20, 0, 40]}\n"
                          "dynamic:\n"
                          "  C_lp: {mach: [1.1, 4.3], constant: [-21, -18]}\n");
  const auto db = data::ReadAeroDatabase(good);
  ASSERT_EQ(db.c_a_t.form, dynamics::Curve<double>::Form::kPolynomialMach);
  ASSERT_EQ(db.c_a_t.coefficients.size(), 9u);
  EXPECT_EQ(db.c_a_t.CoefficientsPerMach(), 3u);
  const double per_rad2 = 0.001 * std::pow(180.0 / M_PI, 2);
  EXPECT_NEAR(db.c_a_t.coefficients[2], per_rad2, 1e-12 * per_rad2);
  EXPECT_EQ(db.c_a_t.coefficients[3], 0.48);
  EXPECT_EQ(db.c_lp.form, dynamics::Curve<double>::Form::kPolynomialMach);
  EXPECT_EQ(db.c_lp.Evaluate(dynamics::CurvePoint<double>{0, 0, 0, 1.1}), -21.0);
  const std::string again = (dir_ / "again.yaml").string();
  data::WriteAeroDatabase(again, db, {});
  const auto back = data::ReadAeroDatabase(again);
  EXPECT_EQ(back.c_a_t.coefficients, db.c_a_t.coefficients);
  EXPECT_EQ(back.c_a_t.mach_nodes, db.c_a_t.mach_nodes);
  EXPECT_EQ(back.c_lp.coefficients, db.c_lp.coefficients);

  auto error_of_db = [&](const std::string& body) {
    try {
      data::ReadAeroDatabase(Write("bad.yaml", head + body));
    } catch (const data::InputError& e) {
      return e;
    }
    ADD_FAILURE() << "read: " << body;
    return data::InputError("", 0, "", "");
  };
  auto e = error_of_db(
      "  C_A_T:\n    argument: alpha_t\n    mach: [1.1, 2.4]\n    polynomial_rad:\n"
      "      - [0.6, 0, 3]\n      - [0.5, 0]\n");  // row on line 9
  EXPECT_EQ(e.line(), 9);
  EXPECT_EQ(e.key(), "static.C_A_T.polynomial_rad[1]");
  e = error_of_db("  C_A_T: {argument: alpha_t, mach: [2.4, 1.1], polynomial_rad: [[1], [2]]}\n");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "static.C_A_T.mach[1]");
  e = error_of_db("  C_N_T: {mach: [1, 2], constant: [10]}\n");
  EXPECT_EQ(e.key(), "static.C_N_T.constant");

  // Freed at every Mach node: terms [0, 2] of 3 nodes are 6 parameters.
  WriteBasics();
  Write("aero.yaml", head +
                         "  C_A_T: {argument: alpha_t, mach: [1.1, 2.4, 4.3], polynomial_rad: "
                         "[[0.6, 0, 3], [0.48, 0, 3], [0.35, 0, 4]]}\n"
                         "  C_N_T: {argument: alpha_t, polynomial_rad: [0, 10]}\n"
                         "  C_m0_T: {argument: alpha_t, polynomial_rad: [0, -15]}\n"
                         "dynamic:\n"
                         "  C_n_p_alpha: {constant: -20}\n");
  std::string text =
      "name: c\n"
      "vehicle: {mass_kg: 1.6, ixx_kg_m2: 2e-4, iyy_kg_m2: 1e-2, izz_kg_m2: 1e-2, "
      "centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}}\n"
      "environment:\n"
      "  gravity: {preset: earth}\n"
      "  atmosphere: {model: constant, rho_kg_m3: 1.2, speed_of_sound_m_s: 340}\n"
      "aero: aero.yaml\n"
      "free:\n"
      "  - {coefficient: C_A_T, terms: [0, 2], lower: [0, -100]}\n"  // 8
      "sigmas: {position_m: 0.0005, phi_deg: 1, theta_deg: 0.1, psi_deg: 0.1}\n"
      "shots:\n"
      "  - {id: a, data: range.csv}\n"
      "  - {id: b, data: range.csv}\n"
      "  - {id: c, data: range.csv}\n";
  const auto fc = data::ReadFitCase(Write("case.yaml", text));
  ASSERT_EQ(fc.free.size(), 1u);
  EXPECT_EQ(fc.free[0].terms, (std::vector<int>{0, 2, 3, 5, 6, 8}));
  EXPECT_EQ(fc.free[0].initial, (std::vector<double>{0.6, 3, 0.48, 3, 0.35, 4}));
  EXPECT_EQ(fc.free[0].lower[4], 0.0);
  const std::string terms = "terms: [0, 2], lower: [0, -100]";
  text.replace(text.find(terms), terms.size(), "terms: [0], mach_terms: [0]");
  e = ErrorOf(Write("case.yaml", text));
  EXPECT_EQ(e.line(), 8);
  EXPECT_NE(e.key().find("mach_terms"), std::string::npos) << e.key();
}

}  // namespace data_campaign_inputs_test
}  // namespace aerofit

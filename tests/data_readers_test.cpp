// The data/ readers on good input: the aero database round trip, tables through the
// reader (checked against what C1 Hermite interpolation must reproduce exactly), the
// CSV reader, and case files converted to SI and radians.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/case_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/trajectory_writer.hpp"
#include "data/csv_table.hpp"
#include "data/text_file.hpp"
#include "dynamics/wind_angles.hpp"

namespace aerofit {
namespace data_readers_test {

namespace fs = std::filesystem;
using dynamics::AeroDatabase;
using dynamics::Curve;
using dynamics::CurveArgument;
using dynamics::CurvePoint;

constexpr double kDeg = data::kRadPerDeg;

// A fresh directory per test, removed afterwards.
class DataReaders : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("aerofit_data_readers_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

void ExpectSameCurve(const Curve<double>& a, const Curve<double>& b, const char* what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(static_cast<int>(a.form), static_cast<int>(b.form));
  EXPECT_EQ(static_cast<int>(a.argument), static_cast<int>(b.argument));
  if (a.form == Curve<double>::Form::kConstant || a.form == Curve<double>::Form::kPolynomial) {
    EXPECT_EQ(a.coefficients, b.coefficients);
  }
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.mach_nodes, b.mach_nodes);
  EXPECT_EQ(a.values, b.values);
}

void ExpectSameDatabase(const AeroDatabase<double>& a, const AeroDatabase<double>& b) {
  EXPECT_EQ(a.reference_length_m, b.reference_length_m);
  EXPECT_EQ(a.reference_area_m2, b.reference_area_m2);
  EXPECT_EQ(a.roll_length_m, b.roll_length_m);
  EXPECT_EQ(a.pitch_length_m, b.pitch_length_m);
  EXPECT_EQ(a.yaw_length_m, b.yaw_length_m);
  EXPECT_EQ(a.rate_nondim, b.rate_nondim);
  EXPECT_EQ(a.static_model, b.static_model);
  ExpectSameCurve(a.c_a, b.c_a, "C_A");
  ExpectSameCurve(a.c_y, b.c_y, "C_Y");
  ExpectSameCurve(a.c_n_force, b.c_n_force, "C_N");
  ExpectSameCurve(a.c_l, b.c_l, "C_l");
  ExpectSameCurve(a.c_m, b.c_m, "C_m");
  ExpectSameCurve(a.c_n, b.c_n, "C_n");
  ExpectSameCurve(a.c_a_t, b.c_a_t, "C_A_T");
  ExpectSameCurve(a.c_n_t, b.c_n_t, "C_N_T");
  ExpectSameCurve(a.c_l0_t, b.c_l0_t, "C_l0_T");
  ExpectSameCurve(a.c_m0_t, b.c_m0_t, "C_m0_T");
  ExpectSameCurve(a.c_lp, b.c_lp, "C_lp");
  ExpectSameCurve(a.c_m_q_plus_alpha_dot, b.c_m_q_plus_alpha_dot, "C_m_q_plus_alpha_dot");
  ExpectSameCurve(a.c_n_r_minus_beta_dot, b.c_n_r_minus_beta_dot, "C_n_r_minus_beta_dot");
  ExpectSameCurve(a.c_mq, b.c_mq, "C_mq");
  ExpectSameCurve(a.c_nr, b.c_nr, "C_nr");
}

// Numbers chosen to need all 17 digits (1/3, pi/7) or an exponent (1e-300).
AeroDatabase<double> AxisymmetricDatabase() {
  AeroDatabase<double> db;
  db.static_model = dynamics::StaticModel::kAxisymmetric;
  db.reference_length_m = 0.025;
  db.reference_area_m2 = M_PI * 0.025 * 0.025 / 4.0;
  db.roll_length_m = 1.0 / 3.0;
  db.pitch_length_m = 0.025;
  db.yaw_length_m = 0.1 + 0.2;
  db.rate_nondim = dynamics::RateNondim::kLengthOverSpeed;
  db.c_a_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {1.5, 0.0, -0.35, 1e-300});
  db.c_n_t = Curve<double>::Table(CurveArgument::kAlphaTotal, {0.0, M_PI / 7, 0.5, 1.0},
                                  {0.0, 0.1 / 3.0, 0.07, -2e-17});
  db.c_l0_t =
      Curve<double>::Table(CurveArgument::kMach, {0.0, 0.8, 1.2, 3.0}, {0.01, 0.02, -0.03, 0.0});
  Curve<double> grid;
  grid.form = Curve<double>::Form::kTableMach;
  grid.argument = CurveArgument::kAlphaTotal;
  grid.mach_nodes = {0.5, 1.5, 2.5};
  grid.nodes = {0.0, 0.1, 0.3};
  grid.values = {0.0, -0.04, -0.11, 0.0, -0.05, -0.13, 0.0, -0.045, -1.0 / 9.0};
  db.c_m0_t = grid;
  db.c_lp = Curve<double>::Constant(-0.01);
  db.c_m_q_plus_alpha_dot = Curve<double>::Polynomial(CurveArgument::kAlpha, {0.3, 0.0, -25.0});
  db.c_n_r_minus_beta_dot = Curve<double>::Polynomial(CurveArgument::kBeta, {0.3, 0.0, -25.0});
  db.c_mq = Curve<double>::Polynomial(CurveArgument::kMach, {-0.5, 0.25});
  db.c_nr = Curve<double>::Table(CurveArgument::kBeta, {-0.2, 0.0, 0.2}, {-0.6, -0.5, -0.6});
  return db;
}

TEST_F(DataReaders, AeroDatabaseRoundTripIsExact) {
  const AeroDatabase<double> db = AxisymmetricDatabase();
  data::AeroDatabaseMetadata meta;
  meta.name = "capsule \"70 deg\"";
  meta.description = "a line: with a colon\nand a second line";
  meta.source = "test";
  meta.centre_of_mass_m = {0.1 / 3.0, -1e-5, 0.25e-3};
  const std::string path = Path("fitted.aero.yaml");
  data::WriteAeroDatabase(path, db, meta);
  EXPECT_TRUE(fs::exists(Path("fitted.aero.C_N_T.csv")));
  EXPECT_TRUE(fs::exists(Path("fitted.aero.C_m0_T.csv")));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();

  const data::AeroDatabaseFile back = data::ReadAeroDatabaseFile(path);
  ExpectSameDatabase(db, back.database);
  EXPECT_EQ(back.metadata.name, meta.name);
  EXPECT_EQ(back.metadata.description, meta.description);
  EXPECT_EQ(back.metadata.source, meta.source);
  EXPECT_EQ(back.metadata.centre_of_mass_m, meta.centre_of_mass_m);

  // Writing what was read gives the same files again.
  const std::string again = Path("again.aero.yaml");
  data::WriteAeroDatabase(again, back.database, back.metadata);
  ExpectSameDatabase(db, data::ReadAeroDatabase(again));
}

// The texts the writer would write, held in memory (the Python module's
// aerofit.AeroDatabase passed as an argument): the same bytes as the files, tables
// before the YAML, and read back through InMemoryFile to the same database.
TEST_F(DataReaders, AeroDatabaseTextsAreTheFilesAndReadBackFromMemory) {
  const AeroDatabase<double> db = AxisymmetricDatabase();
  data::AeroDatabaseMetadata meta;
  meta.name = "in memory";
  const std::string path = Path("disk.aero.yaml");
  data::WriteAeroDatabase(path, db, meta);
  const std::vector<data::FileText> texts = data::AeroDatabaseTexts(path, db, meta);
  ASSERT_GE(texts.size(), 2u);
  EXPECT_EQ(texts.back().path, path);
  for (const data::FileText& f : texts) EXPECT_EQ(f.text, data::ReadTextFile(f.path)) << f.path;

  const std::string name = data::InMemoryFile::UniquePath("aero database");
  std::vector<std::unique_ptr<data::InMemoryFile>> memory;
  for (const data::FileText& f : data::AeroDatabaseTexts(name, db, meta))
    memory.push_back(std::make_unique<data::InMemoryFile>(f.path, f.text));
  const data::AeroDatabaseFile back = data::ReadAeroDatabaseFile(name);
  ExpectSameDatabase(db, back.database);
  EXPECT_EQ(back.metadata.name, meta.name);
}

TEST_F(DataReaders, BodyAxesDatabaseRoundTrip) {
  AeroDatabase<double> db;
  db.static_model = dynamics::StaticModel::kBodyAxes;
  db.reference_length_m = 0.1016;
  db.reference_area_m2 = 0.0206449135;
  db.roll_length_m = db.yaw_length_m = 0.1016;
  db.pitch_length_m = 0.2032;
  db.c_a = Curve<double>::Table(CurveArgument::kMach, {0.0, 0.5, 0.9, 1.1}, {0.1, 0.1, 0.2, 0.3});
  db.c_y = Curve<double>::Polynomial(CurveArgument::kBeta, {0.0, -0.8});
  db.c_n_force = Curve<double>::Polynomial(CurveArgument::kAlpha, {0.0, 2.0, 0.0, -1.0});
  db.c_m = Curve<double>::Polynomial(CurveArgument::kAlpha, {0.0, -0.3});
  db.c_lp = db.c_mq = db.c_nr = Curve<double>::Constant(-1.0);
  data::WriteAeroDatabase(Path("brick.yaml"), db, {});
  ExpectSameDatabase(db, data::ReadAeroDatabase(Path("brick.yaml")));
}

// The curve registry (aerofit/dynamics/aero_curves.hpp) against the keys of
// docs/aero-database.md, member by member: each curve, given its own constant, is
// written under its own key and read back into its own member.
TEST_F(DataReaders, EveryCurveIsWrittenUnderItsKey) {
  using Member = Curve<double> AeroDatabase<double>::*;
  using D = AeroDatabase<double>;
  const std::vector<std::pair<std::string, Member>> dynamic = {
      {"C_lp", &D::c_lp},
      {"C_m_q_plus_alpha_dot", &D::c_m_q_plus_alpha_dot},
      {"C_n_r_minus_beta_dot", &D::c_n_r_minus_beta_dot},
      {"C_mq", &D::c_mq},
      {"C_nr", &D::c_nr}};
  const std::vector<std::pair<std::string, Member>> body_axes = {
      {"C_A", &D::c_a}, {"C_Y", &D::c_y}, {"C_N", &D::c_n_force},
      {"C_l", &D::c_l}, {"C_m", &D::c_m}, {"C_n", &D::c_n}};
  const std::vector<std::pair<std::string, Member>> axisymmetric = {
      {"C_A_T", &D::c_a_t},
      {"C_N_T", &D::c_n_t},
      {"C_l0_T", &D::c_l0_t},
      {"C_m0_T", &D::c_m0_t},
      {"C_Y_p_alpha", &D::c_y_p_alpha},
      {"C_n_p_alpha", &D::c_n_p_alpha}};
  for (const bool axi : {false, true}) {
    D db;
    db.static_model = axi ? dynamics::StaticModel::kAxisymmetric : dynamics::StaticModel::kBodyAxes;
    std::vector<std::pair<std::string, Member>> all = axi ? axisymmetric : body_axes;
    all.insert(all.end(), dynamic.begin(), dynamic.end());
    for (std::size_t k = 0; k < all.size(); ++k)
      db.*(all[k].second) = Curve<double>::Constant(static_cast<double>(k + 1));
    const std::string path = Path(axi ? "axi.aero.yaml" : "body.aero.yaml");
    data::WriteAeroDatabase(path, db, {});
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const D back = data::ReadAeroDatabase(path);
    for (std::size_t k = 0; k < all.size(); ++k) {
      EXPECT_NE(text.find("  " + all[k].first + ": {constant: " + std::to_string(k + 1) + "}"),
                std::string::npos)
          << all[k].first << " in\n"
          << text;
      EXPECT_EQ((back.*(all[k].second)).coefficients,
                std::vector<double>{static_cast<double>(k + 1)})
          << all[k].first;
    }
    // cast keeps every curve in its place.
    const D copy = db.cast<double>();
    for (const auto& [key, member] : all)
      EXPECT_EQ((copy.*member).coefficients, (db.*member).coefficients) << key;
  }
}

// The three-point slopes make the C1 Hermite table exact for any quadratic, so a
// table of q(x) read from degrees must give q at points between the nodes.
TEST_F(DataReaders, DegreeTableReproducesQuadraticBetweenNodes) {
  auto q = [](double x_rad) { return 0.2 - 1.5 * x_rad + 3.0 * x_rad * x_rad; };
  std::string csv = "# C_m0_T of alpha_t\nalpha_t_deg, value\n";
  for (double deg : {0.0, 4.0, 10.0, 25.0, 40.0})
    csv += data::FormatExact(deg) + ", " + data::FormatExact(q(deg * kDeg)) + "\r\n";
  Write("cm.csv", csv);
  Write("db.yaml",
        "reference: {length_m: 1, area_m2: 1, rate_nondim: D/2V,"
        " centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}}\n"
        "static_model: axisymmetric\n"
        "static:\n  C_m0_T: {table: cm.csv}\n");
  const AeroDatabase<double> db = data::ReadAeroDatabase(Path("db.yaml"));
  ASSERT_EQ(db.c_m0_t.form, Curve<double>::Form::kTable);
  EXPECT_EQ(db.c_m0_t.argument, CurveArgument::kAlphaTotal);
  ASSERT_EQ(db.c_m0_t.nodes.size(), 5u);
  EXPECT_EQ(db.c_m0_t.nodes[2], 10.0 * kDeg);  // converted once, at the boundary
  for (double deg : {0.5, 3.0, 7.7, 17.0, 33.3}) {
    const double x = deg * kDeg;
    const CurvePoint<double> p{0.0, 0.0, x, 0.0};
    EXPECT_NEAR(db.c_m0_t.Evaluate(p), q(x), 1e-14) << deg;
  }
  // Outside the nodes the end value is held.
  EXPECT_DOUBLE_EQ(db.c_m0_t.Evaluate(CurvePoint<double>{0, 0, 50.0 * kDeg, 0}), q(40.0 * kDeg));
}

// A (Mach, angle) table in long form, rows shuffled: the tensor-product Hermite is
// exact for f = a + b M^2 + c alpha^2 + d M alpha.
TEST_F(DataReaders, MachAngleGridInAnyRowOrder) {
  auto f = [](double m, double a) { return 0.1 + 0.3 * m * m - 2.0 * a * a + 0.7 * m * a; };
  const double machs[] = {0.5, 1.0, 2.0, 3.5};
  const double angles_rad[] = {0.0, 0.1, 0.25};
  std::string csv = "mach,alpha_rad,value\n";
  for (int a = 2; a >= 0; --a)
    for (int m = 3; m >= 0; --m)
      csv += data::FormatExact(machs[m]) + "," + data::FormatExact(angles_rad[a]) + "," +
             data::FormatExact(f(machs[m], angles_rad[a])) + "\n";
  Write("cn.csv", csv);
  Write("db.yaml",
        "reference: {length_m: 1, area_m2: 1, rate_nondim: D/V,"
        " centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}}\n"
        "static_model: body_axes\n"
        "static:\n  C_N: {table: cn.csv}\n");
  const AeroDatabase<double> db = data::ReadAeroDatabase(Path("db.yaml"));
  const Curve<double>& c = db.c_n_force;
  ASSERT_EQ(c.form, Curve<double>::Form::kTableMach);
  EXPECT_EQ(c.argument, CurveArgument::kAlpha);
  EXPECT_EQ(c.mach_nodes, std::vector<double>(std::begin(machs), std::end(machs)));
  EXPECT_EQ(c.nodes, std::vector<double>(std::begin(angles_rad), std::end(angles_rad)));
  for (double m : {0.7, 1.3, 2.9})
    for (double a : {0.03, 0.2})
      EXPECT_NEAR(c.Evaluate(CurvePoint<double>{a, 0.0, 0.0, m}), f(m, a), 1e-13) << m << " " << a;
}

TEST_F(DataReaders, PolynomialInDegreesIsConvertedToRadians) {
  Write("db.yaml",
        "reference: {length_m: 1, area_m2: 1, rate_nondim: D/2V,"
        " centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}}\n"
        "static_model: axisymmetric\n"
        "static:\n"
        "  C_N_T: {polynomial_deg: [0.5, 0.04, -0.001], argument: alpha_t}\n"
        "  C_A_T: {polynomial_mach: [1.0, 0.2], argument: mach}\n");
  const AeroDatabase<double> db = data::ReadAeroDatabase(Path("db.yaml"));
  const double deg = 12.0;
  EXPECT_NEAR(db.c_n_t.Evaluate(CurvePoint<double>{0, 0, deg * kDeg, 0}),
              0.5 + 0.04 * deg - 0.001 * deg * deg, 1e-14);
  EXPECT_DOUBLE_EQ(db.c_a_t.Evaluate(CurvePoint<double>{0, 0, 0, 2.0}), 1.4);
  // Missing curves are zero; optional lengths default to length_m.
  EXPECT_TRUE(db.c_lp.IsZero());
  EXPECT_EQ(db.pitch_length_m, 1.0);
}

// Rate forms as printed (issue 24, item 3): a McCoy table is per p D/V, a DREV one per
// p D/(2V), and a term may say its own where its source mixes them. The roll damping
// moment, C_lp p D / (k V), must be the same whichever way the same physics is typed:
// C_lp / k equal for a D/2V database with -0.02, a D/V one with -0.01, and a D/V one
// whose C_lp says `rate_nondim: D/2V` with -0.02 (held as -0.01, its Mach slope too).
TEST_F(DataReaders, ARateTermMayGiveItsOwnRateForm) {
  auto db_text = [](const char* form, const char* c_lp) {
    return std::string("reference: {length_m: 1, area_m2: 1, rate_nondim: ") + form +
           ", centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}}\n"
           "static_model: axisymmetric\n"
           "static:\n  C_A_T: {constant: 0.3}\n"
           "dynamic:\n  C_lp: " +
           c_lp + "\n";
  };
  Write("drev.yaml", db_text("D/2V", "{constant: -0.02}"));
  Write("mccoy.yaml", db_text("D/V", "{constant: -0.01}"));
  Write("mixed.yaml", db_text("D/V",
                              "{constant: -0.02, mach_slopes: [0.004], mach_reference: 2, "
                              "rate_nondim: D/2V}"));
  const AeroDatabase<double> drev = data::ReadAeroDatabase(Path("drev.yaml"));
  const AeroDatabase<double> mccoy = data::ReadAeroDatabase(Path("mccoy.yaml"));
  const AeroDatabase<double> mixed = data::ReadAeroDatabase(Path("mixed.yaml"));
  const CurvePoint<double> at{0, 0, 0, 2.5};
  const double per_unit = drev.c_lp.Evaluate(at) / drev.RateDivisor();
  EXPECT_DOUBLE_EQ(mccoy.c_lp.Evaluate(at) / mccoy.RateDivisor(), per_unit);
  EXPECT_DOUBLE_EQ(mixed.c_lp.coefficients[0], -0.01);
  EXPECT_DOUBLE_EQ(mixed.c_lp.mach_slopes[0], 0.002);
  // A static term has no rate form.
  Write("bad.yaml",
        "reference: {length_m: 1, area_m2: 1, rate_nondim: D/V, centre_of_mass_m: "
        "{xi_m: 0, eta_m: 0, zeta_m: 0}}\nstatic_model: axisymmetric\nstatic:\n"
        "  C_A_T: {constant: 0.3, rate_nondim: D/V}\n");
  try {
    data::ReadAeroDatabase(Path("bad.yaml"));
    ADD_FAILURE() << "a static term's rate form was read";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.key(), "static.C_A_T.rate_nondim");
    EXPECT_EQ(e.line(), 4);
  }
  // A rate form not known.
  Write("bad2.yaml", db_text("D/V", "{constant: -0.02, rate_nondim: D/3V}"));
  try {
    data::ReadAeroDatabase(Path("bad2.yaml"));
    ADD_FAILURE() << "an unknown rate form was read";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.key(), "dynamic.C_lp.rate_nondim");
  }
}

TEST_F(DataReaders, CsvTableKeepsLinesAndSkipsComments) {
  Write("t.csv", "\xEF\xBB\xBF# a comment\n\nt_s , x_m\n0, 1.5\n# another\n+1e-3,-2\n\n");
  const data::CsvTable t = data::ReadCsvTable(Path("t.csv"));
  EXPECT_EQ(t.header_line, 3);
  EXPECT_EQ(t.columns, (std::vector<std::string>{"t_s", "x_m"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].line, 4);
  EXPECT_EQ(t.rows[1].line, 6);
  EXPECT_EQ(t.rows[1].cells, (std::vector<double>{1e-3, -2.0}));
  EXPECT_EQ(t.Find("x_m"), 1);
  EXPECT_EQ(t.ColumnKey(1), "x_m (column 2)");

  Write("gaps.csv", "t_s,phi_deg\n0,\n");
  data::CsvOptions allow;
  allow.allow_empty_cells = true;
  EXPECT_TRUE(std::isnan(data::ReadCsvTable(Path("gaps.csv"), allow).rows[0].cells[1]));
}

constexpr char kAero[] =
    "reference: {length_m: 0.2, area_m2: 0.03, rate_nondim: D/2V,\n"
    "            centre_of_mass_m: {xi_m: 0.01, eta_m: 0, zeta_m: -0.002}}\n"
    "static_model: axisymmetric\n"
    "static: {C_A_T: {constant: 0.9}}\n"
    "dynamic: {C_m_q_plus_alpha_dot: {constant: -5}}\n";

std::string CaseText(const std::string& initial_velocity, const std::string& output) {
  return "name: test-case_1\n"
         "vehicle:\n"
         "  mass_kg: 5\n"
         "  ixx_kg_m2: 0.02\n  iyy_kg_m2: 0.05\n  izz_kg_m2: 0.06\n"
         "  ixz_kg_m2: 0.001\n"
         "  centre_of_mass_m: {xi_m: 0.01, eta_m: 0, zeta_m: -0.002}\n"
         "environment:\n"
         "  gravity: {preset: mars}\n"
         "  atmosphere: {model: exponential, rho0_kg_m3: 0.02, scale_height_m: 11100,"
         " speed_of_sound_m_s: 240}\n"
         "aero: aero.yaml\n"
         "initial_state:\n"
         "  t0_s: 1.5\n"
         "  position_m: {x_m: 10, y_m: -2, altitude_m: 3000}\n"
         "  speed_m_s: 200\n" +
         initial_velocity +
         "  psi_deg: 30\n  theta_rad: -0.2\n  phi_deg: 5\n"
         "  p_deg_s: 90\n  q_rad_s: 0.5\n  r_deg_s: -10\n"
         "output:\n" +
         output + "settings:\n  integrator: rk4\n  fixed_step_s: 1e-4\n";
}

TEST_F(DataReaders, CaseIsConvertedToSiAndRadians) {
  Write("aero.yaml", kAero);
  const std::string path =
      Write("case.yaml", CaseText("  alpha_deg: 4\n  beta_deg: -2\n",
                                  "  t_end_s: 3.5\n  dt_s: 0.1\n  stop_at_ground: false\n"));
  const data::CaseFile c = data::ReadCase(path);
  EXPECT_EQ(c.name, "test-case_1");
  EXPECT_EQ(c.model.body.properties.mass_kg, 5.0);
  EXPECT_EQ(c.model.body.properties.ixz_kg_m2, 0.001);
  EXPECT_EQ(c.model.body.inertia(0, 2), -0.001);  // eq (90): products enter with minus
  EXPECT_EQ(c.model.gravity.g_m_s2, dynamics::Gravity::Mars().g_m_s2);
  EXPECT_EQ(c.model.atmosphere.model, dynamics::Atmosphere::Model::kExponential);
  EXPECT_EQ(c.model.atmosphere.scale_height_m, 11100.0);
  EXPECT_EQ(c.model.r_cm_m, Eigen::Vector3d(0.01, 0, -0.002));
  EXPECT_EQ(c.model.aero.c_a_t.coefficients[0], 0.9);
  EXPECT_EQ(c.aero_database_path, Path("aero.yaml"));

  EXPECT_EQ(c.t0_s, 1.5);
  const auto& x = c.initial_state;
  EXPECT_EQ(x[0], 10.0);
  EXPECT_EQ(x[1], -2.0);
  EXPECT_EQ(x[2], -3000.0);  // z down
  const Eigen::Vector3d v = dynamics::VelocityFromAlphaBeta(200.0, 4 * kDeg, -2 * kDeg);
  EXPECT_NEAR((x.segment<3>(3) - v).norm(), 0.0, 1e-12);
  const auto angles = dynamics::ComputeWindAngles<double>(x.segment<3>(3));
  EXPECT_NEAR(angles.alpha_rad, 4 * kDeg, 1e-14);
  EXPECT_NEAR(angles.beta_rad, -2 * kDeg, 1e-14);
  EXPECT_NEAR(x[6], 0.5 * M_PI, 1e-15);
  EXPECT_EQ(x[7], 0.5);
  EXPECT_NEAR(x[8], -10 * kDeg, 1e-15);
  const auto e = dynamics::EulerFromBodyToPlanet<double>(dynamics::BodyToPlanet<double, 13>(x));
  EXPECT_NEAR(e.psi_rad, 30 * kDeg, 1e-14);
  EXPECT_NEAR(e.theta_rad, -0.2, 1e-14);
  EXPECT_NEAR(e.phi_rad, 5 * kDeg, 1e-14);

  ASSERT_EQ(c.plan.times_s.size(), 21u);  // 1.5, 1.6, ..., 3.5
  EXPECT_EQ(c.plan.times_s.front(), 1.5);
  EXPECT_EQ(c.plan.times_s.back(), 3.5);
  EXPECT_FALSE(c.plan.stop_at_ground);
  EXPECT_EQ(c.settings.integrator, dynamics::IntegratorKind::kRk4);
  EXPECT_EQ(c.settings.fixed_step_s, 1e-4);
  EXPECT_EQ(c.settings.relative_tolerance, dynamics::SimulationSettings{}.relative_tolerance);
}

TEST_F(DataReaders, TotalAngleOfAttackGivesTheSameVelocity) {
  Write("aero.yaml", kAero);
  double alpha_t = 0, phi_at = 0;
  dynamics::TotalFromAlphaBeta(4 * kDeg, -2 * kDeg, &alpha_t, &phi_at);
  const std::string total = "  alpha_t_rad: " + data::FormatExact(alpha_t) +
                            "\n  phi_alpha_t_rad: " + data::FormatExact(phi_at) + "\n";
  const std::string out = "  t_end_s: 3\n  times_s: [2, 2.5, 3]\n";
  const data::CaseFile a = data::ReadCase(Write("a.yaml", CaseText(total, out)));
  const data::CaseFile b =
      data::ReadCase(Write("b.yaml", CaseText("  alpha_deg: 4\n  beta_deg: -2\n", out)));
  EXPECT_LT((a.initial_state.segment<3>(3) - b.initial_state.segment<3>(3)).norm(), 1e-12);
  EXPECT_EQ(a.plan.times_s, (std::vector<double>{2, 2.5, 3}));
}

TEST_F(DataReaders, AtmosphereTableAndStations) {
  Write("aero.yaml", kAero);
  Write("air.csv", "h_m,rho_kg_m3,a_m_s\n0,1.225,340.3\n5000,0.736,320.5\n10000,0.4135,299.5\n");
  std::string text = CaseText("",
                              "  t_end_s: 10\n  stations_x_m: [20, 40.5]\n"
                              "  stop_after_last_station: true\n");
  const std::string exp_atm =
      "{model: exponential, rho0_kg_m3: 0.02, scale_height_m: 11100, speed_of_sound_m_s: 240}";
  text.replace(text.find(exp_atm), exp_atm.size(), "{model: table, file: air.csv}");
  const data::CaseFile c = data::ReadCase(Write("case.yaml", text));
  EXPECT_EQ(c.model.atmosphere.model, dynamics::Atmosphere::Model::kTable);
  EXPECT_NEAR(c.model.atmosphere.Evaluate(5000.0).density_kg_m3, 0.736, 1e-12);
  EXPECT_EQ(c.plan.stations_x_m, (std::vector<double>{20, 40.5}));
  EXPECT_TRUE(c.plan.times_s.empty());
  EXPECT_TRUE(c.plan.stop_after_last_station);
}

// The shipped NESC cases read, with the numbers of the check-case definition.
TEST(DataCases, NescBricks) {
  const data::CaseFile c2 = data::ReadCase(AEROFIT_SOURCE_DIR "/cases/nesc02/nesc02.yaml");
  const data::CaseFile c3 = data::ReadCase(AEROFIT_SOURCE_DIR "/cases/nesc03/nesc03.yaml");
  for (const data::CaseFile* c : {&c2, &c3}) {
    EXPECT_NEAR(c->model.body.properties.mass_kg, 0.155404754 * 14.5939029, 1e-8);
    EXPECT_NEAR(c->model.body.properties.iyy_kg_m2, 0.006211019 * 1.35581795, 1e-11);
    EXPECT_EQ(c->model.atmosphere.model, dynamics::Atmosphere::Model::kUs1976);
    EXPECT_EQ(c->initial_state[2], -9144.0);
    EXPECT_NEAR(c->initial_state[7], 20 * kDeg, 1e-15);
    EXPECT_EQ(c->initial_state.segment<3>(3).norm(), 0.0);
    EXPECT_EQ(c->plan.times_s.size(), 301u);
    EXPECT_FALSE(c->plan.stop_at_ground);
  }
  EXPECT_TRUE(c2.model.aero.c_lp.IsZero());
  EXPECT_EQ(c3.model.aero.c_mq.coefficients[0], -1.0);
  EXPECT_NEAR(c3.model.aero.reference_area_m2, 0.22222 * 0.3048 * 0.3048, 1e-10);
  EXPECT_NEAR(c3.model.aero.pitch_length_m, 2.0 / 3.0 * 0.3048, 1e-12);
  EXPECT_NEAR(c3.model.aero.yaw_length_m, 1.0 / 3.0 * 0.3048, 1e-12);
}

// The complete examples of docs/aero-database.md and docs/case-format.md are real
// files: every fenced block whose first line is "# file: NAME" is written out, and
// the case (with its database and tables) must read.
TEST_F(DataReaders, DocumentedExamplesRead) {
  for (const char* doc : {"/docs/aero-database.md", "/docs/case-format.md"}) {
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
  const data::CaseFile c = data::ReadCase(Path("capsule_range.yaml"));
  EXPECT_EQ(c.name, "capsule-range-shot-1");
  EXPECT_EQ(c.model.aero.c_a_t.form, Curve<double>::Form::kTableMach);
  EXPECT_EQ(c.model.aero.c_m0_t.nodes.back(), 30 * kDeg);
  EXPECT_EQ(c.plan.times_s.size(), 301u);
  EXPECT_NEAR(c.model.aero.c_a_t.Evaluate(CurvePoint<double>{0, 0, 10 * kDeg, 2.0}), 1.47, 1e-12);
}

TEST(DataTrajectory, HeaderIsTheDocumentedOne) {
  // The column table under "### `trajectory.csv`" in docs/case-format.md: each row
  // names one or more columns in backquotes, in file order.
  std::ifstream doc(std::string(AEROFIT_SOURCE_DIR) + "/docs/case-format.md");
  ASSERT_TRUE(doc) << "docs/case-format.md";
  std::vector<std::string> documented;
  bool in_section = false;
  for (std::string line; std::getline(doc, line);) {
    if (line.rfind("### ", 0) == 0) in_section = line == "### `trajectory.csv`";
    if (!in_section || line.rfind("| `", 0) != 0) continue;
    const std::string first_cell = line.substr(1, line.find('|', 1) - 1);
    for (std::size_t a = first_cell.find('`'); a != std::string::npos;
         a = first_cell.find('`', first_cell.find('`', a + 1) + 1)) {
      const std::size_t b = first_cell.find('`', a + 1);
      documented.push_back(first_cell.substr(a + 1, b - a - 1));
    }
  }
  EXPECT_EQ(data::TrajectoryColumns(), documented);
  EXPECT_EQ(data::TrajectoryColumns().back(), "event");
}

}  // namespace data_readers_test
}  // namespace aerofit

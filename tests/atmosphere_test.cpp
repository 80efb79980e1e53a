// Atmosphere models against independent truth: the printed tables of the U.S.
// Standard Atmosphere 1976 (NOAA-S/T 76-1562), the closed form of the exponential
// model, the analytic lapse-rate derivative of a layer, and finite differences.
#include "aerofit/dynamics/atmosphere.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>
#include <netcdf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "aerofit/data/case_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/reanalysis.hpp"
#include "aerofit/estimation/flight/static_source.hpp"
#include "estimation/flight/static_pressure.hpp"

namespace aerofit {
namespace atmosphere_test {

using dynamics::Atmosphere;

// One row of Table I of NOAA-S/T 76-1562 (geometric altitude Z), as printed:
// density to 5 significant figures (m.mmmm E x) and the speed of sound to 2
// decimals (m/s). `rho_unit` is one unit in the last printed digit of the density.
struct Us1976Row {
  double z_m;
  double rho_kg_m3;
  double rho_unit;
  double a_m_s;
};

// From 0 to 86 km geometric, every one of the seven layers, with points close to
// the layer bases (11, 20, 32, 47, 51, 71 km geometric lie just below the
// geopotential bases) and at 80-86 km, where the kinetic temperature T differs from
// the molecular-scale temperature T_M by M/M0 but density (rho = P M0 / (R* T_M),
// eq 42 of the standard) and speed of sound (C_s = sqrt(gamma R* T_M / M0), eq 50)
// still use T_M, so the model (which works in T_M throughout) must still match.
const Us1976Row kTable[] = {
    {0.0, 1.2250e+0, 1e-4, 340.29},      {1000.0, 1.1117e+0, 1e-4, 336.43},
    {5000.0, 7.3643e-1, 1e-5, 320.55},   {10000.0, 4.1351e-1, 1e-5, 299.53},
    {11000.0, 3.6480e-1, 1e-5, 295.15},  {15000.0, 1.9476e-1, 1e-5, 295.07},
    {20000.0, 8.8910e-2, 1e-6, 295.07},  {25000.0, 4.0084e-2, 1e-6, 298.39},
    {30000.0, 1.8410e-2, 1e-6, 301.71},  {32000.0, 1.3555e-2, 1e-6, 303.02},
    {40000.0, 3.9957e-3, 1e-7, 317.19},  {47000.0, 1.4965e-3, 1e-7, 329.21},
    {50000.0, 1.0269e-3, 1e-7, 329.80},  {51000.0, 9.0690e-4, 1e-8, 329.80},
    {60000.0, 3.0968e-4, 1e-8, 315.07},  {70000.0, 8.2829e-5, 1e-9, 297.06},
    {71000.0, 7.1965e-5, 1e-9, 295.20},  {80000.0, 1.8458e-5, 1e-9, 282.54},
    {86000.0, 6.9578e-6, 1e-10, 274.10},
};

// The printed values are rounded, so they are within half a unit of the last
// digit of the exact standard; we allow one full unit (a factor 2 of margin for the
// rounding of the published 5-figure table, which is at most 1e-4 relative).
TEST(Atmosphere, Us1976MatchesPublishedTable) {
  const Atmosphere atm = Atmosphere::Us1976();
  std::string error;
  ASSERT_TRUE(atm.IsValid(&error)) << error;
  for (const Us1976Row& row : kTable) {
    const auto s = atm.Evaluate(row.z_m);
    EXPECT_NEAR(s.density_kg_m3, row.rho_kg_m3, row.rho_unit) << "Z = " << row.z_m << " m";
    EXPECT_NEAR(s.speed_of_sound_m_s, row.a_m_s, 0.01) << "Z = " << row.z_m << " m";
  }
}

// The layer bases in geopotential height H (the standard's Table 4): base pressure
// (Pa, printed to 5 significant figures, 1.01325E+03 mb ... 3.7338E-03 mb) and
// molecular-scale temperature (K, exact by definition: T_M,b = T_M,b-1 + L_b dH).
// Geometric altitude Z = r0 H / (r0 - H), r0 = 6356766 m.
TEST(Atmosphere, Us1976LayerBasesMatchPublishedPressureAndTemperature) {
  struct Base {
    double h_geopotential_m, pressure_pa, temperature_K;
  };
  const Base kBases[] = {{0.0, 101325.0, 288.15},   {11000.0, 22632.0, 216.65},
                         {20000.0, 5474.9, 216.65}, {32000.0, 868.02, 228.65},
                         {47000.0, 110.91, 270.65}, {51000.0, 66.939, 270.65},
                         {71000.0, 3.9564, 214.65}, {84852.0, 0.37338, 186.946}};
  const Atmosphere atm = Atmosphere::Us1976();
  const double r0 = dynamics::us1976::kEarthRadius_m;
  for (const Base& b : kBases) {
    const double z = r0 * b.h_geopotential_m / (r0 - b.h_geopotential_m);
    double p = 0, t = 0;
    atm.Us1976State(z, &p, &t);
    // 5 printed figures: one unit in the 5th figure is <= 1e-4 relative.
    EXPECT_NEAR(p, b.pressure_pa, 1e-4 * b.pressure_pa) << "H = " << b.h_geopotential_m;
    // Base temperatures are exact sums of the defining lapse rates; the only error
    // is the round-off of Z -> H and back (~1e-9 m of H, times |L| <= 6.5e-3 K/m).
    EXPECT_NEAR(t, b.temperature_K, 1e-9) << "H = " << b.h_geopotential_m;
  }
}

// Value continuity across every layer base: the pressure and temperature of one
// layer must carry into the next (a wrong base pressure gives a jump).
TEST(Atmosphere, Us1976ContinuousAcrossLayerBases) {
  const Atmosphere atm = Atmosphere::Us1976();
  const double r0 = dynamics::us1976::kEarthRadius_m;
  for (int b = 1; b < dynamics::us1976::kLayers; ++b) {
    const double hb = dynamics::us1976::kBaseGeopotential_m[b];
    const double z = r0 * hb / (r0 - hb);
    const double dz = 1e-6;  // m; the density varies by ~dz / 6 km ~ 2e-10 relative
    const auto below = atm.Evaluate(z - dz);
    const auto above = atm.Evaluate(z + dz);
    EXPECT_NEAR(below.density_kg_m3, above.density_kg_m3, 1e-9 * above.density_kg_m3) << b;
    EXPECT_NEAR(below.speed_of_sound_m_s, above.speed_of_sound_m_s, 1e-9 * 300) << b;
  }
}

// d rho/dZ under ceres::Jet against two independent truths: (1) the analytic
// layer derivative, d ln rho / dH = -(g0 M0 / R* + L) / T_M (from dP/dH = -rho g0
// and T_M = T_b + L (H - H_b)), times dH/dZ = (r0 / (r0 + Z))^2, and (2) a central
// finite difference of the double evaluation.
TEST(Atmosphere, Us1976JetDerivativeMatchesAnalyticAndFiniteDifference) {
  using J = ceres::Jet<double, 1>;
  using namespace dynamics::us1976;
  const Atmosphere atm = Atmosphere::Us1976();
  const double gmr = kG0_m_s2 * kMolarMass_kg_kmol / kGasConstant_J_kmol_K;
  // Points inside layers (not within the FD step of a base, where the slope jumps).
  const double kZ[] = {500.0, 5000.0, 15000.0, 25000.0, 40000.0, 49000.0, 60000.0, 78000.0};
  for (double z : kZ) {
    const auto sj = atm.Evaluate(J(z, 0));
    const double rho = sj.density_kg_m3.a, drho_jet = sj.density_kg_m3.v[0];
    const double da_jet = sj.speed_of_sound_m_s.v[0];

    const double h = kEarthRadius_m * z / (kEarthRadius_m + z);
    int b = 0;
    while (b + 1 < kLayers && h >= kBaseGeopotential_m[b + 1]) ++b;
    double p = 0, t = 0;
    atm.Us1976State(z, &p, &t);
    const double dh_dz = std::pow(kEarthRadius_m / (kEarthRadius_m + z), 2);
    const double drho_analytic = -rho * (gmr + kLapse_K_m[b]) / t * dh_dz;
    const double a = sj.speed_of_sound_m_s.a;
    const double da_analytic = a * kLapse_K_m[b] / (2.0 * t) * dh_dz;
    // Same number by two different routes; only round-off separates them.
    EXPECT_NEAR(drho_jet, drho_analytic, 1e-12 * std::abs(drho_analytic)) << z;
    EXPECT_NEAR(da_jet, da_analytic, 1e-12 * (std::abs(da_analytic) + 1e-3)) << z;

    // Central difference, step 1 m: truncation ~ step^2 / 6 |rho'''| ~
    // rho / (6 H_s^3) with scale height H_s >= 5.8 km, i.e. ~ 1e-12 relative to
    // rho' = rho / H_s; round-off ~ 1e-16 rho / 1 m ~ 1e-12 relative. 1e-8 leaves
    // a wide margin while a wrong derivative (missing dH/dZ, ~1 % at 60 km) fails.
    const double step = 1.0;
    const double fd =
        (atm.Evaluate(z + step).density_kg_m3 - atm.Evaluate(z - step).density_kg_m3) / (2 * step);
    EXPECT_NEAR(drho_jet, fd, 1e-8 * std::abs(fd)) << z;
    const double fd_a =
        (atm.Evaluate(z + step).speed_of_sound_m_s - atm.Evaluate(z - step).speed_of_sound_m_s) /
        (2 * step);
    // a' ~ 1e-3 s^-1 where T_M varies, 0 in isothermal layers; absolute floor 1e-11.
    EXPECT_NEAR(da_jet, fd_a, 1e-8 * std::abs(fd_a) + 1e-11) << z;
  }
}

// Exponential model: rho0 exp(-h / H_s) exactly, constant speed of sound; and its
// Jet derivative -rho / H_s.
TEST(Atmosphere, ExponentialIsExactFormula) {
  const double rho0 = 1.225, hs = 7200.0, a = 330.0;
  const Atmosphere atm = Atmosphere::Exponential(rho0, hs, a);
  std::string error;
  ASSERT_TRUE(atm.IsValid(&error)) << error;
  for (double h : {-500.0, 0.0, 1234.5, 7200.0, 40000.0}) {
    const auto s = atm.Evaluate(h);
    // Same formula, different evaluation order at most: a few ulps.
    EXPECT_NEAR(s.density_kg_m3, rho0 * std::exp(-h / hs), 4e-16 * rho0 * std::exp(-h / hs));
    EXPECT_EQ(s.speed_of_sound_m_s, a);
    const auto sj = atm.Evaluate(ceres::Jet<double, 1>(h, 0));
    EXPECT_NEAR(sj.density_kg_m3.v[0], -s.density_kg_m3 / hs, 1e-15 * s.density_kg_m3 / hs);
  }
  EXPECT_FALSE(Atmosphere::Exponential(rho0, -1.0, a).IsValid(&error));
  EXPECT_FALSE(Atmosphere::Exponential(0.0, hs, a).IsValid(&error));
}

// A table built from samples of an exponential-like atmosphere, on non-uniform
// altitudes.
Atmosphere SampleTable() {
  const std::vector<double> h = {0.0, 2000.0, 5000.0, 10000.0, 16000.0, 25000.0};
  std::vector<double> rho, a;
  for (double z : h) {
    rho.push_back(1.225 * std::exp(-z / 7000.0 - 1e-9 * z * z));
    a.push_back(340.0 - 0.004 * z + 1e-7 * z * z);
  }
  return Atmosphere::Table(h, rho, a);
}

TEST(Atmosphere, TableReproducesNodes) {
  const Atmosphere atm = SampleTable();
  std::string error;
  ASSERT_TRUE(atm.IsValid(&error)) << error;
  for (std::size_t i = 0; i < atm.table_altitude_m.size(); ++i) {
    const double z = atm.table_altitude_m[i];
    const double rho = 1.225 * std::exp(-z / 7000.0 - 1e-9 * z * z);
    const double a = 340.0 - 0.004 * z + 1e-7 * z * z;
    const auto s = atm.Evaluate(z);
    // exp(log(rho)) loses at most a few ulps of log(rho) ~ 10: ~1e-14 relative.
    EXPECT_NEAR(s.density_kg_m3, rho, 1e-14 * rho) << z;
    EXPECT_NEAR(s.speed_of_sound_m_s, a, 1e-12 * a) << z;
  }
}

// C1 at the interior nodes: value and slope agree from both sides. Slopes from
// second-order one-sided differences, (3 f(x) - 4 f(x -+ d) + f(x -+ 2d)) / (2d),
// each exact to O(d^2 f''') on its own cubic piece. With d = 0.5 m and pieces
// varying on a 1-10 km scale the truncation is ~1e-8 of the slope, round-off
// ~1e-16 f / d is ~1e-12 of it; a kink (C0 only) gives O(1) relative differences.
TEST(Atmosphere, TableIsC1AtInteriorNodes) {
  const Atmosphere atm = SampleTable();
  const double d = 0.5;
  for (std::size_t i = 1; i + 1 < atm.table_altitude_m.size(); ++i) {
    const double z = atm.table_altitude_m[i];
    auto rho = [&](double h) { return atm.Evaluate(h).density_kg_m3; };
    auto a = [&](double h) { return atm.Evaluate(h).speed_of_sound_m_s; };
    for (auto f : {std::function<double(double)>(rho), std::function<double(double)>(a)}) {
      const double left = (3 * f(z) - 4 * f(z - d) + f(z - 2 * d)) / (2 * d);
      const double right = (-3 * f(z) + 4 * f(z + d) - f(z + 2 * d)) / (2 * d);
      ASSERT_GT(std::abs(left), 0.0);
      EXPECT_NEAR(left, right, 1e-6 * std::abs(left)) << "node " << z;
      // Value continuity: one step either side differs from the node value by about
      // the slope times the step only.
      EXPECT_NEAR(f(z - 1e-7), f(z + 1e-7), 1e-6 * std::abs(left) + 1e-15 * std::abs(f(z)));
    }
  }
}

TEST(Atmosphere, TableIsValidRejectsBadTables) {
  std::string error;
  EXPECT_FALSE(Atmosphere::Table({0, 1000, 1000}, {1.2, 1.1, 1.0}, {340, 339, 338}).IsValid(&error))
      << "repeated altitude accepted";
  EXPECT_FALSE(Atmosphere::Table({0, 2000, 1000}, {1.2, 1.1, 1.0}, {340, 339, 338}).IsValid(&error))
      << "decreasing altitude accepted";
  EXPECT_FALSE(Atmosphere::Table({0, 1000, 2000}, {1.2, 0.0, 1.0}, {340, 339, 338}).IsValid(&error))
      << "zero density accepted";
  EXPECT_FALSE(
      Atmosphere::Table({0, 1000, 2000}, {1.2, -0.1, 1.0}, {340, 339, 338}).IsValid(&error))
      << "negative density accepted";
  EXPECT_FALSE(Atmosphere::Table({0, 1000, 2000}, {1.2, 1.1, 1.0}, {340, 0, 338}).IsValid(&error))
      << "zero speed of sound accepted";
  EXPECT_FALSE(Atmosphere::Table({0, 1000, 2000}, {1.2, 1.1}, {340, 339, 338}).IsValid(&error))
      << "short density column accepted";
  EXPECT_FALSE(Atmosphere::Table({0}, {1.2}, {340}).IsValid(&error)) << "one row accepted";
  EXPECT_TRUE(Atmosphere::Table({0, 1000, 2000}, {1.2, 1.1, 1.0}, {340, 339, 338}).IsValid(&error))
      << error;
}

// ---------------------------------------------------------------------------------
// The atmosphere and wind of a reanalysis (aerofit/data/reanalysis.hpp): a small netCDF file
// of ERA5's layout written here with fields linear in time, latitude and longitude
// (so the reader's linear-in-time, bilinear-in-space interpolation must return them
// exactly), and ERA5's own file of the Hedy flight (../shared) against the
// hypsometric equation.
namespace reanalysis {

namespace fs = std::filesystem;

constexpr double kT0 = 1760281200.0;  // 2025-10-12T15:00:00Z
const double kLevelsHpa[3] = {1000.0, 900.0, 800.0};
const double kLat[2] = {40.0, 39.0};  // decreasing, as ERA5 stores it
const double kLon[2] = {-9.0, -8.0};

double Geopotential(int level, double t_s, double lat, double lon) {
  return data::kStandardGravity *
         (100.0 + 1000.0 * level + 10.0 * lat + 5.0 * lon + 1e-3 * (t_s - kT0));
}
double Temperature(int level, double t_s, double lat, double lon) {
  return 290.0 - 6.0 * level + 0.5 * lat - 0.2 * lon + 1e-4 * (t_s - kT0);
}
double East(int level, double t_s, double lat, double lon) { return level + lat + 2.0 * lon; }
double North(int level, double t_s, double lat, double lon) { return (t_s - kT0) / 3600.0 - lon; }

void Check(int status) { ASSERT_EQ(status, NC_NOERR) << nc_strerror(status); }

/// Writes ERA5's layout: valid_time (int64 seconds since 1970), pressure_level (hPa),
/// latitude, longitude and float z, t, u, v (valid_time, pressure_level, latitude,
/// longitude).
void WriteFile(const std::string& path) {
  int nc = 0, dt = 0, dl = 0, dlat = 0, dlon = 0;
  Check(nc_create(path.c_str(), NC_CLOBBER | NC_NETCDF4, &nc));
  Check(nc_def_dim(nc, "valid_time", 2, &dt));
  Check(nc_def_dim(nc, "pressure_level", 3, &dl));
  Check(nc_def_dim(nc, "latitude", 2, &dlat));
  Check(nc_def_dim(nc, "longitude", 2, &dlon));
  int vt = 0, vl = 0, vlat = 0, vlon = 0;
  Check(nc_def_var(nc, "valid_time", NC_INT64, 1, &dt, &vt));
  Check(nc_put_att_text(nc, vt, "units", 25, "seconds since 1970-01-01"));
  Check(nc_def_var(nc, "pressure_level", NC_DOUBLE, 1, &dl, &vl));
  Check(nc_put_att_text(nc, vl, "units", 3, "hPa"));
  Check(nc_def_var(nc, "latitude", NC_DOUBLE, 1, &dlat, &vlat));
  Check(nc_def_var(nc, "longitude", NC_DOUBLE, 1, &dlon, &vlon));
  const int dims[4] = {dt, dl, dlat, dlon};
  int vars[4];
  const char* names[4] = {"z", "t", "u", "v"};
  for (int k = 0; k < 4; ++k) Check(nc_def_var(nc, names[k], NC_DOUBLE, 4, dims, &vars[k]));
  Check(nc_enddef(nc));
  const long long times[2] = {static_cast<long long>(kT0), static_cast<long long>(kT0) + 3600};
  Check(nc_put_var_longlong(nc, vt, times));
  Check(nc_put_var_double(nc, vl, kLevelsHpa));
  Check(nc_put_var_double(nc, vlat, kLat));
  Check(nc_put_var_double(nc, vlon, kLon));
  double (*fields[4])(int, double, double, double) = {Geopotential, Temperature, East, North};
  for (int k = 0; k < 4; ++k) {
    std::vector<double> v;
    for (int a = 0; a < 2; ++a)
      for (int l = 0; l < 3; ++l)
        for (int b = 0; b < 2; ++b)
          for (int c = 0; c < 2; ++c) v.push_back(fields[k](l, times[a], kLat[b], kLon[c]));
    Check(nc_put_var_double(nc, vars[k], v.data()));
  }
  Check(nc_close(nc));
}

struct TempDir {
  fs::path path;
  TempDir() {
    path =
        fs::temp_directory_path() /
        ("aerofit_reanalysis_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

TEST(Reanalysis, InterpolatesLinearFieldsExactlyAndConvertsTheirUnits) {
  TempDir dir;
  const std::string file = (dir.path / "era5.nc").string();
  WriteFile(file);
  data::ReanalysisSite site;
  site.latitude_deg = 39.25;
  site.longitude_deg = -8.75;
  ASSERT_TRUE(data::ParseUtcTime("2025-10-12T15:40:00Z", &site.time_utc_s));
  EXPECT_DOUBLE_EQ(site.time_utc_s, kT0 + 2400.0);
  site.origin_elevation_m = 150.0;
  const data::ReanalysisProfile p = data::ReadReanalysisProfile(file, site);
  ASSERT_EQ(p.altitude_m.size(), 3u);
  EXPECT_EQ(p.time_before_utc_s, kT0);
  EXPECT_EQ(p.time_after_utc_s, kT0 + 3600.0);
  // Bilinear and linear interpolation of a linear field is the field itself (to the
  // rounding of a few operations on numbers of order 1e4: 1e-12 relative).
  for (int l = 0; l < 3; ++l) {
    const double t = site.time_utc_s, la = site.latitude_deg, lo = site.longitude_deg;
    const double h_geopotential = Geopotential(l, t, la, lo) / data::kStandardGravity;
    // Geometric height from geopotential height, US 1976's r0 (eq of its section 1.2).
    const double r0 = 6356766.0;
    EXPECT_NEAR(p.geopotential_height_m[l], h_geopotential, 1e-9);
    EXPECT_NEAR(p.altitude_m[l], r0 * h_geopotential / (r0 - h_geopotential) - 150.0, 1e-8);
    EXPECT_NEAR(p.temperature_k[l], Temperature(l, t, la, lo), 1e-10);
    EXPECT_NEAR(p.east_m_s[l], East(l, t, la, lo), 1e-12);
    EXPECT_NEAR(p.north_m_s[l], North(l, t, la, lo), 1e-12);
    EXPECT_DOUBLE_EQ(p.pressure_level_pa[l], 100.0 * kLevelsHpa[l]);
    // Dry air: rho = p / (R T), a = sqrt(gamma R T), R = R*/M0 of US 1976.
    EXPECT_NEAR(p.density_kg_m3[l], 100.0 * kLevelsHpa[l] / (287.05287 * p.temperature_k[l]),
                1e-12);
    EXPECT_NEAR(p.speed_of_sound_m_s[l], std::sqrt(1.4 * 287.05287 * p.temperature_k[l]), 1e-10);
  }
}

TEST(Reanalysis, CaseTakesItsAtmosphereAndWindFromTheFile) {
  TempDir dir;
  WriteFile((dir.path / "era5.nc").string());
  const fs::path capsule = fs::path(AEROFIT_SOURCE_DIR) / "cases" / "capsule";
  fs::copy_file(capsule / "capsule.aero.yaml", dir.path / "capsule.aero.yaml");
  std::ifstream in(capsule / "capsule.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string old_air =
      "atmosphere: {model: constant, rho_kg_m3: 0.5, speed_of_sound_m_s: 343.0}";
  ASSERT_NE(text.find(old_air), std::string::npos);
  const std::string site =
      "file: era5.nc, latitude_deg: 39.5, longitude_deg: -8.5, "
      "time_utc: \"2025-10-12T15:00:00Z\", origin_elevation_m: 0";
  text.replace(
      text.find(old_air), old_air.size(),
      "atmosphere: {model: reanalysis, " + site + "}\n  wind: {model: reanalysis, " + site + "}");
  std::ofstream(dir.path / "case.yaml") << text;
  const data::CaseFile c = data::ReadCase((dir.path / "case.yaml").string());
  const data::ReanalysisProfile p =
      data::ReadReanalysisProfile((dir.path / "era5.nc").string(), {39.5, -8.5, kT0, 0.0});
  // The atmosphere table's nodes are the levels: its density there is the profile's.
  ASSERT_EQ(c.model.atmosphere.table_altitude_m, p.altitude_m);
  for (std::size_t l = 0; l < p.altitude_m.size(); ++l) {
    EXPECT_NEAR(c.model.atmosphere.Evaluate(p.altitude_m[l]).density_kg_m3, p.density_kg_m3[l],
                1e-12 * p.density_kg_m3[l]);
    EXPECT_DOUBLE_EQ(c.model.wind.east_m_s[l], p.east_m_s[l]);
    EXPECT_DOUBLE_EQ(c.model.wind.north_m_s[l], p.north_m_s[l]);
    EXPECT_EQ(c.model.wind.down_m_s[l], 0.0);
  }
}

TEST(Reanalysis, BadInputNamesTheVariableAndWhatIsWrong) {
  TempDir dir;
  const std::string file = (dir.path / "era5.nc").string();
  WriteFile(file);
  auto message = [&](const data::ReanalysisSite& site, const std::string& path) {
    try {
      data::ReadReanalysisProfile(path, site, "environment.atmosphere.file");
    } catch (const data::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({39.5, -8.5, kT0 + 7200.0, 0.0}, file)
                .find("environment.atmosphere.file: valid_time: the time 2025-10-12T17:00:00Z is "
                      "outside the file's analyses (2025-10-12T15:00:00Z to 2025-10-12T16:00:00Z)"),
            std::string::npos);
  EXPECT_NE(message({41.0, -8.5, kT0, 0.0}, file).find("latitude: the site's latitude"),
            std::string::npos);
  EXPECT_NE(message({39.5, -7.0, kT0, 0.0}, file).find("longitude: the site's longitude"),
            std::string::npos);
  const std::string not_netcdf = (dir.path / "era5.csv").string();
  std::ofstream(not_netcdf) << "h_m,rho_kg_m3\n0,1.2\n";
  EXPECT_NE(message({39.5, -8.5, kT0, 0.0}, not_netcdf).find("not a readable netCDF file"),
            std::string::npos);
  double s = 0.0;
  EXPECT_FALSE(data::ParseUtcTime("2025-10-12T16:00:00", &s));  // no zone: refused
  EXPECT_FALSE(data::ParseUtcTime("2025-13-12T16:00:00Z", &s));
  EXPECT_TRUE(data::ParseUtcTime("1970-01-02T00:00:01.5Z", &s));
  EXPECT_DOUBLE_EQ(s, 86401.5);
}

// ERA5 of the Hedy flight's afternoon (../shared/reference/hedy-euroc-2025, RocketPy's
// data, MIT licence). Its geopotential comes from the model's own hydrostatic
// integration of the virtual temperature; the hypsometric equation with the file's
// (dry) temperature must give each layer's thickness to within the virtual-temperature
// correction (0.61 q T: under 1 % for any specific humidity q below 16 g/kg).
TEST(Reanalysis, HedyEra5ProfileIsHydrostaticAndBracketsThePadPressure) {
  const char* env = std::getenv("AEROFIT_HEDY_DIR");
  const fs::path dir =
      env ? fs::path(env)
          : fs::path(AEROFIT_SOURCE_DIR) / ".." / "shared" / "reference" / "hedy-euroc-2025";
  const fs::path file = dir / "hedy_euroc_2025_weather_data.nc";
  if (!fs::exists(file))
    GTEST_SKIP() << "no " << file << " (set AEROFIT_HEDY_DIR to the hedy-euroc-2025 folder)";
  data::ReanalysisSite site;
  site.latitude_deg = 39.390461;  // the launch site, the data's README
  site.longitude_deg = -8.288534;
  ASSERT_TRUE(data::ParseUtcTime("2025-10-12T16:00:00Z", &site.time_utc_s));
  const data::ReanalysisProfile p = data::ReadReanalysisProfile(file.string(), site);
  ASSERT_EQ(p.altitude_m.size(), 17u);  // 1000 to 450 hPa
  for (std::size_t l = 0; l + 1 < p.altitude_m.size(); ++l) {
    const double t_mean = 0.5 * (p.temperature_k[l] + p.temperature_k[l + 1]);
    const double thickness = data::kDryAirGasConstant * t_mean / data::kStandardGravity *
                             std::log(p.pressure_level_pa[l] / p.pressure_level_pa[l + 1]);
    const double dz = p.geopotential_height_m[l + 1] - p.geopotential_height_m[l];
    EXPECT_NEAR(dz, thickness, 0.01 * thickness) << "layer " << l;
    EXPECT_GE(dz, thickness) << "layer " << l << ": virtual temperature exceeds T";
  }
  // The flight computer's first barometer sample on the pad, 99,619 Pa (baro.csv),
  // lies between the 1000 and 975 hPa levels: the pad is 130-352 m above sea level.
  EXPECT_GT(99619.0, p.pressure_level_pa[1]);
  EXPECT_LT(99619.0, p.pressure_level_pa[0]);
  // A calm afternoon: the wind within 10 m/s at every level up to 450 hPa.
  for (std::size_t l = 0; l < p.altitude_m.size(); ++l)
    EXPECT_LT(std::hypot(p.north_m_s[l], p.east_m_s[l]), 10.0) << "level " << l;
}

}  // namespace reanalysis

// --- static pressure ----------------------------------------------------------------

// The table form's hydrostatic pressure against US 1976's own: a table of US 1976's
// density and speed of sound every 250 m from 0 to 40 km (no pressure column), its
// pressure integrated by dp/dh = -rho g(h) from its first row's ideal-gas pressure
// rho a^2 / gamma (= 101325 Pa to rounding, since a^2 = gamma R T). US 1976's
// pressure is its closed form per layer (Us1976State), an independent path. The
// bound: the integral of the relative density error is at most its maximum eps
// (measured here on a 10 m grid) times the integral of rho g, so |dp| <= eps (p0 -
// p(h)) + |dp0|; the 5-point Gauss-Legendre error (1 km pieces of a smooth
// integrand) is far below it. eps itself must be small: below 1e-3 (measured 5e-4,
// at the layers' kinks, where the C1 interpolant's error is first order in the
// step: 2e-3 with 1 km rows, whose pressure is then 2.8 % low at 40 km; the
// density's error low down carries upward as an absolute error of the pressure).
TEST(AtmospherePressure, TableHydrostaticMatchesUs1976) {
  const Atmosphere us = Atmosphere::Us1976();
  std::vector<double> h, rho, a;
  for (int k = 0; k <= 160; ++k) {
    h.push_back(250.0 * k);
    const auto s = us.Evaluate(h.back());
    rho.push_back(s.density_kg_m3);
    a.push_back(s.speed_of_sound_m_s);
  }
  const Atmosphere table = Atmosphere::Table(h, rho, a);
  std::string error;
  ASSERT_TRUE(table.IsValid(&error)) << error;
  double eps = 0.0;
  for (double z = 0.0; z <= 40000.0; z += 10.0)
    eps = std::max(eps,
                   std::fabs(table.Evaluate(z).density_kg_m3 / us.Evaluate(z).density_kg_m3 - 1));
  EXPECT_LT(eps, 1e-3);
  const double p0 = us.Pressure(0.0);
  EXPECT_NEAR(p0, 101325.0, 1e-9);
  const double dp0 = std::fabs(table.Pressure(0.0) - p0);
  EXPECT_LT(dp0, 1e-9 * p0);
  for (const double z : {500.0, 5500.0, 11000.0, 15250.0, 20000.0, 27300.0, 32000.0, 39900.0}) {
    const double p_us = us.Pressure(z), p_table = table.Pressure(z);
    EXPECT_LE(std::fabs(p_table - p_us), eps * (p0 - p_us) + dp0 + 1e-6) << z;
    std::printf("h %7.0f m: US 1976 %.6g Pa, table %.6g Pa, relative difference %.2g\n", z, p_us,
                p_table, p_table / p_us - 1);
  }
  std::printf("max relative density error of the table %.2g\n", eps);
  // Held beyond the table, as its density is.
  EXPECT_EQ(table.Pressure(45000.0), table.Pressure(40000.0));
  EXPECT_EQ(table.Pressure(-100.0), table.Pressure(0.0));
  // A stated first-row pressure shifts every node's (the integral is unchanged).
  const Atmosphere stated = Atmosphere::Table(h, rho, a, {}, p0 + 1000.0);
  EXPECT_NEAR(stated.Pressure(7000.0) - table.Pressure(7000.0), 1000.0, 1e-6);
}

// A pressure column is interpolated C1 in log p: the nodes exactly, between them the
// exponential of the interpolant (here of an exactly exponential column, whose log
// is linear, which the three-point slopes reproduce to rounding).
TEST(AtmospherePressure, TablePressureColumn) {
  std::vector<double> h, rho, a, p;
  for (int k = 0; k <= 10; ++k) {
    h.push_back(1000.0 * k);
    rho.push_back(1.2 * std::exp(-h.back() / 8000.0));
    a.push_back(340.0);
    p.push_back(1e5 * std::exp(-h.back() / 7500.0));
  }
  const Atmosphere t = Atmosphere::Table(h, rho, a, p, std::nan(""));
  std::string error;
  ASSERT_TRUE(t.IsValid(&error)) << error;
  for (int k = 0; k <= 10; ++k) EXPECT_NEAR(t.Pressure(h[k]), p[k], 1e-9 * p[k]);
  EXPECT_NEAR(t.Pressure(4500.0), 1e5 * std::exp(-4500.0 / 7500.0), 1e-6 * 1e5);
  std::vector<double> bad = p;
  bad[3] = -1.0;
  EXPECT_FALSE(Atmosphere::Table(h, rho, a, bad, std::nan("")).IsValid(&error));
  EXPECT_EQ(error, "pressure must be positive");
}

// The constant and exponential models are hydrostatic with g0: dp/dh = -rho g0 by
// central differences over +-1 m (the truncation error, a third derivative times
// 1/6 m^2, is below 1e-6 of the slope), from base_pressure_pa at 0 m; US 1976 obeys
// dp/dh = -rho g(h) with its geopotential's g (its definition), to the same error.
TEST(AtmospherePressure, HydrostaticBalanceOfEveryModel) {
  Atmosphere c = Atmosphere::Constant(1.225, 340.0);
  Atmosphere e = Atmosphere::Exponential(1.225, 7200.0, 340.0);
  e.base_pressure_pa = 95000.0;
  EXPECT_EQ(c.Pressure(0.0), 101325.0);
  EXPECT_EQ(e.Pressure(0.0), 95000.0);
  const Atmosphere us = Atmosphere::Us1976();
  for (const double z : {0.0, 3000.0, 15000.0, 40000.0, 60000.0}) {
    auto slope = [&](const Atmosphere& m) {
      return (m.Pressure(z + 1.0) - m.Pressure(z - 1.0)) / 2;
    };
    EXPECT_NEAR(slope(c), -1.225 * 9.80665, 1e-6) << z;
    const double rho_e = e.Evaluate(z).density_kg_m3;
    EXPECT_NEAR(slope(e), -rho_e * 9.80665, 1e-6 * rho_e * 9.80665 + 1e-9) << z;
    const double rho_us = us.Evaluate(z).density_kg_m3;
    EXPECT_NEAR(slope(us), -rho_us * Atmosphere::HydrostaticGravity(z), 1e-6 * rho_us * 9.80665)
        << z;
  }
}

// The impact pressure of the static-source model against the printed tables of
// NACA Report 1135 (gamma = 1.4): isentropic p0/p = 1.1862 at M 0.5 and 1.8929 at
// M 1 (the sonic point, where Rayleigh's formula must agree), Rayleigh's pitot
// p02/p1 = 5.6404 at M 2 and 12.061 at M 3; each to its printed figures.
TEST(AtmospherePressure, ImpactPressureAgainstNacaTables) {
  const double p = 1000.0;
  EXPECT_NEAR(estimation::ImpactPressure(p, 0.5) / p + 1, 1.1862, 1e-4);
  EXPECT_NEAR(estimation::ImpactPressure(p, 1.0) / p + 1, 1.8929, 1e-4);
  EXPECT_NEAR(estimation::ImpactPressure(p, 1.0 + 1e-12) / p + 1, 1.8929, 1e-4);
  EXPECT_NEAR(estimation::ImpactPressure(p, 2.0) / p + 1, 5.6404, 1e-4);
  EXPECT_NEAR(estimation::ImpactPressure(p, 3.0) / p + 1, 12.061, 1e-3);
  // K between Mach nodes: linear, held beyond.
  const std::vector<double> nodes = {0.5, 1.0, 2.0};
  const double k[3] = {0.01, -0.02, 0.04};
  EXPECT_EQ(estimation::StaticSourceK(nodes, k, 0.2), 0.01);
  EXPECT_NEAR(estimation::StaticSourceK(nodes, k, 0.75), -0.005, 1e-15);
  EXPECT_NEAR(estimation::StaticSourceK(nodes, k, 1.5), 0.01, 1e-15);
  EXPECT_EQ(estimation::StaticSourceK(nodes, k, 3.0), 0.04);
  EXPECT_EQ(estimation::StaticSourceK({}, k, 3.0), 0.01);
}

// The static port's first-order lag against the lag itself: a port descending
// straight down at 300 m/s through US 1976 from 12 km, its reading p_s obeying
// dp_s/dt = (p(t) - p_s) / tau (tau = 0.05 s), integrated here by RK4 at 1e-4 s
// (error far below 1e-6 Pa) from the lagged steady state. The model's
// p - tau dp/dt must agree to the neglected terms of p_s = p - tau p' + tau^2 p'' -
// ...: within 1.5 tau^2 |d2p/dt2| (d2p/dt2 by central differences of p(t) over
// 0.01 s; 0.1 Pa here; the next term is smaller by tau over the time in which p''
// changes, seconds), and the lag itself (tau dp/dt, 45 to 60 Pa) must be far above
// that, so that the check sees it.
TEST(AtmospherePressure, FirstOrderLagAgainstTheLaggedOde) {
  dynamics::VehicleModel<double> model;
  model.atmosphere = Atmosphere::Us1976();
  const double tau = 0.05, v = 300.0, h0 = 12000.0;
  const estimation::StaticSourceModel lagged{{}, tau}, plain{{}, 0.0};
  const double k0 = 0.0;
  auto state = [&](double t) {
    dynamics::QuaternionState<double> x = dynamics::QuaternionState<double>::Zero();
    x[2] = -(h0 - v * t);  // down
    x[5] = v;              // w: body = planet axes, moving down
    x[12] = 1.0;           // e4: T_BP = I
    return x;
  };
  auto p_at = [&](double t) { return model.atmosphere.Pressure(h0 - v * t); };
  const double dt = 1e-4;
  double ps = estimation::PredictStaticPressure(model, state(0.0), lagged, &k0);
  int compared = 0;
  for (int step = 0; step < 50000; ++step) {  // 5 s, to 10.5 km
    const double t = step * dt;
    auto f = [&](double tt, double s) { return (p_at(tt) - s) / tau; };
    const double a = f(t, ps), b = f(t + dt / 2, ps + dt / 2 * a),
                 c = f(t + dt / 2, ps + dt / 2 * b), d = f(t + dt, ps + dt * c);
    ps += dt / 6 * (a + 2 * b + 2 * c + d);
    if ((step + 1) % 5000 != 0) continue;
    const double t1 = t + dt;
    const double model_ps = estimation::PredictStaticPressure(model, state(t1), lagged, &k0);
    const double no_lag = estimation::PredictStaticPressure(model, state(t1), plain, &k0);
    const double p2 = (p_at(t1 + 0.01) - 2 * p_at(t1) + p_at(t1 - 0.01)) / 1e-4;
    EXPECT_NEAR(model_ps, ps, 1.5 * tau * tau * std::fabs(p2) + 1e-6) << t1;
    EXPECT_GT(std::fabs(no_lag - ps), 100 * tau * tau * std::fabs(p2)) << t1;
    ++compared;
  }
  EXPECT_EQ(compared, 10);
}

}  // namespace atmosphere_test
}  // namespace aerofit

// The vehicle and environment blocks of a case file.
#include <cmath>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/reanalysis.hpp"
#include "data/case_sections.hpp"
#include "data/csv_table.hpp"
#include "data/text_file.hpp"

namespace aerofit::data::case_sections {
namespace {

using dynamics::Atmosphere;

/// An atmosphere table: columns h_m, rho_kg_m3, a_m_s and optionally p_pa; without
/// p_pa the pressure is the hydrostatic integral from `first_row_pressure_pa` at the
/// first row (NaN: rho a^2 / gamma of that row).
Atmosphere ReadAtmosphereTable(const std::string& csv_path, double first_row_pressure_pa,
                               const YamlMap& m) {
  const CsvTable t = ReadCsvTable(csv_path);
  const char* const kColumns[] = {"h_m", "rho_kg_m3", "a_m_s"};
  int index[3];
  for (int k = 0; k < 3; ++k) {
    index[k] = t.Find(kColumns[k]);
    if (index[k] < 0)
      throw InputError(t.path, t.header_line, kColumns[k],
                       "missing column (an atmosphere table has columns h_m,rho_kg_m3,a_m_s "
                       "and optionally p_pa)");
  }
  const int pressure = t.Find("p_pa");
  if (t.columns.size() != (pressure >= 0 ? 4u : 3u))
    throw InputError(t.path, t.header_line, "",
                     "an atmosphere table has exactly the columns h_m,rho_kg_m3,a_m_s and "
                     "optionally p_pa");
  if (pressure >= 0 && !std::isnan(first_row_pressure_pa))
    m.Fail("base_pressure_pa",
           "the table " + csv_path + " has a p_pa column: give one or the other, not both");
  if (t.rows.size() < 2)
    throw InputError(t.path, t.rows.front().line, "", "an atmosphere table needs at least 2 rows");
  std::vector<double> h, rho, a, p;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const CsvRow& r = t.rows[i];
    if (i > 0 && !(r.cells[index[0]] > h.back()))
      throw InputError(t.path, r.line, t.ColumnKey(index[0]),
                       "altitudes must be strictly increasing");
    if (!(r.cells[index[1]] > 0.0))
      throw InputError(t.path, r.line, t.ColumnKey(index[1]), "density must be positive");
    if (!(r.cells[index[2]] > 0.0))
      throw InputError(t.path, r.line, t.ColumnKey(index[2]), "speed of sound must be positive");
    if (pressure >= 0 && !(r.cells[pressure] > 0.0))
      throw InputError(t.path, r.line, t.ColumnKey(pressure), "pressure must be positive");
    h.push_back(r.cells[index[0]]);
    rho.push_back(r.cells[index[1]]);
    a.push_back(r.cells[index[2]]);
    if (pressure >= 0) p.push_back(r.cells[pressure]);
  }
  return Atmosphere::Table(h, rho, a, p, first_row_pressure_pa);
}

/// A wind table: a CSV with exactly the columns h_m, north_m_s, east_m_s, down_m_s,
/// at least two rows, altitudes strictly increasing.
dynamics::Wind<double> ReadWindTable(const std::string& csv_path) {
  const CsvTable t = ReadCsvTable(csv_path);
  const char* const kColumns[] = {"h_m", "north_m_s", "east_m_s", "down_m_s"};
  int index[4];
  for (int k = 0; k < 4; ++k) {
    index[k] = t.Find(kColumns[k]);
    if (index[k] < 0)
      throw InputError(t.path, t.header_line, kColumns[k],
                       "missing column (a wind table has columns h_m,north_m_s,east_m_s,down_m_s)");
  }
  if (t.columns.size() != 4)
    throw InputError(t.path, t.header_line, "",
                     "a wind table has exactly the columns h_m,north_m_s,east_m_s,down_m_s");
  if (t.rows.size() < 2)
    throw InputError(t.path, t.rows.empty() ? t.header_line : t.rows.front().line, "",
                     "a wind table needs at least 2 rows (a steady wind is model: steady)");
  dynamics::Wind<double> w;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const CsvRow& r = t.rows[i];
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(r.cells[index[k]]))
        throw InputError(t.path, r.line, t.ColumnKey(index[k]), "must be a finite number");
    if (i > 0 && !(r.cells[index[0]] > w.altitude_m.back()))
      throw InputError(t.path, r.line, t.ColumnKey(index[0]),
                       "altitudes must be strictly increasing");
    w.altitude_m.push_back(r.cells[index[0]]);
    w.north_m_s.push_back(r.cells[index[1]]);
    w.east_m_s.push_back(r.cells[index[2]]);
    w.down_m_s.push_back(r.cells[index[3]]);
  }
  return w;
}

/// The keys of a `model: reanalysis` atmosphere or wind (docs/case-format.md).
const std::vector<std::string> kReanalysisKeys = {
    "model", "file", "latitude_deg", "longitude_deg", "time_utc", "origin_elevation_m"};

/// The reanalysis profile a `model: reanalysis` block names, at its site and time.
ReanalysisProfile ReadReanalysisBlock(const YamlMap& m) {
  m.CheckKeys(kReanalysisKeys);
  ReanalysisSite site;
  site.latitude_deg = m.Number("latitude_deg");
  if (!(std::abs(site.latitude_deg) <= 90.0)) m.Fail("latitude_deg", "must be in [-90, 90]");
  site.longitude_deg = m.Number("longitude_deg");
  if (!(std::abs(site.longitude_deg) <= 360.0)) m.Fail("longitude_deg", "must be in [-360, 360]");
  if (!ParseUtcTime(m.String("time_utc"), &site.time_utc_s))
    m.Fail("time_utc", "must be an ISO 8601 UTC time such as 2025-10-12T16:00:00Z");
  site.origin_elevation_m = m.Number("origin_elevation_m");
  return ReadReanalysisProfile(ResolveRelativeTo(m.file(), m.String("file")), site,
                               m.path() + ".file");
}

enum class WindModel { kSteady, kTable, kReanalysis };

dynamics::Wind<double> ReadWind(const YamlMap& m) {
  const WindModel model = m.Choice<WindModel>("model", {{"steady", WindModel::kSteady},
                                                        {"table", WindModel::kTable},
                                                        {"reanalysis", WindModel::kReanalysis}});
  if (model == WindModel::kReanalysis) {
    // The analysis' horizontal wind (u east, v north) at its levels; no vertical wind.
    const ReanalysisProfile p = ReadReanalysisBlock(m);
    dynamics::Wind<double> w;
    w.altitude_m = p.altitude_m;
    w.north_m_s = p.north_m_s;
    w.east_m_s = p.east_m_s;
    w.down_m_s.assign(p.altitude_m.size(), 0.0);
    return w;
  }
  if (model == WindModel::kTable) {
    m.CheckKeys({"model", "file"});
    return ReadWindTable(ResolveRelativeTo(m.file(), m.String("file")));
  }
  m.CheckKeys({"model", "north_m_s", "east_m_s", "down_m_s"});
  return dynamics::Wind<double>::Steady(
      {m.Number("north_m_s"), m.Number("east_m_s"), m.Number("down_m_s")});
}

double Positive(const YamlMap& m, const std::string& key) {
  const double v = m.Number(key);
  if (!(v > 0.0)) m.Fail(key, "must be positive");
  return v;
}

enum class AtmosphereModel { kConstant, kExponential, kUs1976, kTable, kReanalysis };

Atmosphere ReadAtmosphere(const YamlMap& m) {
  const AtmosphereModel model =
      m.Choice<AtmosphereModel>("model", {{"constant", AtmosphereModel::kConstant},
                                          {"exponential", AtmosphereModel::kExponential},
                                          {"us1976", AtmosphereModel::kUs1976},
                                          {"table", AtmosphereModel::kTable},
                                          {"reanalysis", AtmosphereModel::kReanalysis}});
  switch (model) {
    case AtmosphereModel::kConstant: {
      m.CheckKeys({"model", "rho_kg_m3", "speed_of_sound_m_s", "base_pressure_pa"});
      Atmosphere a =
          Atmosphere::Constant(Positive(m, "rho_kg_m3"), Positive(m, "speed_of_sound_m_s"));
      if (m.Has("base_pressure_pa")) a.base_pressure_pa = Positive(m, "base_pressure_pa");
      return a;
    }
    case AtmosphereModel::kExponential: {
      m.CheckKeys(
          {"model", "rho0_kg_m3", "scale_height_m", "speed_of_sound_m_s", "base_pressure_pa"});
      const double rho0 = Positive(m, "rho0_kg_m3");
      const double scale_height = Positive(m, "scale_height_m");
      Atmosphere a = Atmosphere::Exponential(rho0, scale_height, Positive(m, "speed_of_sound_m_s"));
      if (m.Has("base_pressure_pa")) a.base_pressure_pa = Positive(m, "base_pressure_pa");
      return a;
    }
    case AtmosphereModel::kUs1976:
      m.CheckKeys({"model"});
      return Atmosphere::Us1976();
    case AtmosphereModel::kTable:
      m.CheckKeys({"model", "file", "base_pressure_pa"});
      return ReadAtmosphereTable(
          ResolveRelativeTo(m.file(), m.String("file")),
          m.Has("base_pressure_pa") ? Positive(m, "base_pressure_pa") : std::nan(""), m);
    case AtmosphereModel::kReanalysis: {
      // A table on the analysis' pressure levels (dry air: rho = p / (R_d T)), with the
      // levels' own pressures as its pressure column.
      const ReanalysisProfile p = ReadReanalysisBlock(m);
      return Atmosphere::Table(p.altitude_m, p.density_kg_m3, p.speed_of_sound_m_s,
                               p.pressure_level_pa, std::nan(""));
    }
  }
  return Atmosphere();
}

dynamics::Gravity ReadGravity(const YamlMap& m) {
  m.CheckKeys({"preset", "g_m_s2"});
  if (m.Has("preset") == m.Has("g_m_s2"))
    throw InputError(m.file(), m.line(), m.path(), "give either preset or g_m_s2");
  if (m.Has("preset")) {
    return m.Choice<dynamics::Gravity>(
        "preset", {{"earth", dynamics::Gravity::Earth()}, {"mars", dynamics::Gravity::Mars()}});
  }
  const double g = m.Number("g_m_s2");
  if (g < 0.0) m.Fail("g_m_s2", "must not be negative");
  return dynamics::Gravity{g};
}

}  // namespace

void ReadVehicle(const YamlMap& v, dynamics::VehicleModel<double>* model) {
  v.CheckKeys({"mass_kg", "ixx_kg_m2", "iyy_kg_m2", "izz_kg_m2", "ixy_kg_m2", "ixz_kg_m2",
               "iyz_kg_m2", "centre_of_mass_m"});
  dynamics::MassProperties p;
  p.mass_kg = v.Number("mass_kg");
  if (!(p.mass_kg > 0.0)) v.Fail("mass_kg", "must be positive");
  p.ixx_kg_m2 = v.Number("ixx_kg_m2");
  p.iyy_kg_m2 = v.Number("iyy_kg_m2");
  p.izz_kg_m2 = v.Number("izz_kg_m2");
  p.ixy_kg_m2 = v.NumberOr("ixy_kg_m2", 0.0);
  p.ixz_kg_m2 = v.NumberOr("ixz_kg_m2", 0.0);
  p.iyz_kg_m2 = v.NumberOr("iyz_kg_m2", 0.0);
  CheckInertia(v, p,
               "products of inertia are the positive integrals of eq (12) and enter [A] with "
               "minus signs, eq (90)");
  model->body = dynamics::RigidBody(p);
  const YamlMap cm = v.Map("centre_of_mass_m");
  cm.CheckKeys({"xi_m", "eta_m", "zeta_m"});
  model->r_cm_m = {cm.Number("xi_m"), cm.Number("eta_m"), cm.Number("zeta_m")};
}

void CheckInertia(const YamlMap& m, const dynamics::MassProperties& p, const std::string& context) {
  std::string error;
  if (p.IsValid(&error)) return;
  const double moment[3] = {p.ixx_kg_m2, p.iyy_kg_m2, p.izz_kg_m2};
  const char* const moment_key[3] = {"ixx_kg_m2", "iyy_kg_m2", "izz_kg_m2"};
  for (int i = 0; i < 3; ++i)
    if (!(moment[i] > 0.0))
      m.Fail(moment_key[i], "must be positive (a moment of inertia; " + context + ")");
  // The products, each with the two moments of its 2x2 minor of [A], eq (90).
  struct Product {
    const char* key;
    const char* minor;
    double value, a, b;
  };
  const Product products[3] = {
      {"ixy_kg_m2", "ixx iyy - ixy^2", p.ixy_kg_m2, p.ixx_kg_m2, p.iyy_kg_m2},
      {"ixz_kg_m2", "ixx izz - ixz^2", p.ixz_kg_m2, p.ixx_kg_m2, p.izz_kg_m2},
      {"iyz_kg_m2", "iyy izz - iyz^2", p.iyz_kg_m2, p.iyy_kg_m2, p.izz_kg_m2}};
  for (const Product& q : products)
    if (!(q.a * q.b - q.value * q.value > 0.0))
      m.Fail(q.key, FormatExact(q.value) + " makes the inertia tensor not positive definite (" +
                        q.minor + " = " + FormatG(q.a * q.b - q.value * q.value, 6) +
                        ", not positive; " + context + ")");
  // Each minor positive, the determinant not: the products together, reported at the
  // one that weighs most against its moments.
  const Product* worst = &products[0];
  for (const Product& q : products)
    if (std::fabs(q.value) / std::sqrt(q.a * q.b) >
        std::fabs(worst->value) / std::sqrt(worst->a * worst->b))
      worst = &q;
  m.Fail(worst->key, FormatExact(worst->value) +
                         " with the other products of inertia makes the inertia tensor not "
                         "positive definite (its determinant is not positive; " +
                         context + ")");
}

void ReadEnvironment(const YamlMap& e, dynamics::VehicleModel<double>* model) {
  e.CheckKeys({"gravity", "atmosphere", "wind"});
  model->gravity = ReadGravity(e.Map("gravity"));
  model->atmosphere = ReadAtmosphere(e.Map("atmosphere"));
  std::string error;
  if (!model->atmosphere.IsValid(&error)) e.Fail("atmosphere", error);
  if (const auto wind = e.OptionalMap("wind")) {
    model->wind = ReadWind(*wind);
    if (!model->wind.IsValid(&error)) e.Fail("wind", error);
  }
}

}  // namespace aerofit::data::case_sections

// Atmosphere: density and speed of sound at altitude h = -Z_P.
//
// Models: constant; exponential (rho0, scale height, constant speed of sound);
// US Standard Atmosphere 1976 (-5 to 86 km geometric, the seven layers below 84.852 km
// geopotential); a table (h, rho, a) interpolated C1 in (h, log rho) and (h, a).
// Beyond its defined range (US 1976: -5 to 86 km; a table: its first to last node)
// a model holds its end values: no extrapolated layer gives a negative temperature
// or an underground density of tonnes per cubic metre. A case that starts outside
// US 1976's range is refused, and a flight that leaves a model's range says so in
// its summary (docs/decisions.md, "Models outside their range").
// Every model also gives the static pressure (Pressure(), what a static port sees):
// US 1976 its own; a table its optional pressure column (C1 in (h, log p)) or,
// without one, the hydrostatic integral dp/dh = -rho g(h) of its density from its
// first row; the constant and exponential models the hydrostatic integral from
// base_pressure_pa at h = 0 (docs/case-format.md, "atmosphere").
// Templated on the altitude scalar so that derivatives with respect to the state
// flow through.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "aerofit/dynamics/hermite.hpp"
#include "aerofit/dynamics/scalar.hpp"

namespace aerofit::dynamics {

template <typename T>
struct AtmosphereSample {
  T density_kg_m3;
  T speed_of_sound_m_s;
};

/// US Standard Atmosphere 1976 constants (NOAA-S/T 76-1562).
namespace us1976 {
inline constexpr double kEarthRadius_m = 6356766.0;  // r0, for geopotential height
inline constexpr double kG0_m_s2 = 9.80665;
inline constexpr double kGasConstant_J_kmol_K = 8314.32;  // R*
inline constexpr double kMolarMass_kg_kmol = 28.9644;     // M0
inline constexpr double kGamma = 1.4;
inline constexpr int kLayers = 7;
inline constexpr double kBaseGeopotential_m[kLayers + 1] = {0,     11000, 20000, 32000,
                                                            47000, 51000, 71000, 84852};
inline constexpr double kLapse_K_m[kLayers] = {-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002};
/// The defined range, geometric altitude (m): the standard's tables begin at -5 km,
/// the first layer's lapse rate holding below sea level; the top is that of the seven
/// layers, 84.852 km geopotential = 86 km geometric. Outside it the end values hold.
inline constexpr double kBottomAltitude_m = -5000.0;
inline constexpr double kBottomGeopotential_m =
    kEarthRadius_m * kBottomAltitude_m / (kEarthRadius_m + kBottomAltitude_m);
inline constexpr double kTopGeopotential_m = kBaseGeopotential_m[kLayers];
inline constexpr double kTopAltitude_m =
    kEarthRadius_m * kTopGeopotential_m / (kEarthRadius_m - kTopGeopotential_m);
}  // namespace us1976

struct Atmosphere {
  enum class Model { kConstant, kExponential, kUs1976, kTable };
  Model model = Model::kConstant;

  // kConstant, and the speed of sound of kExponential.
  double density_kg_m3 = 1.225;
  double speed_of_sound_m_s = 340.294;
  // kExponential: rho0 exp(-h / H).
  double scale_height_m = 7200.0;
  // kTable: altitude nodes, log density and speed of sound at the nodes.
  std::vector<double> table_altitude_m;
  std::vector<double> table_log_density;
  std::vector<double> table_speed_of_sound_m_s;
  /// kTable: log pressure at the nodes from the table's pressure column (empty:
  /// none, the pressure is the hydrostatic integral from the first row).
  std::vector<double> table_log_pressure;
  /// kTable without a pressure column: the hydrostatic pressure at the nodes, filled
  /// by Table() (FillHydrostaticPressure).
  std::vector<double> table_node_pressure_pa;
  /// The pressure the hydrostatic models start from: kConstant and kExponential at
  /// h = 0; kTable without a pressure column at its first row, where NaN means the
  /// ideal gas law on that row, p = rho a^2 / gamma (gamma 1.4, air). Unused by
  /// kUs1976 (101325 Pa at 0 m by the standard) and by a table with a pressure column.
  double base_pressure_pa = 101325.0;

  // kUs1976: base temperature and pressure of each layer, filled by Us1976().
  double us_base_temperature_K[us1976::kLayers] = {};
  double us_base_pressure_pa[us1976::kLayers] = {};

  static Atmosphere Constant(double rho, double a) {
    Atmosphere m;
    m.density_kg_m3 = rho;
    m.speed_of_sound_m_s = a;
    return m;
  }
  static Atmosphere Exponential(double rho0, double scale_height_m, double a) {
    Atmosphere m = Constant(rho0, a);
    m.model = Model::kExponential;
    m.scale_height_m = scale_height_m;
    return m;
  }
  static Atmosphere Us1976();
  /// Table from samples; altitudes strictly increasing, densities positive.
  static Atmosphere Table(const std::vector<double>& h_m, const std::vector<double>& rho,
                          const std::vector<double>& a);
  /// As Table, with a pressure column (p_pa, positive; empty: none) or, without
  /// one, the stated pressure at the first row (NaN: rho a^2 / gamma of that row).
  static Atmosphere Table(const std::vector<double>& h_m, const std::vector<double>& rho,
                          const std::vector<double>& a, const std::vector<double>& p_pa,
                          double first_row_pressure_pa);
  /// kTable: table_node_pressure_pa from the density by the hydrostatic equation.
  void FillHydrostaticPressure();

  /// Acceleration of gravity in the hydrostatic pressure, m/s^2: g0 (r0 / (r0 + h))^2
  /// with US 1976's g0 and r0, the gravity of its geopotential height (so that a
  /// table of US 1976's densities integrates to US 1976's pressure).
  template <typename T>
  static T HydrostaticGravity(const T& h_m) {
    const T r = T(us1976::kEarthRadius_m) / (T(us1976::kEarthRadius_m) + h_m);
    return T(us1976::kG0_m_s2) * r * r;
  }

  bool IsValid(std::string* error) const;

  /// The altitudes (m) where the model is defined, outside which it holds its end
  /// values: US 1976 [-5 km, 86 km], a table [first node, last node]. False (and
  /// nothing set) for the constant and exponential models, defined everywhere.
  bool DefinedRange(double* low_m, double* high_m) const {
    if (model == Model::kUs1976) {
      *low_m = us1976::kBottomAltitude_m;
      *high_m = us1976::kTopAltitude_m;
      return true;
    }
    if (model == Model::kTable && !table_altitude_m.empty()) {
      *low_m = table_altitude_m.front();
      *high_m = table_altitude_m.back();
      return true;
    }
    return false;
  }

  /// The model's name as a case writes it ("us1976", "table", ...).
  const char* Name() const {
    switch (model) {
      case Model::kConstant:
        return "constant";
      case Model::kExponential:
        return "exponential";
      case Model::kUs1976:
        return "us1976";
      case Model::kTable:
        return "table";
    }
    return "?";
  }

  /// Density and speed of sound at geometric altitude h (m).
  template <typename T>
  AtmosphereSample<T> Evaluate(const T& h_m) const {
    switch (model) {
      case Model::kConstant:
        return {T(density_kg_m3), T(speed_of_sound_m_s)};
      case Model::kExponential:
        return {T(density_kg_m3) * exp(-h_m / T(scale_height_m)), T(speed_of_sound_m_s)};
      case Model::kTable:
        return {exp(HermiteEvaluate(table_altitude_m, table_log_density.data(), h_m)),
                HermiteEvaluate(table_altitude_m, table_speed_of_sound_m_s.data(), h_m)};
      case Model::kUs1976:
        return EvaluateUs1976(h_m);
    }
    return {T(density_kg_m3), T(speed_of_sound_m_s)};
  }

  /// The static pressure (Pa) at geometric altitude h (m); outside the defined range
  /// the end value is held, as the density is. The density scale of a
  /// reconstruction (VehicleModel::density_scale) does not act on it.
  ///  - constant: p0 - rho g0 h (linear; it reaches 0 at p0 / (rho g0), 8.4 km
  ///    for sea-level air: the model is for low flights only);
  ///  - exponential: p0 - rho0 g0 H (1 - exp(-h / H)), g0 constant;
  ///  - US 1976: the standard's (Us1976State);
  ///  - table: exp of the C1 interpolant of its log-pressure column, or the
  ///    hydrostatic integral p(h_i) - int_{h_i}^{h} rho g(h') dh' (HydrostaticGravity;
  ///    5-point Gauss-Legendre on pieces of at most 2 km of the C1 log-density
  ///    interpolant; the node pressures from the first row's).
  template <typename T>
  T Pressure(const T& h_m) const {
    switch (model) {
      case Model::kConstant:
        return T(base_pressure_pa) - T(density_kg_m3 * us1976::kG0_m_s2) * h_m;
      case Model::kExponential:
        return T(base_pressure_pa) - T(density_kg_m3 * us1976::kG0_m_s2 * scale_height_m) *
                                         (T(1.0) - exp(-h_m / T(scale_height_m)));
      case Model::kTable:
        if (!table_log_pressure.empty())
          return exp(HermiteEvaluate(table_altitude_m, table_log_pressure.data(), h_m));
        return TableHydrostaticPressure(h_m);
      case Model::kUs1976: {
        T p, temp;
        Us1976State(h_m, &p, &temp);
        return p;
      }
    }
    return T(base_pressure_pa);
  }

  /// Also the pressure (Pa) and temperature (K, molecular-scale) for US 1976. Outside
  /// [kBottomAltitude_m, kTopAltitude_m] the values at the nearer end are held (with a
  /// zero derivative): the layers extrapolated went to a negative temperature above
  /// about 183 km and to 15,936 kg/m^3 at 346 km underground.
  template <typename T>
  void Us1976State(const T& h_m, T* pressure_pa, T* temperature_K) const {
    using namespace us1976;
    T h_geo = T(kEarthRadius_m) * h_m / (T(kEarthRadius_m) + h_m);  // geopotential
    double hs = ScalarPart(h_geo);
    // Compared in geometric altitude: below -r0 the geopotential formula changes sign.
    if (ScalarPart(h_m) > kTopAltitude_m) {
      h_geo = T(kTopGeopotential_m);
      hs = kTopGeopotential_m;
    } else if (ScalarPart(h_m) < kBottomAltitude_m) {
      h_geo = T(kBottomGeopotential_m);
      hs = kBottomGeopotential_m;
    }
    int b = 0;
    while (b + 1 < kLayers && hs >= kBaseGeopotential_m[b + 1]) ++b;
    const double tb = us_base_temperature_K[b], pb = us_base_pressure_pa[b];
    const double lapse = kLapse_K_m[b];
    const T dh = h_geo - T(kBaseGeopotential_m[b]);
    const double gmr = kG0_m_s2 * kMolarMass_kg_kmol / kGasConstant_J_kmol_K;
    if (lapse == 0.0) {
      *temperature_K = T(tb);
      *pressure_pa = T(pb) * exp(-T(gmr / tb) * dh);
    } else {
      *temperature_K = T(tb) + T(lapse) * dh;
      *pressure_pa = T(pb) * pow(T(tb) / *temperature_K, T(gmr / lapse));
    }
  }

 private:
  /// int_a^b rho(h) g(h) dh for a <= b in one table interval (or beyond its ends,
  /// where the density is held).
  template <typename T>
  T HydrostaticIntegral(const T& a, const T& b) const {
    static constexpr double kX[5] = {0.0, -0.5384693101056831, 0.5384693101056831,
                                     -0.9061798459386640, 0.9061798459386640};
    static constexpr double kW[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                     0.2369268850561891, 0.2369268850561891};
    const int pieces = 1 + static_cast<int>(std::fabs(ScalarPart(b) - ScalarPart(a)) / 2000.0);
    const T width = (b - a) / T(pieces);
    T sum = T(0.0);
    for (int k = 0; k < pieces; ++k) {
      const T mid = a + width * (T(k) + T(0.5));
      for (int j = 0; j < 5; ++j) {
        const T h = mid + T(0.5 * kX[j]) * width;
        sum += T(kW[j]) * exp(HermiteEvaluate(table_altitude_m, table_log_density.data(), h)) *
               HydrostaticGravity(h);
      }
    }
    return sum * T(0.5) * width;
  }

  template <typename T>
  T TableHydrostaticPressure(const T& h_m) const {
    const std::vector<double>& z = table_altitude_m;
    const double hs = ScalarPart(h_m);
    if (table_node_pressure_pa.size() != z.size() || z.empty()) return T(std::nan(""));
    if (hs <= z.front()) return T(table_node_pressure_pa.front());
    if (hs >= z.back()) return T(table_node_pressure_pa.back());
    const std::size_t i = HermiteInterval(z, hs);
    return T(table_node_pressure_pa[i]) - HydrostaticIntegral(T(z[i]), h_m);
  }

  template <typename T>
  AtmosphereSample<T> EvaluateUs1976(const T& h_m) const {
    using namespace us1976;
    T p, temp;
    Us1976State(h_m, &p, &temp);
    const double r_specific = kGasConstant_J_kmol_K / kMolarMass_kg_kmol;
    return {p / (T(r_specific) * temp), sqrt(T(kGamma * r_specific) * temp)};
  }
};

inline Atmosphere Atmosphere::Us1976() {
  using namespace us1976;
  Atmosphere m;
  m.model = Model::kUs1976;
  const double gmr = kG0_m_s2 * kMolarMass_kg_kmol / kGasConstant_J_kmol_K;
  double t = 288.15, p = 101325.0;
  for (int b = 0; b < kLayers; ++b) {
    m.us_base_temperature_K[b] = t;
    m.us_base_pressure_pa[b] = p;
    const double dh = kBaseGeopotential_m[b + 1] - kBaseGeopotential_m[b];
    const double lapse = kLapse_K_m[b];
    if (lapse == 0.0) {
      p *= std::exp(-gmr * dh / t);
    } else {
      const double t_top = t + lapse * dh;
      p *= std::pow(t / t_top, gmr / lapse);
      t = t_top;
    }
  }
  return m;
}

inline Atmosphere Atmosphere::Table(const std::vector<double>& h_m, const std::vector<double>& rho,
                                    const std::vector<double>& a) {
  Atmosphere m;
  m.model = Model::kTable;
  m.table_altitude_m = h_m;
  for (double r : rho) m.table_log_density.push_back(r > 0.0 ? std::log(r) : std::nan(""));
  m.table_speed_of_sound_m_s = a;
  m.base_pressure_pa = std::nan("");
  m.FillHydrostaticPressure();
  return m;
}

inline Atmosphere Atmosphere::Table(const std::vector<double>& h_m, const std::vector<double>& rho,
                                    const std::vector<double>& a, const std::vector<double>& p_pa,
                                    double first_row_pressure_pa) {
  Atmosphere m = Table(h_m, rho, a);
  for (double p : p_pa) m.table_log_pressure.push_back(p > 0.0 ? std::log(p) : std::nan(""));
  m.base_pressure_pa = first_row_pressure_pa;
  m.table_node_pressure_pa.clear();
  if (p_pa.empty()) m.FillHydrostaticPressure();
  return m;
}

inline void Atmosphere::FillHydrostaticPressure() {
  table_node_pressure_pa.clear();
  const std::size_t n = table_altitude_m.size();
  if (n == 0 || table_log_density.size() != n || table_speed_of_sound_m_s.size() != n) return;
  double p = base_pressure_pa;
  if (std::isnan(p))  // the ideal gas law on the first row: a^2 = gamma p / rho
    p = std::exp(table_log_density[0]) * table_speed_of_sound_m_s[0] * table_speed_of_sound_m_s[0] /
        us1976::kGamma;
  table_node_pressure_pa.push_back(p);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    p -= HydrostaticIntegral(table_altitude_m[i], table_altitude_m[i + 1]);
    table_node_pressure_pa.push_back(p);
  }
}

inline bool Atmosphere::IsValid(std::string* error) const {
  auto fail = [&](const char* msg) {
    if (error) *error = msg;
    return false;
  };
  switch (model) {
    case Model::kConstant:
    case Model::kExponential:
      if (!(density_kg_m3 > 0.0)) return fail("density must be positive");
      if (!(speed_of_sound_m_s > 0.0)) return fail("speed of sound must be positive");
      if (model == Model::kExponential && !(scale_height_m > 0.0))
        return fail("scale height must be positive");
      if (!(base_pressure_pa > 0.0) || !std::isfinite(base_pressure_pa))
        return fail("base pressure must be positive");
      return true;
    case Model::kTable: {
      const auto n = table_altitude_m.size();
      if (n < 2) return fail("an atmosphere table needs at least 2 rows");
      if (table_log_density.size() != n || table_speed_of_sound_m_s.size() != n)
        return fail("atmosphere table columns differ in length");
      for (std::size_t i = 0; i < n; ++i) {
        if (i > 0 && !(table_altitude_m[i] > table_altitude_m[i - 1]))
          return fail("atmosphere table altitudes are not strictly increasing");
        if (!std::isfinite(table_log_density[i])) return fail("density must be positive");
        if (!(table_speed_of_sound_m_s[i] > 0.0)) return fail("speed of sound must be positive");
      }
      if (!table_log_pressure.empty()) {
        if (table_log_pressure.size() != n)
          return fail("atmosphere table columns differ in length");
        for (double lp : table_log_pressure)
          if (!std::isfinite(lp)) return fail("pressure must be positive");
      } else if (!(base_pressure_pa > 0.0) && !std::isnan(base_pressure_pa)) {
        return fail("base pressure must be positive");
      }
      return true;
    }
    case Model::kUs1976:
      return true;
  }
  return true;
}

}  // namespace aerofit::dynamics

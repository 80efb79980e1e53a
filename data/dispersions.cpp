#include "aerofit/data/dispersions.hpp"

#include <optional>
#include <string>
#include <vector>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data {
namespace {

constexpr const char* kPositiveSigma = "must be a positive 1-sigma";

std::vector<std::string> Concat(std::initializer_list<std::vector<std::string>> lists) {
  std::vector<std::string> all;
  for (const auto& l : lists) all.insert(all.end(), l.begin(), l.end());
  return all;
}

// One sigma: finite (YamlMap::Number) and > 0.
double ReadSigma(const YamlMap& m, const std::string& key, double scale) {
  const double v = m.Number(key);
  if (!(v > 0.0)) m.Fail(key, std::string(kPositiveSigma) + ", got " + FormatExact(v));
  return v * scale;
}

// A relative 1-sigma (0.02 for 2 %), 0 when absent. Below kMaxRelativeSigma: a scale
// factor 1 + sigma z must stay positive in every draw (0.2 puts a non-positive one
// 5 sigma out, once in 3.5 million draws), and 2 is a percentage written as one.
constexpr double kMaxRelativeSigma = 0.2;
double RelativeSigma(const YamlMap& m, const std::string& key) {
  if (!m.Has(key)) return 0.0;
  const double v = ReadSigma(m, key, 1.0);
  if (v > kMaxRelativeSigma)
    m.Fail(key, "a relative 1-sigma (0.02 for 2 %) of at most " + FormatExact(kMaxRelativeSigma) +
                    ", got " + FormatExact(v));
  return v;
}

// `key` as one sigma for every axis (finite, > 0) or a list of exactly 3 (each finite
// and >= 0, at least one > 0), times `scale` (kRadPerDeg for a _deg key). `axes` names
// the components for messages: "x, y, z".
std::array<double, 3> ReadAxes(const YamlMap& m, const std::string& key, double scale,
                               const char* axes) {
  const YAML::Node node = m.node()[key];  // m.node() is const: nothing is inserted
  if (node.IsScalar()) {
    const double v = ReadSigma(m, key, scale);
    return {v, v, v};
  }
  const std::string expected =
      std::string("expected a positive 1-sigma for every axis or a list of 3 [") + axes + "]";
  if (!node.IsSequence())
    m.Fail(key, expected + (node.IsMap() ? ", got a mapping" : ", got nothing"));
  const NumberList list = m.Numbers(key);  // each finite, named key[i] otherwise
  if (list.values.size() != 3)
    m.Fail(key, expected + ", got " + std::to_string(list.values.size()) + " number" +
                    (list.values.size() == 1 ? "" : "s"));
  std::array<double, 3> sigma{};
  bool any = false;
  for (int i = 0; i < 3; ++i) {
    if (list.values[i] < 0.0)
      throw InputError(m.file(), list.lines[i], m.KeyPath(key) + "[" + std::to_string(i) + "]",
                       "a 1-sigma must not be negative, got " + FormatExact(list.values[i]));
    any = any || list.values[i] > 0.0;
    sigma[i] = list.values[i] * scale;
  }
  if (!any)
    m.Fail(key,
           "every component is 0, which disperses nothing: give at least one positive "
           "1-sigma, or leave the key out");
  return sigma;
}

// BASE_deg or BASE_rad (not both, as YamlMap::OptionalAngleRad), or the _deg_s/_rad_s
// pair, in radians; degrees are converted here. Absent: all 0.
std::array<double, 3> ReadAxesInUnits(const YamlMap& m, const std::string& deg_key,
                                      const std::string& rad_key, const char* axes) {
  if (m.Has(deg_key) && m.Has(rad_key))
    m.Fail(rad_key, "give " + deg_key + " or " + rad_key + ", not both");
  if (m.Has(deg_key)) return ReadAxes(m, deg_key, kRadPerDeg, axes);
  if (m.Has(rad_key)) return ReadAxes(m, rad_key, 1.0, axes);
  return {};
}

std::array<double, 3> OptionalAxes(const YamlMap& m, const std::string& key, const char* axes) {
  return m.Has(key) ? ReadAxes(m, key, 1.0, axes) : std::array<double, 3>{};
}

void ReadInitialState(const YamlMap& m, Dispersions* d) {
  m.CheckKeys(Concat({{"position_m", "velocity_m_s"}, RateKeys("rates"), AngleKeys("attitude")}));
  d->position_m = OptionalAxes(m, "position_m", "x, y, z");
  d->velocity_body_m_s = OptionalAxes(m, "velocity_m_s", "u, v, w");
  d->rates_rad_s = ReadAxesInUnits(m, "rates_deg_s", "rates_rad_s", "p, q, r");
  d->attitude_rad = ReadAxesInUnits(m, "attitude_deg", "attitude_rad", "x, y, z");
}

void ReadWind(const YamlMap& m, Dispersions* d) {
  const char* const keys[] = {"north_m_s", "east_m_s", "down_m_s"};
  m.CheckKeys({keys[0], keys[1], keys[2]});
  for (int i = 0; i < 3; ++i)
    if (m.Has(keys[i])) d->wind_ned_m_s[i] = ReadSigma(m, keys[i], 1.0);
}

bool AnyNonZero(const std::array<double, 3>& a) {
  return a[0] != 0.0 || a[1] != 0.0 || a[2] != 0.0;
}

}  // namespace

bool Dispersions::Any() const {
  return aero_from_fit || AnyNonZero(position_m) || AnyNonZero(velocity_body_m_s) ||
         AnyNonZero(rates_rad_s) || AnyNonZero(attitude_rad) || density_relative != 0.0 ||
         mass_relative != 0.0 || inertia_relative != 0.0 || AnyNonZero(centre_of_mass_m) ||
         AnyNonZero(wind_ned_m_s);
}

Dispersions ReadDispersions(const YamlMap& root) {
  Dispersions d;
  const std::optional<YamlMap> m = root.OptionalMap("dispersions");
  if (!m) return d;  // given = false, line = 0
  d.given = true;
  d.line = m->line();
  m->CheckKeys({"aero", "initial_state", "density_relative", "mass_relative", "inertia_relative",
                "centre_of_mass_m", "wind"});
  if (m->Has("aero"))
    d.aero_from_fit = m->Choice<bool>("aero", {{"fitted", true}, {"none", false}});
  if (const std::optional<YamlMap> s = m->OptionalMap("initial_state")) ReadInitialState(*s, &d);
  d.density_relative = RelativeSigma(*m, "density_relative");
  d.mass_relative = RelativeSigma(*m, "mass_relative");
  d.inertia_relative = RelativeSigma(*m, "inertia_relative");
  d.centre_of_mass_m = OptionalAxes(*m, "centre_of_mass_m", "xi, eta, zeta");
  if (const std::optional<YamlMap> w = m->OptionalMap("wind")) ReadWind(*w, &d);
  return d;
}

}  // namespace aerofit::data

#include "data/key_suggestion.hpp"

#include <algorithm>

namespace aerofit::data {
namespace {

// Unit suffixes used in key names, longest first so "kg_m2" wins over "m2".
constexpr std::string_view kUnitSuffixes[] = {"kg_m2", "kg_m3", "deg_s", "rad_s", "m_s2",
                                              "mach",  "m_s",   "deg",   "rad",   "m2",
                                              "kg",    "pa",    "s",     "m"};

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string JoinOr(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += (i + 1 == names.size()) ? " or " : ", ";
    s += names[i];
  }
  return s;
}

}  // namespace

std::string_view StripUnitSuffix(std::string_view key) {
  for (std::string_view unit : kUnitSuffixes) {
    if (key.size() > unit.size() + 1 && key.ends_with(unit) &&
        key[key.size() - unit.size() - 1] == '_')
      return key.substr(0, key.size() - unit.size() - 1);
  }
  return key;
}

std::string UnknownKeyMessage(std::string_view key, const std::vector<std::string>& allowed) {
  // A bare quantity name whose keys carry units: "mass" for mass_kg.
  std::vector<std::string> with_unit;
  for (const std::string& a : allowed)
    if (StripUnitSuffix(a) != a && StripUnitSuffix(a) == key) with_unit.push_back(a);
  if (!with_unit.empty()) return "a unit is required, use " + JoinOr(with_unit);

  // A near miss: a typo or a slightly different unit ("mass_g" for mass_kg).
  std::string nearest;
  std::size_t best = std::string::npos;
  for (const std::string& a : allowed) {
    const std::size_t d = EditDistance(key, a);
    if (d < best) {
      best = d;
      nearest = a;
    }
  }
  if (best <= 2 && best < key.size()) return "unknown key, did you mean " + nearest + "?";

  // The right quantity in a unit that is not accepted ("ixx_slug_ft2").
  std::vector<std::string> same_quantity;
  for (const std::string& a : allowed) {
    const std::string_view base = StripUnitSuffix(a);
    if (base != a && key.size() > base.size() + 1 && key.starts_with(base) &&
        key[base.size()] == '_')
      same_quantity.push_back(a);
  }
  if (!same_quantity.empty()) return "unit not accepted here, use " + JoinOr(same_quantity);

  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
  return "unknown key; allowed here: " + list;
}

}  // namespace aerofit::data

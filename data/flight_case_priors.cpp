#include "data/flight_case_priors.hpp"

#include <cmath>
#include <map>

#include "aerofit/data/input_error.hpp"

namespace aerofit::data {

std::string SiParameterName(const std::string& name, double* to_si) {
  // Degrees at the file boundary, radians inside: the one unit pair a parameter name
  // carries that is not SI.
  static const std::pair<std::string, std::string> kUnits[] = {{"_deg_s", "_rad_s"},
                                                               {"_deg", "_rad"}};
  *to_si = 1.0;
  for (const auto& [deg, rad] : kUnits)
    if (name.size() > deg.size() && name.ends_with(deg)) {
      *to_si = M_PI / 180.0;
      return name.substr(0, name.size() - deg.size()) + rad;
    }
  return name;
}

void ReadFlightCasePriors(const YamlMap& root, FlightCase* c) {
  if (!root.Has("priors")) return;
  const YAML::Node list = root.node()["priors"];
  if (!list.IsSequence())
    root.Fail("priors",
              "expected a list of {parameter: NAME, value: V, sigma: S} or "
              "{parameter: NAME, held: V}");
  std::map<std::string, int> first_line;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlMap item(root.file(), list[i], "priors[" + std::to_string(i) + "]",
                       root.LineOf("priors"));
    item.CheckKeys({"parameter", "value", "sigma", "held"});
    ParameterPriorSpec p;
    p.line = item.line();
    p.given_name = item.String("parameter");
    p.name = SiParameterName(p.given_name, &p.to_si);
    if (item.Has("held")) {
      for (const char* k : {"value", "sigma"})
        if (item.Has(k))
          item.Fail(k,
                    "give held: V (the parameter fixed at V) or value and sigma (a prior), "
                    "not both");
      p.held = true;
      p.value = item.Number("held") * p.to_si;
    } else {
      if (!item.Has("value"))
        item.Fail("value", "missing: give value and sigma (a prior), or held: V");
      if (!item.Has("sigma"))
        item.Fail("sigma", "missing: a prior needs its 1-sigma (or give held: V to fix it)");
      p.value = item.Number("value") * p.to_si;
      const double s = item.Number("sigma");
      if (!(std::isfinite(s) && s > 0.0))
        item.Fail("sigma",
                  "must be positive (the prior's 1-sigma, in the unit the parameter's "
                  "name carries); to fix the parameter give held: V");
      p.sigma = s * p.to_si;
    }
    const auto [it, inserted] = first_line.emplace(p.name, item.KeyLine("parameter"));
    if (!inserted)
      item.Fail("parameter", p.given_name + " given twice (first at line " +
                                 std::to_string(it->second) + "): one hold or prior each");
    c->priors.push_back(std::move(p));
  }
}

}  // namespace aerofit::data

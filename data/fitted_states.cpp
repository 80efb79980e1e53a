#include "aerofit/data/fitted_states.hpp"

#include <algorithm>
#include <cmath>

#include "aerofit/data/numbers.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data {

namespace {

// The fitted state's t0 must be the shot's first station time (both written
// exactly; this allows for data files rewritten with rounded times), s.
constexpr double kTimeTolerance_s = 1e-9;
// The Euler parameters are printed exactly; more than this off unit norm is not a
// fitted state, rather a hand edit gone wrong.
constexpr double kQuaternionNormTolerance = 1e-6;

std::string List(const dynamics::QuaternionState<double>& x, int from, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) {
    if (i) s.append(", ");
    s.append(FormatExact(x[from + i]));
  }
  return s + "]";
}

std::vector<double> Vector(const YamlMap& m, const char* key, std::size_t n) {
  const NumberList list = m.Numbers(key);
  if (list.values.size() != n)
    m.Fail(key,
           "expected " + std::to_string(n) + " numbers, got " + std::to_string(list.values.size()));
  return list.values;
}

}  // namespace

std::string FittedStatesYaml(const std::string& case_name,
                             const std::vector<FittedShotState>& shots) {
  std::string y =
      "# The fitted initial state of each shot (written by aerofit fit, read by aerofit\n"
      "# replay), at the shot's first station t0_s: planet-frame position (Z down), body\n"
      "# velocity, body rates, Euler parameters e1, e2, e3, e4 (e4 the scalar part).\n"
      "format: aerofit-fitted-states\n"
      "version: 1\n"
      "case: \"";
  y.append(case_name).append("\"\nshots:\n");
  for (const FittedShotState& s : shots) {
    y.append("  - id: \"").append(s.id).append("\"\n");
    y.append("    t0_s: ").append(FormatExact(s.t0_s)).append("\n");
    y.append("    position_m: ").append(List(s.x, 0, 3)).append("\n");
    y.append("    velocity_body_m_s: ").append(List(s.x, 3, 3)).append("\n");
    y.append("    rates_rad_s: ").append(List(s.x, 6, 3)).append("\n");
    y.append("    quaternion: ").append(List(s.x, 9, 4)).append("\n");
  }
  return y;
}

std::map<std::string, FittedShotState> ReadFittedStates(const std::string& path, const FitCase& c) {
  const YamlMap root(path, LoadYamlFile(path), "", 1);
  root.CheckKeys({"format", "version", "case", "shots"});
  if (root.String("format") != "aerofit-fitted-states")
    root.Fail("format", "expected aerofit-fitted-states (the fitted_states.yaml of aerofit fit)");
  if (root.Integer("version", 1) != 1) root.Fail("version", "only version 1 is known");
  if (!root.Has("shots")) root.Fail("shots", "missing (required)");
  const YAML::Node list = root.node()["shots"];
  if (!list.IsSequence()) root.Fail("shots", "expected a list of shots");
  std::map<std::string, FittedShotState> states;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlMap item(path, list[i], "shots[" + std::to_string(i) + "]", root.LineOf("shots"));
    item.CheckKeys({"id", "t0_s", "position_m", "velocity_body_m_s", "rates_rad_s", "quaternion"});
    const std::string id = item.String("id");
    const auto shot =
        std::find_if(c.shots.begin(), c.shots.end(), [&](const FitShot& s) { return s.id == id; });
    if (shot == c.shots.end())
      item.Fail("id", "shot " + id + " is not a shot of the fit case " + c.path);
    if (states.count(id)) item.Fail("id", "shot " + id + " is repeated");
    FittedShotState st;
    st.id = id;
    const double t0_s = item.Number("t0_s");
    const double t_first = shot->data.stations.front().t_s;
    if (!(std::abs(t0_s - t_first) <= kTimeTolerance_s))
      item.Fail("t0_s", "is not the time of shot " + id + "'s first station in " + shot->data.file +
                            " (" + FormatExact(t_first) + " s): the data changed since the fit");
    st.t0_s = t_first;  // so that the first station is sampled at the start
    const std::vector<double> pos = Vector(item, "position_m", 3);
    const std::vector<double> vel = Vector(item, "velocity_body_m_s", 3);
    const std::vector<double> rate = Vector(item, "rates_rad_s", 3);
    const std::vector<double> q = Vector(item, "quaternion", 4);
    for (int k = 0; k < 3; ++k) {
      st.x[k] = pos[k];
      st.x[3 + k] = vel[k];
      st.x[6 + k] = rate[k];
    }
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance))
      item.Fail("quaternion", "the Euler parameters must have unit norm, got " + FormatG(norm, 10));
    for (int k = 0; k < 4; ++k) st.x[9 + k] = q[k] / norm;
    states.emplace(id, st);
  }
  for (const FitShot& s : c.shots)
    if (!states.count(s.id))
      root.Fail("shots", "no fitted state for shot " + s.id + " of the fit case " + c.path);
  return states;
}

}  // namespace aerofit::data

#include "aerofit/data/fit_case.hpp"

#include <algorithm>
#include <cctype>
#include <map>

#include "aerofit/data/dispersions.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/case_sections.hpp"
#include "data/fit_case_sections.hpp"
#include "data/settings_names.hpp"
#include "data/text_file.hpp"

namespace aerofit::data {
namespace {

// Loss scale when the case gives none, in sigmas.
constexpr double kDefaultLossScale = 3.0;
// More than this is a typing mistake.
constexpr long kMaxIterations = 1'000'000;
constexpr long kMaxGuessStations = 1000;
// Per shot, the initial state's free parameters on the manifold.
constexpr int kStateParametersPerShot = 12;

std::vector<std::string> Concat(std::initializer_list<std::vector<std::string>> lists) {
  std::vector<std::string> all;
  for (const auto& l : lists) all.insert(all.end(), l.begin(), l.end());
  return all;
}

void ReadSigmas(const YamlMap& root, FitCase* c) {
  c->sigmas_nominal = root.Bool("sigmas_nominal", true);
  const std::optional<YamlMap> m = root.OptionalMap("sigmas");
  if (!m) return;
  m->CheckKeys(Concat({{"position_m"}, AngleKeys("phi"), AngleKeys("theta"), AngleKeys("psi")}));
  if (m->Has("position_m")) {
    c->default_sigma[0] = m->Number("position_m");
    if (!(c->default_sigma[0] > 0.0)) m->Fail("position_m", "must be positive");
  }
  const char* const angles[] = {"phi", "theta", "psi"};
  for (int k = 0; k < 3; ++k) {
    const std::optional<double> v = m->OptionalAngleRad(angles[k]);
    if (!v) continue;
    if (!(*v > 0.0))
      m->Fail(std::string(angles[k]) + (m->Has(std::string(angles[k]) + "_deg") ? "_deg" : "_rad"),
              "must be positive");
    c->default_sigma[k + 1] = *v;
  }
}

void ReadLoss(const YamlMap& root, FitCase* c) {
  c->loss = "none";
  c->loss_scale = 0.0;
  const std::optional<YamlMap> m = root.OptionalMap("loss");
  if (!m) return;
  m->CheckKeys({"type", "scale"});
  c->loss =
      m->Choice<std::string>("type", {{"none", "none"}, {"huber", "huber"}, {"cauchy", "cauchy"}});
  if (c->loss == "none") {
    if (m->Has("scale")) m->Fail("scale", "loss type none has no scale");
    return;
  }
  c->loss_scale = m->NumberOr("scale", kDefaultLossScale);
  if (!(c->loss_scale > 0.0)) m->Fail("scale", "must be positive (in units of sigma)");
}

// More measured values than parameters, over the whole fit.
// Every group (or, without groups, the whole case) is one multiple fit: it needs more
// measured values than its parameters. A group that has too few is named, with the
// terms it cannot determine.
void CheckGroups(const YamlMap& root, const FitCase& c) {
  const bool grouped = std::any_of(c.shots.begin(), c.shots.end(),
                                   [](const FitShot& s) { return !s.group.empty(); });
  if (!grouped) return;
  std::map<std::string, std::pair<long, long>> groups;  // name -> (shots, values)
  for (const FitShot& s : c.shots) {
    if (s.group.empty())
      throw InputError(root.file(), s.line, "shots.group",
                       "shot " + s.id +
                           " has no group; when any shot names a group, every "
                           "shot does (each group is its own multiple fit)");
    auto& g = groups[s.group];
    ++g.first;
    for (const RangeStation& st : s.data.stations)
      for (bool p : st.present) g.second += p ? 1 : 0;
  }
  long terms = 0;
  std::string names;
  for (const FreeCoefficientSpec& f : c.free)
    for (int t : f.terms) {
      ++terms;
      names += (names.empty() ? "" : ", ") + f.coefficient + "[" + std::to_string(t) + "]";
    }
  for (const auto& [name, g] : groups) {
    const long parameters = terms + kStateParametersPerShot * g.first;
    if (g.second <= parameters) {
      // name captured by name: clang 14 (the fuzzing build) cannot capture a
      // structured binding implicitly
      const auto first = std::find_if(c.shots.begin(), c.shots.end(),
                                      [&name = name](const FitShot& s) { return s.group == name; });
      throw InputError(root.file(), first->group_line, "shots.group",
                       "group " + name + " has " + std::to_string(g.first) + " shot" +
                           (g.first == 1 ? "" : "s") + " with " + std::to_string(g.second) +
                           " measured values, too few to determine its " + std::to_string(terms) +
                           " free terms (" + names + ") and " +
                           std::to_string(kStateParametersPerShot * g.first) +
                           " initial-state parameters");
    }
  }
}

void CheckDegreesOfFreedom(const YamlMap& root, const FitCase& c) {
  long terms = 0, measured = 0;
  for (const FreeCoefficientSpec& f : c.free) terms += static_cast<long>(f.terms.size());
  for (const FitShot& s : c.shots)
    for (const RangeStation& st : s.data.stations)
      for (bool p : st.present) measured += p ? 1 : 0;
  const long parameters = terms + kStateParametersPerShot * static_cast<long>(c.shots.size());
  if (measured <= parameters)
    root.Fail(root.Has("free") ? "free" : "shots",
              "the fit has " + std::to_string(parameters) + " parameters (" +
                  std::to_string(terms) + " free coefficient terms and " +
                  std::to_string(kStateParametersPerShot) + " per shot for its initial state) " +
                  "but the shots hold only " + std::to_string(measured) +
                  " measured values; it needs more values than parameters");
}

}  // namespace

namespace fit_case_sections {

void ReadFitSettings(const YamlMap& m, FitSettings* s) {
  m.CheckKeys({"integrator", "relative_tolerance", "absolute_tolerance", "fixed_step_s",
               "max_step_s", "max_steps", "max_iterations", "function_tolerance",
               "gradient_tolerance", "parameter_tolerance", "attitude_initial_guess_stations",
               "jacobian_relative_tolerance", "initial_state", "start_from_linear_theory",
               "threads", "trust_region", "integration_frame"});
  dynamics::SimulationSettings& sim = s->simulation;
  if (m.Has("integrator")) {
    sim.integrator = m.Choice("integrator", IntegratorNames());
    if (sim.integrator == dynamics::IntegratorKind::kIdas)
      m.Fail("integrator",
             "idas integrates the implicit formulation, which a fit does not use; a fit "
             "integrates with dop853 (its Jacobians are differentiated through it): write "
             "integrator: dop853 or leave it out");
  }
  auto positive = [&](const char* key, double* value) {
    *value = m.NumberOr(key, *value);
    if (!(*value > 0.0)) m.Fail(key, "must be positive");
  };
  auto non_negative = [&](const char* key, double* value) {
    *value = m.NumberOr(key, *value);
    if (*value < 0.0) m.Fail(key, "must not be negative");
  };
  case_sections::ReadTolerances(m, &sim.relative_tolerance, &sim.absolute_tolerance);
  positive("fixed_step_s", &sim.fixed_step_s);
  positive("max_step_s", &sim.max_step_s);
  sim.max_steps = case_sections::ReadMaxSteps(m, sim.max_steps);
  std::string error;
  if (!sim.IsValid(&error)) throw InputError(m.file(), m.line(), m.path(), error);

  const long iterations = m.Integer("max_iterations", s->max_iterations);
  if (iterations <= 0 || iterations > kMaxIterations)
    m.Fail("max_iterations", "must be from 1 to " + std::to_string(kMaxIterations));
  s->max_iterations = static_cast<int>(iterations);
  non_negative("function_tolerance", &s->function_tolerance);
  non_negative("gradient_tolerance", &s->gradient_tolerance);
  non_negative("parameter_tolerance", &s->parameter_tolerance);
  non_negative("jacobian_relative_tolerance", &s->jacobian_relative_tolerance);
  const long guess =
      m.Integer("attitude_initial_guess_stations", s->attitude_initial_guess_stations);
  if (guess < 2 || guess > kMaxGuessStations)
    m.Fail("attitude_initial_guess_stations",
           "must be from 2 to " + std::to_string(kMaxGuessStations));
  s->attitude_initial_guess_stations = static_cast<int>(guess);
  if (m.Has("initial_state")) {
    const std::string v = m.String("initial_state");
    if (v != "linear_theory" && v != "quadratic")
      m.Fail("initial_state", "expected linear_theory (the default) or quadratic");
    s->initial_state_from_linear_theory = v == "linear_theory";
  }
  s->start_from_linear_theory = m.Bool("start_from_linear_theory", s->start_from_linear_theory);
  if (s->start_from_linear_theory && !s->initial_state_from_linear_theory)
    m.Fail("start_from_linear_theory", "needs initial_state: linear_theory");
  const long threads = m.Integer("threads", s->threads);
  if (threads < 0 || threads > 1024) m.Fail("threads", "must be from 0 (every core) to 1024");
  s->threads = static_cast<int>(threads);
  if (m.Has("trust_region")) {
    s->trust_region = m.String("trust_region");
    if (s->trust_region != "levenberg_marquardt" && s->trust_region != "dogleg")
      m.Fail("trust_region", "expected levenberg_marquardt or dogleg");
  }
  if (m.Has("integration_frame")) {
    const std::string v = m.String("integration_frame");
    if (v == "auto")
      s->integration_frame = dynamics::IntegrationFrame::kAuto;
    else if (v == "body")
      s->integration_frame = dynamics::IntegrationFrame::kBody;
    else if (v == "non_rolling")
      s->integration_frame = dynamics::IntegrationFrame::kNonRolling;
    else
      m.Fail("integration_frame", "expected auto, body or non_rolling");
  }
}

}  // namespace fit_case_sections

FitCase ReadFitCase(const std::string& path) {
  const YamlMap root(path, LoadYamlFile(path), "", 1);
  case_sections::CheckCaseKind(root, case_sections::CaseKind::kFit);
  root.CheckKeys({"name", "description", "vehicle", "environment", "aero", "free",
                  "tie_yaw_to_pitch", "sigmas", "sigmas_nominal", "loss", "settings", "shots",
                  "dispersions", "spin"});
  FitCase c;
  c.path = path;
  case_sections::ReadNameAndDescription(root, &c.name, &c.description);

  const YamlMap vehicle = root.Map("vehicle");
  case_sections::ReadVehicle(vehicle, &c.model);
  case_sections::ReadEnvironment(root.Map("environment"), &c.model);

  case_sections::ReadCaseAeroDatabase(root, vehicle, path, &c.model, &c.aero_database_path,
                                      &c.aero_metadata);

  fit_case_sections::ReadFree(root, &c);
  ReadSigmas(root, &c);
  ReadLoss(root, &c);
  const std::optional<YamlMap> settings = root.OptionalMap("settings");
  fit_case_sections::ReadFitSettings(
      settings ? *settings : YamlMap(path, YAML::Node(), "settings", 0), &c.settings);
  std::string error;
  if (!c.model.IsValid(&error)) throw InputError(path, 0, "", error);  // a safety net
  if (const std::optional<YamlMap> spin = root.OptionalMap("spin")) {
    std::string direction;
    c.spin = fit_case_sections::ReadSpin(*spin, c.model.aero.reference_length_m, &direction);
  }
  fit_case_sections::ReadShots(root, &c);
  CheckDegreesOfFreedom(root, c);
  CheckGroups(root, c);
  c.dispersions = ReadDispersions(root);
  return c;
}

}  // namespace aerofit::data

// The output and settings blocks of a case file: what to sample, and how to
// integrate.
#include <cmath>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/case_sections.hpp"
#include "data/settings_names.hpp"

namespace aerofit::data::case_sections {
namespace {

// More samples than this is a mistake in dt_s, not a plan.
constexpr double kMaxSamples = 1e7;

void CheckIncreasing(const YamlMap& m, const std::string& key, const NumberList& list) {
  for (std::size_t i = 1; i < list.values.size(); ++i)
    if (!(list.values[i] > list.values[i - 1]))
      throw InputError(m.file(), list.lines[i], m.KeyPath(key) + "[" + std::to_string(i) + "]",
                       "must be strictly increasing: " + FormatExact(list.values[i]) + " follows " +
                           FormatExact(list.values[i - 1]));
}

}  // namespace

void ReadOutput(const YamlMap& m, CaseFile* c) {
  m.CheckKeys({"t_end_s", "dt_s", "times_s", "stations_x_m", "stop_at_ground",
               "stop_after_last_station", "renormalise_quaternion"});
  dynamics::OutputPlan& plan = c->plan;
  plan.t_end_s = m.Number("t_end_s");
  if (!(plan.t_end_s > c->t0_s))
    m.Fail("t_end_s", "must be after the initial time t0_s = " + FormatExact(c->t0_s));
  const int given = m.Has("dt_s") + m.Has("times_s") + m.Has("stations_x_m");
  if (given != 1)
    throw InputError(m.file(), m.line(), m.path(),
                     "give exactly one of dt_s, times_s or stations_x_m");
  if (m.Has("dt_s")) {
    const double dt = m.Number("dt_s");
    if (!(dt > 0.0)) m.Fail("dt_s", "must be positive");
    const double span = plan.t_end_s - c->t0_s;
    if (span / dt > kMaxSamples) m.Fail("dt_s", "gives more than 1e7 samples");
    // i * dt rather than a running sum, so that 0.1 s steps land on 0.1 * i; the
    // last sample is kept if it is within round-off of t_end.
    const long n = static_cast<long>(std::floor(span / dt * (1.0 + 1e-12) + 1e-9));
    for (long i = 0; i <= n; ++i)
      plan.times_s.push_back(std::min(c->t0_s + static_cast<double>(i) * dt, plan.t_end_s));
  } else if (m.Has("times_s")) {
    const NumberList t = m.Numbers("times_s");
    if (t.values.empty()) m.Fail("times_s", "must not be empty");
    CheckIncreasing(m, "times_s", t);
    for (std::size_t i = 0; i < t.values.size(); ++i)
      if (t.values[i] < c->t0_s || t.values[i] > plan.t_end_s)
        throw InputError(m.file(), t.lines[i], m.KeyPath("times_s") + "[" + std::to_string(i) + "]",
                         "must lie within [t0_s, t_end_s]");
    plan.times_s = t.values;
  } else {
    const NumberList x = m.Numbers("stations_x_m");
    if (x.values.empty()) m.Fail("stations_x_m", "must not be empty");
    CheckIncreasing(m, "stations_x_m", x);
    plan.stations_x_m = x.values;
  }
  plan.stop_at_ground = m.Bool("stop_at_ground", true);
  plan.stop_after_last_station = m.Bool("stop_after_last_station", false);
  if (plan.stop_after_last_station && plan.stations_x_m.empty())
    m.Fail("stop_after_last_station", "needs stations_x_m");
  plan.renormalise_quaternion = m.Bool("renormalise_quaternion", true);
}

void ReadSettings(const YamlMap& m, dynamics::SimulationSettings* s) {
  m.CheckKeys({"attitude", "formulation", "integrator", "relative_tolerance", "absolute_tolerance",
               "fixed_step_s", "max_step_s", "max_steps"});
  if (m.Has("attitude")) s->attitude = m.Choice("attitude", AttitudeNames());
  if (m.Has("formulation")) s->formulation = m.Choice("formulation", FormulationNames());
  if (m.Has("integrator")) s->integrator = m.Choice("integrator", IntegratorNames());
  auto positive = [&](const char* key, double* value) {
    *value = m.NumberOr(key, *value);
    if (!(*value > 0.0)) m.Fail(key, "must be positive");
  };
  ReadTolerances(m, &s->relative_tolerance, &s->absolute_tolerance);
  positive("fixed_step_s", &s->fixed_step_s);
  positive("max_step_s", &s->max_step_s);
  s->max_steps = ReadMaxSteps(m, s->max_steps);
  std::string error;
  if (!s->IsValid(&error)) throw InputError(m.file(), m.line(), m.path(), error);
}

void ReadTolerances(const YamlMap& m, double* relative, double* absolute) {
  constexpr double kMinRelative = 1e-15, kMaxRelative = 1e-3, kMaxAbsolute = 1e-3;
  *relative = m.NumberOr("relative_tolerance", *relative);
  if (!(*relative > 0.0)) m.Fail("relative_tolerance", "must be positive");
  if (*relative < kMinRelative || *relative > kMaxRelative)
    m.Fail("relative_tolerance",
           FormatExact(*relative) +
               " is out of range: from 1e-15 (a double's rounding is 2.2e-16) to 1e-3 (0.1 % "
               "of the state per step); 1e-10 is the default");
  *absolute = m.NumberOr("absolute_tolerance", *absolute);
  if (*absolute < 0.0) m.Fail("absolute_tolerance", "must not be negative");
  if (!(*absolute <= kMaxAbsolute))
    m.Fail("absolute_tolerance",
           FormatExact(*absolute) +
               " is too large: at most 1e-3 (the state holds a unit quaternion, whose error a "
               "larger one leaves unchecked); 1e-12 is the default");
}

void CheckNameLength(const YamlMap& m, const std::string& key, const std::string& name) {
  if (name.size() > kMaxNameBytes)
    m.Fail(key, std::to_string(name.size()) + " bytes long: at most " +
                    std::to_string(kMaxNameBytes) +
                    " (it names output files, and a file name is at most 255 bytes)");
}

long ReadMaxSteps(const YamlMap& m, long fallback) {
  if (const std::optional<double> v = m.OptionalNumber("max_steps"); v && *v > kMaxSteps)
    m.Fail("max_steps", FormatExact(*v) + " is too large: at most " + std::to_string(kMaxSteps) +
                            " steps (the default is 10000000)");
  const long n = m.Integer("max_steps", fallback);
  if (n <= 0) m.Fail("max_steps", "must be positive");
  return n;
}

}  // namespace aerofit::data::case_sections

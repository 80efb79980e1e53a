#include "aerofit/jobs/fit_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "aerofit/data/input_error.hpp"
#include "data/settings_names.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::jobs {
namespace {

// The `settings` mapping of the case file, for the line of a key (null when absent).
std::optional<data::YamlMap> SettingsMap(const data::FitCase& c) {
  const data::YamlMap root(c.path, data::LoadYamlFile(c.path), "", 1);
  return root.OptionalMap("settings");
}

void CheckIntegrator(const data::FitCase& c) {
  const dynamics::IntegratorKind kind = c.settings.simulation.integrator;
  if (kind == dynamics::IntegratorKind::kDop853) return;
  const std::string message =
      "a fit integrates with dop853 (its Jacobians are differentiated through that "
      "integrator), not " +
      data::NameOf(data::IntegratorNames(), kind) + "; write integrator: dop853 or leave it out";
  const std::optional<data::YamlMap> settings = SettingsMap(c);
  if (settings) settings->Fail("integrator", message);
  throw data::InputError(c.path, 0, "settings.integrator", message);  // not reached
}

}  // namespace

estimation::LossKind LossKindOf(const std::string& loss) {
  if (loss == "huber") return estimation::LossKind::kHuber;
  if (loss == "cauchy") return estimation::LossKind::kCauchy;
  return estimation::LossKind::kNone;
}

FitInputs MakeFitInputs(const data::FitCase& c, bool progress) {
  CheckIntegrator(c);
  FitInputs in;
  for (const data::FitShot& s : c.shots) {
    estimation::ShotMeasurements m;
    m.id = s.id;
    m.model = s.model;
    for (const data::RangeStation& r : s.data.stations) {
      estimation::StationMeasurement st;
      st.station = r.station;
      st.line = r.line;
      st.t_s = r.t_s;
      // One channel enum for both (aerofit/dynamics/measured_channels.hpp).
      st.value = r.value;
      st.present = r.present;
      st.sigma = r.sigma;  // resolved by the reader: the row's or the case's default
      m.stations.push_back(st);
    }
    // The twist's spin per metre, 2 pi / twist: p0 = 2 pi V0 / twist at the first
    // station's speed V0, which the estimator knows (docs/fit-case.md, "Spin").
    using Given = estimation::GivenSpin::Source;
    if (s.spin.source == data::SpinSpec::Source::kTwist) {
      m.spin.source = Given::kTwist;
      m.spin.spin_per_m = 2.0 * M_PI / s.spin.twist_m_per_turn;
    } else if (s.spin.source == data::SpinSpec::Source::kP0) {
      m.spin.source = Given::kP0;
      m.spin.p0_rad_s = s.spin.p0_rad_s;
    }
    m.spin.sigma_fraction = s.spin.sigma_fraction;
    in.shots.push_back(std::move(m));
  }
  for (const data::FreeCoefficientSpec& f : c.free)
    in.free.push_back(FreeCoefficientOf(f, c.model.aero, c.path));

  estimation::FitOptions& o = in.options;
  o.loss = LossKindOf(c.loss);
  if (c.loss_scale > 0.0) o.loss_scale = c.loss_scale;
  o.sigmas_nominal = c.sigmas_nominal;
  o.tie_yaw_to_pitch = c.tie_yaw_to_pitch;
  const dynamics::SimulationSettings& sim = c.settings.simulation;
  o.integration.relative_tolerance = sim.relative_tolerance;
  o.integration.absolute_tolerance = sim.absolute_tolerance;
  o.integration.max_step_s = sim.max_step_s;
  const std::optional<data::YamlMap> settings = SettingsMap(c);
  if (settings && settings->Has("max_steps")) o.integration.max_steps = sim.max_steps;
  o.max_iterations = c.settings.max_iterations;
  // The case's limit bounds every continuation stage, not only the last.
  o.early_stage_max_iterations = std::min(o.early_stage_max_iterations, o.max_iterations);
  o.function_tolerance = c.settings.function_tolerance;
  o.gradient_tolerance = c.settings.gradient_tolerance;
  o.parameter_tolerance = c.settings.parameter_tolerance;
  o.initial_guess_stations = c.settings.attitude_initial_guess_stations;
  o.jacobian_relative_tolerance = c.settings.jacobian_relative_tolerance;
  o.trust_region = estimation::TrustRegionFromName(c.settings.trust_region, o.trust_region);
  o.frame = c.settings.integration_frame;
  o.initial_state = c.settings.initial_state_from_linear_theory
                        ? estimation::InitialStateSource::kLinearTheory
                        : estimation::InitialStateSource::kQuadratic;
  o.coefficients_from_linear_theory = c.settings.start_from_linear_theory;
  o.threads = c.settings.threads;
  o.progress = progress;
  return in;
}

dynamics::SimulationSettings ReplaySettings(const data::FitCase& c) {
  CheckIntegrator(c);
  dynamics::SimulationSettings s = c.settings.simulation;
  s.attitude = dynamics::AttitudeForm::kQuaternion;
  s.formulation = dynamics::Formulation::kExact;
  return s;
}

estimation::FreeCoefficient FreeCoefficientOf(const data::FreeCoefficientSpec& f,
                                              const dynamics::AeroDatabase<double>& aero,
                                              const std::string& case_path) {
  estimation::FreeCoefficient fc;
  if (!estimation::CurveIdFromKey(f.coefficient, &fc.curve))
    throw data::InputError(case_path, f.line, "free", "unknown coefficient " + f.coefficient);
  fc.terms = f.terms;
  fc.initial = f.initial;
  fc.lower = f.lower;
  fc.upper = f.upper;
  estimation::DescribeMachTerms(aero, &fc);
  return fc;
}

}  // namespace aerofit::jobs

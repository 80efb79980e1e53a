#include "aerofit/jobs/reconstruct_inputs.hpp"

#include <algorithm>

#include "aerofit/data/input_error.hpp"
#include "aerofit/jobs/fit_inputs.hpp"
#include "data/key_suggestion.hpp"

namespace aerofit::jobs {

using estimation::kFlightChannels;

namespace {

/// The case's priors and holds checked against the parameters of the whole
/// reconstruction (`all`: every coefficient free, as the case says), and kept for
/// those of this one (`used`; validate holds the aero and the density scale).
std::vector<estimation::ParameterPrior> PriorsOf(const data::FlightCase& c,
                                                 const std::vector<estimation::PriorTarget>& all,
                                                 const std::vector<estimation::PriorTarget>& used) {
  std::vector<std::string> names;
  for (const auto& t : all) names.push_back(t.name);
  std::vector<estimation::ParameterPrior> out;
  for (std::size_t i = 0; i < c.priors.size(); ++i) {
    const data::ParameterPriorSpec& p = c.priors[i];
    const std::string key = "priors[" + std::to_string(i) + "].parameter";
    const auto it =
        std::find_if(all.begin(), all.end(), [&](const auto& t) { return t.name == p.name; });
    if (it == all.end()) {
      std::string hint = data::UnknownKeyMessage(p.name, names);
      if (hint.starts_with("unknown key; allowed here")) {
        // The whole list is hundreds of names: a few, and where they are described.
        hint = "name it as the summary does (docs/flight-case.md, \"priors\"), e.g. ";
        for (std::size_t k = 0; k < std::min<std::size_t>(3, names.size()); ++k)
          hint += (k ? ", '" : "'") + names[k] + "'";
      } else if (hint.starts_with("unknown key, ")) {
        hint = hint.substr(13);
      }
      throw data::InputError(
          c.path, p.line, key,
          "'" + p.given_name + "' is no parameter of this reconstruction: " + hint);
    }
    if (p.held && !it->holdable)
      throw data::InputError(c.path, p.line, key,
                             "'" + p.given_name +
                                 "' cannot be held (an attitude angle is no "
                                 "component of the state): give it a prior with a small sigma");
    // The altitude is -z: one component under two names.
    if (p.name.ends_with(" initial altitude_m")) {
      const std::string z = p.name.substr(0, p.name.size() - 10) + "z_m";
      for (const data::ParameterPriorSpec& q : c.priors)
        if (q.name == z)
          throw data::InputError(c.path, p.line, key,
                                 "'" + p.given_name + "' is -'" + q.given_name + "' (line " +
                                     std::to_string(q.line) + "): one hold or prior each");
    }
    const bool in_use =
        std::any_of(used.begin(), used.end(), [&](const auto& t) { return t.name == p.name; });
    if (in_use) out.push_back({p.name, p.held, p.value, p.sigma});
  }
  return out;
}

}  // namespace

ReconstructInputs MakeReconstructInputs(const data::FlightCase& c, bool progress,
                                        bool free_database) {
  ReconstructInputs in;
  for (const auto& fl : c.flights) {
    estimation::FlightMeasurements m;
    m.id = fl.id;
    m.file = fl.data_path;
    m.model = c.model;
    for (const auto& row : fl.data.rows) {
      estimation::FlightSample s;
      s.line = row.line;
      s.t_s = row.t_s;
      if (c.strapdown.given) {
        // Every channel, from every row, for the strapdown start (the kinematic mode
        // reads its IMU from here, so an accelerometer's exclusion is marked).
        for (int ch = 0; ch < kFlightChannels; ++ch) {
          s.present[ch] = row.present[ch];
          s.value[ch] = row.value[ch];
          s.sigma[ch] = row.sigma[ch] > 0 ? row.sigma[ch] : c.default_sigma[ch];
          s.excluded[ch] = false;
        }
        if (c.mode == data::FlightMode::kKinematic)
          for (const data::FlightCaseFlight::Exclusion& x : fl.exclusions)
            if (x.channel >= dynamics::kFlightAx && x.channel <= dynamics::kFlightAz &&
                x.Covers(x.channel, row.t_s))
              s.excluded[x.channel] = true;
        m.start_samples.push_back(s);
      }
      if (fl.fit_from_s && row.t_s < *fl.fit_from_s) continue;  // before the window
      for (int ch = 0; ch < kFlightChannels; ++ch) {
        s.present[ch] = c.fitted[ch] && row.present[ch];
        s.value[ch] = s.present[ch] ? row.value[ch] : 0.0;
        s.sigma[ch] = !s.present[ch]      ? 0.0
                      : row.sigma[ch] > 0 ? row.sigma[ch]
                                          : c.default_sigma[ch];
        s.excluded[ch] = false;
      }
      // The case's `exclude:` spans: left out, except that the kinematic mode keeps an
      // accelerometer's reading as its input and drops only its force row.
      for (const data::FlightCaseFlight::Exclusion& x : fl.exclusions) {
        if (!s.present[x.channel] || !x.Covers(x.channel, row.t_s)) continue;
        const bool imu_input = c.mode == data::FlightMode::kKinematic &&
                               x.channel >= dynamics::kFlightAx && x.channel <= dynamics::kFlightAz;
        if (imu_input) {
          s.excluded[x.channel] = true;
        } else {
          s.present[x.channel] = false;
          s.value[x.channel] = s.sigma[x.channel] = 0.0;
        }
      }
      m.samples.push_back(s);
    }
    in.flights.push_back(std::move(m));
  }
  if (free_database)
    for (const data::FreeCoefficientSpec& f : c.free)
      in.free.push_back(FreeCoefficientOf(f, c.model.aero, c.path));
  estimation::ReconstructOptions& o = in.options;
  o.segments = c.segment_count;
  o.gyro_bias = c.gyro_bias;
  o.accel_bias = c.accel_bias;
  o.imu.body_from_sensor = c.imu.body_from_sensor;
  o.imu.lever_arm_body_m = c.imu.lever_arm_body_m;
  o.imu.gyro_scale_free = c.imu.gyro_scale;
  o.imu.accel_scale_free = c.imu.accel_scale;
  o.imu.gyro_time_offset = {c.imu.gyro_time_offset.free, c.imu.gyro_time_offset.value_s};
  o.imu.accel_time_offset = {c.imu.accel_time_offset.free, c.imu.accel_time_offset.value_s};
  o.density_scale = c.density_scale_free && free_database;
  o.density_scale_initial = c.density_scale_initial;
  o.regularisation_weight = c.regularisation_weight;
  o.tie_yaw_to_pitch = c.tie_yaw_to_pitch;
  o.static_k_mach_nodes = c.static_source.mach_nodes;
  o.static_k_initial = c.static_source.k_initial;
  o.static_k_free = c.static_source.k_free;
  o.static_lag_s = c.static_source.lag_s;
  o.gnss_latency_initial_s = c.gnss.latency_initial_s;
  o.gnss_latency_free = c.gnss.latency_free;
  if (c.wind_estimate.given) {
    o.wind_altitude_m = c.wind_estimate.altitude_m;
    o.wind_free = c.wind_estimate.free;
    o.wind_smoothness_m_s = c.wind_estimate.smoothness_m_s;
  }
  if (c.initial_state) {
    o.has_initial_guess = true;
    o.initial_guess = *c.initial_state;
  } else if (!c.flights.empty() && c.flights[0].initial_state) {
    o.has_initial_guess = true;
    o.initial_guess = *c.flights[0].initial_state;
  }
  {
    // The names checked against every parameter the case frees, whether or not this
    // run frees the aero (validate does not).
    std::vector<estimation::FreeCoefficient> all_free;
    for (const data::FreeCoefficientSpec& f : c.free)
      all_free.push_back(FreeCoefficientOf(f, c.model.aero, c.path));
    estimation::ReconstructOptions all = o;
    all.density_scale = c.density_scale_free;
    o.priors = PriorsOf(c, estimation::PriorTargets(in.flights, all_free, all),
                        estimation::PriorTargets(in.flights, in.free, o));
  }
  if (c.strapdown.given) {
    estimation::StrapdownOptions sd;
    sd.rail.elevation_rad = c.strapdown.rail_elevation_rad;
    sd.rail.heading_rad = c.strapdown.rail_heading_rad;
    sd.rail.length_m = c.strapdown.rail_length_m;
    if (c.strapdown.rest_until_s) sd.rest_until_s = *c.strapdown.rest_until_s;
    sd.liftoff_excess_m_s2 = c.strapdown.liftoff_threshold_m_s2;
    sd.position_aiding = c.strapdown.position_aiding;
    o.strapdown = sd;
  }
  const auto& sim = c.settings.simulation;
  o.integration.relative_tolerance = sim.relative_tolerance;
  o.integration.absolute_tolerance = sim.absolute_tolerance;
  o.integration.max_step_s = sim.max_step_s;
  o.max_iterations = c.settings.max_iterations;
  o.function_tolerance = c.settings.function_tolerance;
  o.gradient_tolerance = c.settings.gradient_tolerance;
  o.parameter_tolerance = c.settings.parameter_tolerance;
  o.jacobian_relative_tolerance = c.settings.jacobian_relative_tolerance;
  o.trust_region = estimation::TrustRegionFromName(c.settings.trust_region, o.trust_region);
  o.progress = progress;
  return in;
}

}  // namespace aerofit::jobs

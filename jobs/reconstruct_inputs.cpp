#include "jobs/reconstruct_inputs.hpp"

#include "jobs/fit_inputs.hpp"

namespace aerofit::jobs {

using estimation::kFlightChannels;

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
      for (int ch = 0; ch < kFlightChannels; ++ch) {
        s.present[ch] = c.fitted[ch] && row.present[ch];
        if (!s.present[ch]) continue;
        s.value[ch] = row.value[ch];
        s.sigma[ch] = row.sigma[ch] > 0 ? row.sigma[ch] : c.default_sigma[ch];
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

// The per-flight sensor biases and density scale of a reconstruction as JSON members
// (reconstruct_summary.json and the flight validate_summary.json share them; the
// names are in docs/reconstruct.md, "Output files").
#pragma once

#include "aerofit/estimation/flight/flight_fit.hpp"
#include "aerofit/jobs/summaries/json.hpp"

namespace aerofit::jobs {

/// Sets gyro_bias_rad_s and its sigma (when the case estimates gyro biases),
/// accelerometer_bias_m_s2 and its sigma (likewise), density_scale, and
/// density_scale_sigma (null when the scale is held) on `flight`.
void SetFlightEstimates(const estimation::FlightEstimate& fe,
                        const estimation::ReconstructOptions& o, Json* flight);

}  // namespace aerofit::jobs

// The static port's and the GNSS's part of a reconstruction's summary and report
// (docs/reconstruct.md, "Output"): K at its Mach nodes with its 1-sigma, the lag,
// the GNSS latency, and each flight's GNSS fixes used and dropped (stale, sparse).
#pragma once

#include <string>

#include "aerofit/data/flight_case.hpp"
#include "aerofit/estimation/flight/flight_fit.hpp"
#include "aerofit/jobs/summaries/json.hpp"

namespace aerofit::jobs {

/// Sets "static_source" (when the case has a static_source block or fits p_pa) and
/// "gnss" (when the flight has GNSS fixes) on a flight's summary object.
void SetSensorEstimates(const data::FlightCase& c, const data::FlightCaseFlight* flight,
                        const estimation::FlightEstimate& fe,
                        const estimation::ReconstructOptions& o, Json* out);

/// The flight's `exclude:` spans as the summary gives them: channel, from_s, to_s,
/// why, values (the values taken out), and what they do in `mode`.
Json ExclusionsJson(const data::FlightCase& c, const data::FlightCaseFlight& flight);

/// The report's lines for the same, each "  ID ..." ending in a newline ("" if none).
std::string SensorReportLines(const data::FlightCase& c, const data::FlightCaseFlight* flight,
                              const estimation::FlightEstimate& fe,
                              const estimation::ReconstructOptions& o);

}  // namespace aerofit::jobs

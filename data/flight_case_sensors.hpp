// The flight case's static-port and GNSS blocks (docs/flight-case.md,
// "static_source", "site", "gnss"), and the conversion of a flight's GNSS fixes to
// the planet frame. Internal to data/ (flight_case.cpp).
#pragma once

#include "aerofit/data/flight_case.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data::flight_case_sensors {

/// Reads `static_source:`, `site:` and `gnss:` into `c`; checks that a free K has
/// the p_pa channel fitted and a free latency a gnss_* channel (call after the
/// sigmas are read).
void ReadSensorBlocks(const YamlMap& root, FlightCase* c);

/// Turns the flight's GNSS fixes into gnss_n_m, gnss_e_m (and gnss_d_m where the
/// fix has a height) at the case's site, drops and counts the stale and sparse
/// ones. Throws InputError (at the data file's lat_deg column) for fixes without a
/// `site:` in the case.
void ConvertGnssFixes(const YamlMap& root, const FlightCase& c, FlightCaseFlight* flight);

}  // namespace aerofit::data::flight_case_sensors

// A flight's `exclude:` list (docs/flight-case.md, "exclude"): spans of a channel's
// rows that are not fitted, each with its reason, for a sensor's known error that no
// model of the case holds (a static port through the transonic shock, a thrust
// table's transients in the force rows). Internal to data/ (flight_case.cpp).
#pragma once

#include "aerofit/data/flight_case.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data::flight_case_exclusions {

/// Reads `item`'s `exclude:` into `flight` (call after the flight's data and the
/// case's sigmas are read): each entry's channel a fitted one, named as in
/// `sigmas:`; from_s < to_s; a reason given. Counts the rows each span takes out.
void ReadExclusions(const YamlMap& item, const FlightCase& c, FlightCaseFlight* flight);

}  // namespace aerofit::data::flight_case_exclusions

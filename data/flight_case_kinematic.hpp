// The flight case's `mode:` and `kinematic:` keys (docs/kinematic.md). Internal to
// data/ (flight_case.cpp).
#pragma once

#include "aerofit/data/flight_case.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data::flight_case_kinematic {

/// Reads `mode:` and `kinematic:` into `c` and, in the kinematic mode, refuses what it
/// does not read (call after everything else is read): more than one flight, priors,
/// a wind estimate, a free density scale, gyro and accelerometer time offsets that
/// differ, an IMU channel not fitted (the six are its input).
void ReadKinematicMode(const YamlMap& root, FlightCase* c);

}  // namespace aerofit::data::flight_case_kinematic

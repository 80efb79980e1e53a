// The options of `aerofit simulate CASE.yaml --flight-data OUT.csv ...`: the flight
// data made from the simulation (aerofit/jobs/flight_data_job.hpp).
#pragma once

#include "aerofit/jobs/flight_data_job.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace aerofit::app {

using jobs::FlightDataOptions;

/// Adds --flight-data and its options (--imu-rate-hz, --position-rate-hz,
/// --altitude-rate-hz, --gyro-bias-deg-s, --accel-bias-m-s2, --gyro-noise-deg-s,
/// --accel-noise-m-s2, --position-noise-m, --altitude-noise-m; they need
/// --flight-data) to `cmd`. The seed is --noise-seed, shared with --range-data.
void AddFlightDataOptions(CLI::App* cmd, FlightDataOptions* options);

}  // namespace aerofit::app

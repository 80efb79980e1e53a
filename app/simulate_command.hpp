// `aerofit simulate CASE.yaml [-o OUT_DIR] [--range-data OUT.csv ...]
// [--flight-data OUT.csv ...]`: read a case, fly it, write OUT_DIR/trajectory.csv and
// OUT_DIR/simulate_summary.json, and on request the station samples as noisy range
// data (aerofit/jobs/range_data_job.hpp) or the flight as noisy IMU, position and
// altitude measurements (aerofit/jobs/flight_data_job.hpp).
#pragma once

#include <ostream>
#include <string>

#include "app/command_phases.hpp"
#include "app/flight_data_options.hpp"
#include "app/range_data_command.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace aerofit::app {

struct SimulateOptions {
  std::string case_path;
  std::string out_dir;  // empty: ./out/<case name>/
  RangeDataOptions range_data;
  FlightDataOptions flight_data;
};

/// Registers the subcommand; `options` receives its arguments.
CLI::App* AddSimulateCommand(CLI::App& app, SimulateOptions* options);

/// Runs the command. Nothing is written unless the run succeeds, and then all files
/// appear together; `out` gets a short summary, `err` the error line.
int RunSimulate(const SimulateOptions& options, std::ostream& out, std::ostream& err);

}  // namespace aerofit::app

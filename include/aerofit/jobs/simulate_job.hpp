// The `simulate` job (docs/case-format.md): fly one case, and on request make
// synthetic range data of its station and time samples (aerofit/jobs/range_data_job.hpp)
// and flight data of the flight sampled at sensor rates (aerofit/jobs/flight_data_job.hpp).
// `aerofit simulate`, the Python module's aerofit.simulate and a user's program call
// it; what the command writes (trajectory.csv, simulate_summary.json, the data
// files) and prints comes from the result.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "aerofit/data/case_file.hpp"
#include "aerofit/data/flight_data.hpp"
#include "aerofit/data/range_data.hpp"
#include "aerofit/data/trajectory_writer.hpp"
#include "aerofit/dynamics/simulate.hpp"
#include "aerofit/jobs/flight_data_job.hpp"
#include "aerofit/jobs/range_data_job.hpp"

namespace aerofit::jobs {

/// What a simulation makes besides its trajectory (the command's --range-data and
/// --flight-data and their options). Each data set is made when its options are
/// set; its `path` is where WriteSimulate writes it (empty: DIR/range_data.csv,
/// DIR/flight_data.csv).
struct SimulateJobOptions {
  std::optional<RangeDataOptions> range_data;
  std::optional<FlightDataOptions> flight_data;
  /// Seeds the noise of both (the command's --noise-seed); range_data->noise_seed
  /// is not used.
  std::uint64_t noise_seed = 1;
};

/// One case flown.
struct SimulateRun {
  data::CaseFile case_file;
  dynamics::SimulationResult result;
  data::TrajectoryTable trajectory;  // one row per sample, as trajectory.csv has it
  double wall_s = 0;                 // wall time of the integration
  SimulateJobOptions options;        // what was asked for besides the trajectory
  /// The range data made (options.range_data set): one shot, a station per station
  /// or time sample.
  std::optional<data::RangeShotData> range_data;
  /// The flight data made (options.flight_data set): the flight flown again at the
  /// sample times of the rates, as the IMU, position, altitude, pressure and GNSS rows.
  std::optional<data::FlightData> flight_data;
  std::vector<std::string> input_files;  // what SimulateAt read (the output guard)

  /// trajectory.csv
  std::string TrajectoryCsv() const;
  /// simulate_summary.json
  std::string SummaryJson() const;
  /// What `aerofit simulate` prints before the files it wrote: the integrator, how
  /// the flight ended, its final altitude, speed and Mach, and any atmosphere warning.
  std::string FullReport() const;
  /// The range data file's text (docs/range-data.md); empty without range data.
  std::string RangeDataCsv() const;
  /// The flight data file's text (docs/flight-data.md), its comment lines saying
  /// where it comes from; empty without flight data.
  std::string FlightDataCsv() const;
};

/// Flies `c`. Throws JobError (kFailed) "NAME: integration failed ..." when the
/// integration throws or stops before its end.
SimulateRun Simulate(const data::CaseFile& c);

/// An empty string if `options` are usable for `c`, else the one-line message naming
/// the option, as the command words it ("--sigma-angle-deg: must be finite and not
/// negative", "--flight-data: names the file of --range-data"; FlightDataPlan's).
std::string CheckSimulateJobOptions(const data::CaseFile& c, const SimulateJobOptions& options);

/// Flies `c` and makes the data `options` ask for. Throws JobError (kBadInput) with
/// CheckSimulateJobOptions' message for unusable options; data::InputError (the
/// case's file, key `output`) when the flight has no station or time sample for range
/// data or ends before the first flight-data sample; JobError (kFailed) as Simulate
/// does, for the first flight and for the flight flown again at the flight-data
/// times. Stops with estimation::JobCancelled (estimation/toolkit/job_control.hpp) between
/// the flights and within the data's per-sample loops when the job is cancelled.
SimulateRun RunSimulateJob(const data::CaseFile& c, const SimulateJobOptions& options);

/// Reads the case at `case_path` and runs RunSimulateJob: what a library user calls.
/// Throws data::InputError for bad input, and as RunSimulateJob does.
SimulateRun SimulateAt(const std::string& case_path, const SimulateJobOptions& options = {});

/// The files WriteSimulate writes: DIR/trajectory.csv, DIR/simulate_summary.json, then
/// the range data's and the flight data's file where made.
std::vector<std::filesystem::path> SimulateOutputPaths(const std::filesystem::path& dir,
                                                       const SimulateJobOptions& options);

/// Throws data::InputError (keys -o, --range-data, --flight-data) when an output of
/// SimulateOutputPaths would replace one of `inputs` or another output (aerofit/data/output_guard.hpp).
void CheckSimulateOutputs(const std::vector<std::string>& inputs, const std::filesystem::path& dir,
                          const SimulateJobOptions& options);

/// Writes trajectory.csv and simulate_summary.json into `dir` and the data files at
/// their paths (each folder created if need be): all together or none (the data
/// files are written in place, atomically each, before the two in `dir` are
/// committed, and removed again if anything fails). Throws std::runtime_error when an
/// output cannot be written.
void WriteSimulate(const SimulateRun& run, const std::filesystem::path& dir);

/// WriteSimulate after CheckSimulateOutputs(run.input_files, ...).
void WriteSimulateChecked(const SimulateRun& run, const std::filesystem::path& dir);

}  // namespace aerofit::jobs

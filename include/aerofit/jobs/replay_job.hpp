// The `replay` job (docs/fit-case.md, "replay"): every shot of a fit case flown with
// an aero database from its fitted initial state (fitted_states.yaml of a fit), its
// trajectory at the station times, and the residuals against the data in the format
// of the fit's residuals.csv. `aerofit replay`, the Python module's aerofit.replay
// and a user's program call it.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/fit_case.hpp"
#include "aerofit/data/fitted_states.hpp"
#include "aerofit/dynamics/aero_database.hpp"
#include "aerofit/estimation/range/range_fit.hpp"
#include "aerofit/jobs/summaries/fit_trajectories.hpp"

namespace aerofit::jobs {

/// One shot replayed.
struct ReplayShot {
  std::string shot;
  std::string stations_csv;   // replay_<shot>.csv: the trajectory at the station times
  ShotTrajectory trajectory;  // replay_trajectory_<shot>.csv, replay_stations_<shot>.csv
};

/// Every shot replayed, in the order of the case.
struct ReplayRun {
  data::FitCase fit_case;
  std::string aero_path;  // the database flown, as given
  std::vector<ReplayShot> shots;
  std::vector<estimation::ResidualRow> residuals;  // every shot's, in order
  std::vector<std::string> input_files;            // what ReplayAt read (the output guard)

  double ChiSquare() const;  // sum of (residual / sigma)^2 over the measured values
  int MeasuredValues() const;
  std::vector<estimation::ShotStatistics> Statistics() const;  // per shot and channel
  std::string ResidualsCsv() const;  // replay_residuals.csv (the format of residuals.csv)
  /// The replay as JSON (format aerofit-replay-summary, version 1): the case, the
  /// database, the chi-square and per shot and channel the residual count, RMS and
  /// largest residual (m or deg). The command prints these; the Python module's to_json() gives
  /// this text.
  std::string SummaryJson() const;
  /// What `aerofit replay` prints before the files it wrote: the chi-square and the
  /// per-shot residual table.
  std::string FullReport() const;
};

/// Flies every shot of `c` with `aero` from `states` (one per shot id). Throws
/// JobError (kFailed) "CASE: shot ID: integration failed at t = ..." when a shot
/// cannot be flown.
ReplayRun Replay(const data::FitCase& c, const dynamics::AeroDatabase<double>& aero,
                 const std::map<std::string, data::FittedShotState>& states,
                 const std::string& aero_path = "");

/// What a replay reads.
struct ReplayInputs {
  data::FitCase fit_case;
  data::AeroDatabaseFile database;
  std::string aero_path;
  std::map<std::string, data::FittedShotState> states;
  std::vector<std::string> files;  // every file read, as the readers named them
};

/// Reads the case, the database at `aero_path` (checked against the case's
/// reference) and the states (`states_path` empty: fitted_states.yaml beside the
/// database). Throws data::InputError for bad input.
ReplayInputs ReadReplayInputs(const std::string& case_path, const std::string& aero_path,
                              const std::string& states_path = "");

/// Reads as ReadReplayInputs and replays: what a library user calls. Throws
/// data::InputError for bad input, and as Replay does.
ReplayRun ReplayAt(const std::string& case_path, const std::string& aero_path,
                   const std::string& states_path = "");

/// The files WriteReplay writes into `dir`.
std::vector<std::filesystem::path> ReplayOutputPaths(const std::filesystem::path& dir,
                                                     const data::FitCase& c);

/// Writes the run into `dir` (created if need be), all files together or none.
/// Throws std::runtime_error when an output cannot be written.
void WriteReplay(const ReplayRun& run, const std::filesystem::path& dir);

/// Writes the run into `dir` as WriteReplay does, after checking that no output
/// would replace one of run.input_files (data::InputError otherwise, key `dir`).
void WriteReplayChecked(const ReplayRun& run, const std::filesystem::path& dir);

/// The name of the residuals file of a replay.
inline constexpr char kReplayResidualsFile[] = "replay_residuals.csv";

}  // namespace aerofit::jobs

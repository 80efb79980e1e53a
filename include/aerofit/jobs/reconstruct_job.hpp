// The `reconstruct` job (docs/reconstruct.md): each flight of a flight case
// reconstructed by multiple shooting (estimation::Reconstruct), with the free aero
// terms, the sensor biases and the density scale. `aerofit reconstruct`, the Python
// module's aerofit.reconstruct and a user's program call it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "aerofit/data/flight_case.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/estimation/flight/flight_fit.hpp"
#include "aerofit/jobs/reconstruct_inputs.hpp"

namespace aerofit::jobs {

/// One reconstruction, with what defines it.
struct ReconstructRun {
  data::FlightCase flight_case;
  ReconstructInputs inputs;
  estimation::ReconstructResult result;
  std::string time_utc;                  // when it ran, ISO 8601
  std::vector<std::string> input_files;  // what ReconstructCaseAt read (the output guard)

  std::string SummaryJson() const;   // reconstruct_summary.json
  std::string ResidualsCsv() const;  // residuals.csv
  /// trajectory_<flight>.csv of flight `f` (in the order of the case).
  std::string TrajectoryCsv(std::size_t f) const;
  /// The report `aerofit reconstruct` prints.
  std::string FullReport() const;
};

/// wind_<flight>.csv: a flight's estimated wind profile in environment.wind's table
/// format (h_m, north_m_s, east_m_s, down_m_s).
std::string WindTableCsv(const estimation::FlightEstimate& fe);

/// Reconstructs the case with `in` (MakeReconstructInputs of it). Throws JobError:
/// kBadInput when the memory limit refuses it, before anything is built; kFailed
/// "CASE: the reconstruction failed: ..." when the estimator throws. A
/// reconstruction that does not converge is a result (result.converged false).
ReconstructRun Reconstruct(const data::FlightCase& c, ReconstructInputs in);

/// Reads the flight case at `case_path` and reconstructs it: what a library user
/// calls. Throws data::InputError for bad input, and as Reconstruct does.
/// `threads`: evaluating the segments (0: every core).
ReconstructRun ReconstructCaseAt(const std::string& case_path, bool progress = false,
                                 int threads = 0);

/// The files a reconstruction into `dir` writes (or, for the database, removes as
/// stale when it does not converge).
std::vector<std::filesystem::path> ReconstructOutputPaths(const std::filesystem::path& dir,
                                                          const data::FlightCase& c);

/// Writes the run into `dir` (created if need be): residuals.csv, every
/// trajectory_<flight>.csv and reconstruct_summary.json always, and the database
/// when it converged; otherwise removes an earlier run's database, never one that
/// `guard` says this run read. Throws std::runtime_error when an output cannot be
/// written.
void WriteReconstruct(const ReconstructRun& run, const std::filesystem::path& dir,
                      const data::OutputGuard& guard);

/// Writes the run into `dir` as WriteReconstruct does, after checking that no output
/// would replace one of run.input_files (data::InputError otherwise, key `dir`).
void WriteReconstructChecked(const ReconstructRun& run, const std::filesystem::path& dir);

/// The names of a reconstruction's files in its folder.
inline constexpr char kReconstructedDatabaseFile[] = "reconstructed.aero.yaml";
inline constexpr char kReconstructSummaryFile[] = "reconstruct_summary.json";
inline constexpr char kReconstructResidualsFile[] = "residuals.csv";

}  // namespace aerofit::jobs

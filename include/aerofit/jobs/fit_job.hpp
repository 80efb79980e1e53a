// The `fit` job (docs/fit-case.md): a multiple fit of the free aero coefficients and
// each shot's initial state to the range data. `aerofit fit`, the Python module's
// aerofit.fit and a user's program call it; the files the command writes and the
// report it prints come from the result. A case whose shots carry a `group` is a
// campaign of one fit per group (app/group_fit.hpp), not this job.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/fit_case.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/estimation/range/range_fit.hpp"
#include "aerofit/jobs/fit_inputs.hpp"
#include "aerofit/jobs/summaries/fit_summary.hpp"
#include "aerofit/jobs/summaries/fit_trajectories.hpp"

namespace aerofit::jobs {

/// One fit, with what defines it.
struct FitRun {
  data::FitCase fit_case;
  FitInputs inputs;                          // the case as the estimator took it
  estimation::FitResult result;              // estimates, sigmas, statistics, residuals
  std::vector<ShotTrajectory> trajectories;  // every shot flown from its fit (converged only)
  FitRunInfo info;                           // when it ran, the memory estimate, the database file
  /// The files read for it (the case, its database and tables, the range data), as
  /// the readers named them: no output of WriteFit may replace one. Filled by
  /// FitCaseAt; a caller of Fit that read the case itself fills it (data::InputRecord).
  std::vector<std::string> input_files;

  std::string SummaryJson() const;       // fit_summary.json
  std::string ResidualsCsv() const;      // residuals.csv
  std::string FittedStatesYaml() const;  // fitted_states.yaml (meaningful when converged)
  /// The readable report `aerofit fit` prints: the settings, the coefficient table
  /// with sigmas, the per-shot table, and a warning when there are no sigmas.
  std::string FullReport() const;
};

/// The files a fit into `dir` writes, or removes as stale when it does not converge:
/// fit_summary.json, residuals.csv, fitted_states.yaml, each shot's trajectory and
/// stations files, fitted.aero.yaml and its tables.
std::vector<std::filesystem::path> FitOutputPaths(const std::filesystem::path& dir,
                                                  const data::FitCase& c);

/// Fits the case with `in` (MakeFitInputs of it, threads as wanted). Throws
/// JobError: kBadInput when the memory limit refuses it (estimation/toolkit/memory_estimate.hpp),
/// before anything is built; kFailed when the fit throws or a converged shot cannot be
/// flown from its fitted state. A fit that does not converge is a result
/// (result.converged false), not an error.
FitRun Fit(const data::FitCase& c, FitInputs in);

/// True when the case's shots are grouped (a campaign: app/group_fit.hpp).
bool HasGroups(const data::FitCase& c);

/// Reads the fit case at `case_path` and fits it: what a library user calls.
/// `threads` < 0: the case's settings.threads. Throws data::InputError for bad input,
/// JobError (kBadInput) for a campaign of groups, and as Fit does.
FitRun FitCaseAt(const std::string& case_path, int threads = -1);

/// Writes the run into `dir` as WriteFit does, after checking that no output would
/// replace one of run.input_files (data::InputError otherwise, key `dir`).
void WriteFitChecked(const FitRun& run, const std::filesystem::path& dir);

/// Writes the run into `dir` (created if need be): fit_summary.json and
/// residuals.csv always; the database, fitted_states.yaml and the trajectories when
/// it converged, and otherwise removes those an earlier run left, never one that
/// `guard` says this run read; then fit_manifest.json, last. All files appear
/// together or none, and on failure the previous set stays as it was. Throws
/// std::runtime_error when an output cannot be written.
void WriteFit(const FitRun& run, const std::filesystem::path& dir, const data::OutputGuard& guard);

/// What WriteFit writes, for a writer of several fits at once (the campaign): every
/// file goes into `files` (renamed into place on its Commit).
void StageFit(const FitRun& run, const std::filesystem::path& dir, data::AtomicFileSet* files);

/// After a fit that did not converge: stages in `files` the removal of the database,
/// states and trajectories an earlier run left in `dir`, never one that `guard` says
/// this run read (removed on Commit, with the rest of the set).
void RemoveStaleFitFiles(const FitRun& run, const std::filesystem::path& dir,
                         const data::OutputGuard& guard, data::AtomicFileSet* files);

/// The names of a fit's files in its folder (docs/fit-case.md, "Output files").
inline constexpr char kFittedDatabaseFile[] = "fitted.aero.yaml";
inline constexpr char kFittedStatesFile[] = "fitted_states.yaml";
inline constexpr char kFitSummaryFile[] = "fit_summary.json";
inline constexpr char kResidualsFile[] = "residuals.csv";

}  // namespace aerofit::jobs

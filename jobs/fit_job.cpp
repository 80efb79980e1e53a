#include "aerofit/jobs/fit_job.hpp"

#include <sstream>
#include <stdexcept>
#include <system_error>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/result_manifest.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "data/created_directories.hpp"
#include "data/input_record.hpp"
#include "estimation/toolkit/memory_estimate.hpp"

namespace aerofit::jobs {
namespace {

namespace fs = std::filesystem;

// The database files a fit writes into `dir`: fitted.aero.yaml and its tables
// (fitted.aero.KEY.csv, see data::WriteAeroDatabase).
std::vector<fs::path> DatabaseFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const std::string& f : data::AeroDatabaseFiles((dir / kFittedDatabaseFile).string()))
    files.emplace_back(f);
  return files;
}

// Stages the removal of `stale`, except any that `guard` says the run read.
void RemoveFiles(const std::vector<fs::path>& stale, const data::OutputGuard& guard,
                 data::AtomicFileSet* files) {
  for (const auto& f : stale)
    if (!guard.IsInput(f)) files->Remove(f.string());
}

}  // namespace

std::string FitRun::SummaryJson() const { return FitSummaryJson(fit_case, inputs, result, info); }

std::string FitRun::ResidualsCsv() const { return jobs::ResidualsCsv(result.residuals); }

std::string FitRun::FittedStatesYaml() const { return jobs::FittedStatesYaml(fit_case, result); }

std::string FitRun::FullReport() const {
  std::ostringstream out;
  PrintFitReport(fit_case, inputs, result, out);
  if (result.converged && !result.usable)
    out << "  warning: the covariance could not be computed; the sigmas are null\n";
  return out.str();
}

std::vector<fs::path> FitOutputPaths(const fs::path& dir, const data::FitCase& c) {
  std::vector<fs::path> paths = {dir / kFitSummaryFile, dir / kResidualsFile,
                                 dir / kFittedStatesFile};
  for (const fs::path& p : ShotTrajectoryPaths(dir, "fit", c)) paths.push_back(p);
  for (const fs::path& p : DatabaseFiles(dir)) paths.push_back(p);
  paths.push_back(dir / data::ManifestFileName("fit"));
  return paths;
}

FitRun Fit(const data::FitCase& c, FitInputs in) {
  // Refused before anything is built when it would not fit in memory
  // (docs/decisions.md, "Memory estimate before a fit").
  const estimation::MemoryEstimate memory =
      estimation::EstimateRangeFitMemory(in.shots, in.free, in.options);
  if (const std::string refusal = estimation::MemoryRefusal(memory, "fit"); !refusal.empty())
    throw JobError(JobError::Kind::kBadInput, c.path + ": " + refusal);
  FitRun run;
  run.info.time_utc = NowUtc();
  run.info.memory_estimate_bytes = memory.bytes;
  try {
    run.result = estimation::FitRange(in.shots, c.model.aero, in.free, in.options);
  } catch (const std::exception& e) {
    throw JobError(JobError::Kind::kFailed, c.path + ": the fit failed: " + e.what());
  }
  const estimation::FitResult& r = run.result;
  if (r.converged) run.info.fitted_database = kFittedDatabaseFile;
  // The fitted motion of every shot, flown as replay flies it (for the report).
  for (std::size_t s = 0; r.converged && s < c.shots.size(); ++s) {
    try {
      run.trajectories.push_back(FlyShotTrajectory(c.shots[s], r.database, r.t0_s[s],
                                                   r.initial_states[s], ReplaySettings(c)));
    } catch (const std::exception& e) {
      throw JobError(JobError::Kind::kFailed,
                     c.path + ": shot " + c.shots[s].id + ": flying the fitted state: " + e.what());
    }
  }
  run.fit_case = c;
  run.inputs = std::move(in);
  return run;
}

bool HasGroups(const data::FitCase& c) {
  for (const auto& s : c.shots)
    if (!s.group.empty()) return true;
  return false;
}

FitRun FitCaseAt(const std::string& case_path, int threads) {
  data::InputRecord inputs;  // the case, its database and tables, the range data
  const data::FitCase c = data::ReadFitCase(case_path);
  if (HasGroups(c))
    throw JobError(JobError::Kind::kBadInput,
                   c.path +
                       ": the shots carry groups, a campaign of one fit per group: "
                       "fit it with `aerofit fit` (docs/fit-case.md, \"Groups\")");
  FitInputs in = MakeFitInputs(c, false);
  if (threads >= 0) in.options.threads = threads;
  FitRun run = Fit(c, std::move(in));
  run.input_files = inputs.files();
  return run;
}

void WriteFitChecked(const FitRun& run, const fs::path& dir) {
  data::OutputGuard guard(run.input_files);
  for (const fs::path& p : FitOutputPaths(dir, run.fit_case)) guard.AddFile(p, "dir");
  guard.Check();
  WriteFit(run, dir, guard);
}

void StageFit(const FitRun& run, const fs::path& dir, data::AtomicFileSet* files) {
  const data::FitCase& c = run.fit_case;
  const estimation::FitResult& r = run.result;
  files->Write((dir / kFitSummaryFile).string(), run.SummaryJson());
  files->Write((dir / kResidualsFile).string(), run.ResidualsCsv());
  if (!r.converged) return;
  files->Write((dir / kFittedStatesFile).string(), run.FittedStatesYaml());
  WriteShotTrajectories(dir, "fit", run.trajectories, files);
  data::AeroDatabaseMetadata meta;
  meta.name = c.name + "-fit";
  meta.description = "fitted by aerofit fit from case " + c.name + " (" + c.path +
                     "), starting from " + c.aero_database_path + ", " + run.info.time_utc;
  meta.source = "aerofit fit " + c.path + " (" + std::to_string(c.shots.size()) +
                " shots; fit_summary.json beside this file)";
  meta.centre_of_mass_m = c.aero_metadata.centre_of_mass_m;
  data::WriteAeroDatabase((dir / kFittedDatabaseFile).string(), r.database, meta, files);
}

void RemoveStaleFitFiles(const FitRun& run, const fs::path& dir, const data::OutputGuard& guard,
                         data::AtomicFileSet* files) {
  if (run.result.converged) return;
  // A database (and states) left by an earlier run would look like this run's
  // result beside a summary that says it did not converge.
  std::vector<fs::path> stale = DatabaseFiles(dir);
  stale.push_back(dir / kFittedStatesFile);
  for (const fs::path& p : ShotTrajectoryPaths(dir, "fit", run.fit_case)) stale.push_back(p);
  RemoveFiles(stale, guard, files);  // never a file this run read
}

void WriteFit(const FitRun& run, const fs::path& dir, const data::OutputGuard& guard) {
  data::CreatedDirectories created(dir);
  data::AtomicFileSet files;
  StageFit(run, dir, &files);
  RemoveStaleFitFiles(run, dir, guard, &files);
  files.Seal(dir / data::ManifestFileName("fit"), "fit");
  files.Commit();
  created.Keep();
}

}  // namespace aerofit::jobs

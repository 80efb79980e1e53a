#include "app/fit_command.hpp"

#include <cmath>
#include <ctime>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/fit_case.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/estimation/range/range_fit.hpp"
#include "aerofit/jobs/fit_inputs.hpp"
#include "aerofit/jobs/fit_job.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/summaries/fit_summary.hpp"
#include "aerofit/jobs/summaries/fit_trajectories.hpp"
#include "app/command_phases.hpp"
#include "app/group_fit.hpp"
#include "app/report_command.hpp"
#include "app/simulate_command.hpp"
#include "data/created_directories.hpp"
#include "data/input_record.hpp"
#include "estimation/toolkit/memory_estimate.hpp"

namespace aerofit::app {

// What a library user needs too is in aerofit::jobs (jobs/); this file runs the command.
using namespace aerofit::jobs;  // NOLINT(google-build-using-namespace)
namespace {

namespace fs = std::filesystem;

// What `aerofit fit` prints of a written fit, then its report; the exit status.
int PrintFit(const FitRun& run, const data::FitCase& c, const fs::path& dir,
             const FitCommandOptions& options, std::ostream& out, std::ostream& err) {
  const estimation::FitResult& r = run.result;
  if (!options.quiet) {
    out << run.FullReport();
    out << "  wrote " << (dir / kFitSummaryFile).string() << "\n"
        << "        " << (dir / kResidualsFile).string() << "\n";
    if (r.converged)
      out << "        " << (dir / kFittedDatabaseFile).string() << "\n"
          << "        " << (dir / kFittedStatesFile).string() << "\n"
          << "        " << (dir / "fit_trajectory_<shot>.csv").string()
          << ", fit_stations_<shot>.csv (every shot)\n";
  }
  // The report of a fit that did not converge still shows its residuals.
  const int report_status =
      options.report ? RunReport({dir.string(), options.quiet, ""}, out, err) : kExitOk;
  if (!r.converged) {
    err << "aerofit: error: " << c.path << ": the fit did not converge after " << r.iterations
        << " iteration" << (r.iterations == 1 ? "" : "s") << ": " << r.termination
        << (r.failure.empty() ? "" : "; " + r.failure) << "; last cost "
        << (std::isfinite(r.final_cost) ? data::FormatG(r.final_cost, 6)
                                        : "not computed: " + r.cost_not_computed)
        << "; no database written (" << (dir / kFitSummaryFile).string()
        << " says \"converged\": false)\n";
    return kExitFailure;
  }
  return report_status == kExitOk ? kExitOk : kExitFailure;
}

}  // namespace

int RunFit(const FitCommandOptions& options, std::ostream& out, std::ostream& err) {
  data::FitCase c;
  FitInputs in;
  data::InputRecord inputs;  // the case, its database and tables, the range data
  std::optional<data::OutputGuard> guard;
  fs::path dir;
  FitRun run;
  const auto read = [&]() -> std::optional<int> {
    c = data::ReadFitCase(options.case_path);
    in = MakeFitInputs(c, !options.quiet);
    if (options.threads >= 0) in.options.threads = options.threads;
    dir = OutputFolder(options.out_dir, c.name + "-fit");
    // A campaign of Mach groups: one multiple fit per group (docs/fit-case.md).
    if (HasGroups(c)) return RunGroupFits(c, dir.string(), inputs.files(), options, out, err);
    return std::nullopt;
  };
  // No output may replace an input (docs/case-format.md): a refit of a fit's own
  // database into its folder is refused here, before it runs. Every file a fit may
  // write or remove is listed: the database and states only when it converges,
  // removed as stale when it does not.
  const auto guard_outputs = [&] {
    guard = GuardedOutputs(inputs.files(), FitOutputPaths(dir, c), ReportDirs(options.report, dir));
  };
  const auto fit = [&] {
    if (!options.quiet) {
      int free_terms = 0;
      for (const auto& f : in.free) free_terms += static_cast<int>(f.terms.size());
      out << "aerofit fit: " << c.name << ": " << in.shots.size() << " shot"
          << (in.shots.size() == 1 ? "" : "s") << ", " << free_terms
          << " free aero terms, 12 state parameters per shot\n";
      out.flush();  // the progress lines come from printf
    }
    run = Fit(c, std::move(in));
  };
  return RunPhases(options.case_path,
                   {.read = read,
                    .guard = guard_outputs,
                    .run = fit,
                    .write = [&] { WriteFit(run, dir, *guard); },
                    .print = [&] { return PrintFit(run, c, dir, options, out, err); }},
                   err);
}

}  // namespace aerofit::app

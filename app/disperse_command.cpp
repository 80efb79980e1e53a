#include "app/disperse_command.hpp"

#include <filesystem>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/jobs/disperse_job.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "app/command_phases.hpp"
#include "app/report_command.hpp"
#include "app/simulate_command.hpp"
#ifdef AEROFIT_HAVE_MPI
#include "jobs/disperse_mpi.hpp"
#endif

namespace aerofit::app {

using namespace aerofit::jobs;  // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;

namespace {

// Writes and prints a study (the skeleton's write and print phases, here apart for
// the MPI run's last rank); the exit status.
int Finish(const DisperseRun& run, const fs::path& dir, const DisperseCommandOptions& options,
           std::ostream& out, std::ostream& err) {
  return RunPhases(
      options.case_path,
      {.write =
           [&] {
             RequireFlownSamples(run);
             WriteDisperse(run, dir);
           },
       .print =
           [&] {
             out << run.FullReport();
             const std::vector<fs::path> written = DisperseOutputPaths(dir, run);
             const std::size_t shown = std::min<std::size_t>(written.size(), 12);
             for (std::size_t k = 0; k < shown; ++k)
               out << (k ? "        " : "  wrote ") << written[k].string() << "\n";
             if (written.size() > shown)
               out << "        ... (" << written.size() - shown << " more)\n";
             if (options.report && RunReport({dir.string(), false, ""}, out, err) != kExitOk)
               return int{kExitFailure};
             return int{kExitOk};
           }},
      err);
}

}  // namespace

int RunDisperse(const DisperseCommandOptions& options, std::ostream& out, std::ostream& err) {
  if (options.samples < 1) {
    err << "aerofit: error: --samples: must be at least 1 (got " << options.samples << ")\n";
    return kExitBadInput;
  }
  if (options.threads < 0) {
    err << "aerofit: error: --threads: must be 0 (every core) or more\n";
    return kExitBadInput;
  }
  DisperseOptions o;
  o.samples = options.samples;
  o.seed = options.seed;
  o.threads = options.threads;
  o.sample_files = options.sample_files;
  fs::path dir;
  // No output may replace an input; the folder is named for the case.
  const auto prepare = [&](const DisperseInputs& in) {
    dir = OutputFolder(options.out_dir, in.case_name + "-disperse");
    CheckDisperseMemory(in, o);  // before its outputs are listed (one per sample file)
    GuardedOutputs(in.files, DisperseOutputPaths(dir, in, o), ReportDirs(options.report, dir));
  };
  const auto finish = [&](const DisperseRun& run) { return Finish(run, dir, options, out, err); };
#ifdef AEROFIT_HAVE_MPI
  if (LaunchedByMpi())
    return DisperseOverMpi(options.case_path, options.from_dir, o, prepare, finish, err);
#endif
  DisperseInputs in;
  DisperseRun run;
  return RunPhases(options.case_path,
                   {.read = [&]() -> std::optional<int> {
                      in = ReadDisperseInputs(options.case_path, options.from_dir);
                      return std::nullopt;
                    },
                    .guard = [&] { prepare(in); },
                    .run = [&] { run = Disperse(in, o); },
                    .print = [&] { return finish(run); }},
                   err);
}

}  // namespace aerofit::app

#include "app/replay_command.hpp"

#include <filesystem>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/replay_job.hpp"
#include "app/command_phases.hpp"
#include "app/report_command.hpp"
#include "app/simulate_command.hpp"

namespace aerofit::app {

// What a library user needs too is in aerofit::jobs (jobs/); this file runs the command.
using namespace aerofit::jobs;  // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;

int RunReplay(const ReplayOptions& options, std::ostream& out, std::ostream& err) {
  ReplayInputs in;
  fs::path dir;
  ReplayRun run;
  const auto print = [&] {
    out << run.FullReport();
    const std::vector<fs::path> written = ReplayOutputPaths(dir, run.fit_case);
    for (std::size_t k = 0; k < written.size(); ++k)
      out << (k ? "        " : "  wrote ") << written[k].string() << "\n";
    if (options.report && RunReport({dir.string(), false, ""}, out, err) != kExitOk)
      return int{kExitFailure};
    return int{kExitOk};
  };
  return RunPhases(
      options.case_path,
      {.read = [&]() -> std::optional<int> {
         in = ReadReplayInputs(options.case_path, options.aero_path, options.states_path);
         dir = OutputFolder(options.out_dir, in.fit_case.name + "-replay");
         return std::nullopt;
       },
       .guard =
           [&] {
             GuardedOutputs(in.files, ReplayOutputPaths(dir, in.fit_case),
                            ReportDirs(options.report, dir));
           },
       .run =
           [&] { run = Replay(in.fit_case, in.database.database, in.states, options.aero_path); },
       .write = [&] { WriteReplay(run, dir); },
       .print = print},
      err);
}

}  // namespace aerofit::app

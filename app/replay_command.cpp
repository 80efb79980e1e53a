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

CLI::App* AddReplayCommand(CLI::App& app, ReplayOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Re-fly every shot of a fit case with a fitted database from its fitted initial state");
  cmd->add_option("case", options->case_path, "Fit case (YAML, docs/fit-case.md)")
      ->required()
      ->type_name("CASE.yaml");
  cmd->add_option("--aero", options->aero_path, "Aero database to fly (fitted.aero.yaml of a fit)")
      ->required()
      ->type_name("FITTED.yaml");
  cmd->add_option("--states", options->states_path,
                  "Fitted initial states (default: fitted_states.yaml beside FITTED.yaml)")
      ->type_name("FITTED_STATES.yaml");
  cmd->add_option("-o,--output", options->out_dir,
                  "Output folder (default: ./out/<case name>-replay/); created only on success")
      ->type_name("OUT_DIR");
  cmd->add_flag("--report", options->report,
                "Then write OUT_DIR/report.html and its figures (as aerofit report OUT_DIR)");
  cmd->footer(
      "Writes OUT_DIR/replay_<shot>.csv (the trajectory at the station times) for every shot,\n"
      "OUT_DIR/replay_residuals.csv (the format of the fit's residuals.csv), and per shot\n"
      "replay_trajectory_<shot>.csv and replay_stations_<shot>.csv (docs/report.md).\n"
      "Exit status: 0 ok, 1 integration failed or output not written, 2 bad input.");
  return cmd;
}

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

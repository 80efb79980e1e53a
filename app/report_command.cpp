#include "app/report_command.hpp"

#include <filesystem>

#include "aerofit/data/input_error.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "app/command_phases.hpp"
#include "app/simulate_command.hpp"

namespace aerofit::app {

// What a library user needs too is in aerofit::jobs (jobs/); this file runs the command.
using namespace aerofit::jobs;  // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;

CLI::App* AddReportCommand(CLI::App& app, ReportOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write RUN_DIR/report.html and its figures from the output of a fit, a campaign, a "
      "replay, a reconstruction, a validation, a linear-theory reduction or a dispersion "
      "study");
  cmd->add_option("run_dir", options->run_dir,
                  "Output folder of aerofit fit (or a campaign), replay, reconstruct, validate, "
                  "lintheory or disperse (docs/report.md)")
      ->required()
      ->type_name("RUN_DIR");
  cmd->add_flag("-q,--quiet", options->quiet, "No \"wrote\" line on stdout");
  cmd->footer(
      "Writes RUN_DIR/report.html and RUN_DIR/report/*.png, drawn with python3-matplotlib\n"
      "(AEROFIT_PYTHON: the interpreter, default /usr/bin/python3; AEROFIT_REPORT_SCRIPT:\n"
      "the script, default app/report/aerofit_report.py of the source tree).\n"
      "Exit status: 0 written, 1 python3/matplotlib missing or output not written, 2 bad\n"
      "input (RUN_DIR not the output of fit, replay, reconstruct, validate, lintheory or\n"
      "disperse, a needed file missing or malformed).");
  return cmd;
}

int RunReport(const ReportOptions& options, std::ostream& out, std::ostream& err) {
  const fs::path dir(options.run_dir);
  std::error_code ec;
  const std::string kind =
      options.kind.empty() && fs::is_directory(dir, ec) ? RunKindOf(dir) : options.kind;
  // A campaign's groups: each group's fit page first, so that the groups' page links
  // to them; a group that fails still leaves the others' pages and the groups' page.
  int group_status = kExitOk;
  if (kind == "groups")
    for (const fs::path& g : GroupRunDirs(dir)) {
      const int s = RunReport({g.string(), true, "fit"}, out, err);
      if (s != kExitOk) group_status = s;
    }
  const int status = RunPhases(options.run_dir,
                               {.run =
                                    [&] {
                                      const ReportRun run =
                                          Report(options.run_dir, kind, /*group_pages=*/false);
                                      for (const std::string& w : run.warnings) err << w << "\n";
                                      if (!options.quiet) out << run.FullReport();
                                    }},
                               err);
  if (status != kExitOk) return status;
  return group_status;
}

}  // namespace aerofit::app

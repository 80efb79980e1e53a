#include "app/validate_command.hpp"

#include <cmath>
#include <filesystem>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/validate_job.hpp"
#include "app/command_phases.hpp"
#include "app/report_command.hpp"
#include "app/simulate_command.hpp"

namespace aerofit::app {

// What a library user needs too is in aerofit::jobs (jobs/); this file runs the command.
using namespace aerofit::jobs;  // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;

CLI::App* AddValidateCommand(CLI::App& app, ValidateOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Check an aero database against a case's data: fit each shot's initial state with the "
      "database held, and judge the residuals against the stated sigmas");
  cmd->add_option("case", options->case_path,
                  "Range fit case (docs/fit-case.md) or flight case (docs/flight-case.md), YAML")
      ->required()
      ->type_name("CASE.yaml");
  cmd->add_option("--aero", options->aero_path, "Aero database to check (docs/aero-database.md)")
      ->required()
      ->type_name("DB.yaml");
  cmd->add_option("--tolerance", options->tolerance_sigma,
                  "N: a shot's channel is consistent when its RMS residual/sigma is <= N "
                  "(default 3)")
      ->type_name("N");
  cmd->add_option("-o,--output", options->out_dir,
                  "Output folder (default: ./out/<case name>-validate/)")
      ->type_name("OUT_DIR");
  cmd->add_flag("--report", options->report,
                "Then write OUT_DIR/report.html and its figures (as aerofit report OUT_DIR)");
  cmd->footer(
      "Writes OUT_DIR/validate_summary.json and validate_residuals.csv (docs/validate.md).\n"
      "Exit status: 0 consistent within the tolerance, 1 not consistent (the worst shots,\n"
      "channels and stations are listed) or output or report not written, 2 bad input.");
  return cmd;
}

int RunValidate(const ValidateOptions& options, std::ostream& out, std::ostream& err) {
  ValidateInputs in;
  fs::path dir;
  ValidateRun run;
  const auto read = [&]() -> std::optional<int> {
    if (!std::isfinite(options.tolerance_sigma) || !(options.tolerance_sigma > 0.0)) {
      err << "aerofit: error: --tolerance: must be a positive number of sigmas, got "
          << data::FormatG(options.tolerance_sigma, 6) << "\n";
      return kExitBadInput;
    }
    in = ReadValidateInputs(options.case_path, options.aero_path);
    dir = OutputFolder(options.out_dir, in.case_name + "-validate");
    return std::nullopt;
  };
  const auto print = [&] {
    out << run.FullReport();
    out << "  wrote " << (dir / kValidateSummaryFile).string() << "\n        "
        << (dir / kValidateResidualsFile).string() << "\n";
    if (options.report && RunReport({dir.string(), false, ""}, out, err) != kExitOk)
      return int{kExitFailure};
    return int{run.consistent ? kExitOk : kExitFailure};
  };
  return RunPhases(options.case_path,
                   {.read = read,
                    .guard =
                        [&] {
                          GuardedOutputs(in.files, ValidateOutputPaths(dir),
                                         ReportDirs(options.report, dir));
                        },
                    .run = [&] { run = Validate(in, options.tolerance_sigma); },
                    .write = [&] { WriteValidate(run, dir); },
                    .print = print},
                   err);
}

}  // namespace aerofit::app

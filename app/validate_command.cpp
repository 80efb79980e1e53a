#include "app/validate_command.hpp"

#include <cmath>
#include <filesystem>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/validate_job.hpp"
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
  if (!std::isfinite(options.tolerance_sigma) || !(options.tolerance_sigma > 0.0)) {
    err << "aerofit: error: --tolerance: must be a positive number of sigmas, got "
        << data::FormatG(options.tolerance_sigma, 6) << "\n";
    return kExitBadInput;
  }
  ValidateInputs in;
  fs::path dir;
  try {
    in = ReadValidateInputs(options.case_path, options.aero_path);
    dir = options.out_dir.empty() ? fs::path("out") / (in.case_name + "-validate")
                                  : fs::path(options.out_dir);
    // No output may replace an input (docs/case-format.md).
    data::OutputGuard guard(in.files);
    for (const fs::path& p : ValidateOutputPaths(dir)) guard.AddFile(p, "-o");
    if (options.report) AddReportOutputs(dir, "--report", &guard);
    guard.Check();
  } catch (const data::InputError& e) {
    err << "aerofit: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "aerofit: error: " << options.case_path << ": " << e.what() << "\n";
    return kExitFailure;
  }
  ValidateRun run;
  try {
    run = Validate(in, options.tolerance_sigma);
  } catch (const JobError& e) {
    err << "aerofit: error: " << e.what() << "\n";
    return e.kind() == JobError::Kind::kBadInput ? kExitBadInput : kExitFailure;
  }
  try {
    WriteValidate(run, dir);
  } catch (const std::exception& e) {
    err << "aerofit: error: cannot write the output: " << e.what() << "\n";
    return kExitFailure;
  }
  out << run.FullReport();
  out << "  wrote " << (dir / kValidateSummaryFile).string() << "\n        "
      << (dir / kValidateResidualsFile).string() << "\n";
  if (options.report && RunReport({dir.string(), false, ""}, out, err) != kExitOk)
    return kExitFailure;
  return run.consistent ? kExitOk : kExitFailure;
}

}  // namespace aerofit::app

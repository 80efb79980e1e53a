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

// `aerofit validate CASE.yaml --aero DB.yaml [--tolerance N] [-o OUT_DIR]`: is an aero
// database consistent with a case's data? For a range case (`shots:`) every shot's
// initial state is fitted with the database held fixed (estimation::FitRange with no
// free coefficient), the fitted state is flown through every station, and the
// residuals are judged per shot and channel against the stated sigmas
// (docs/validate.md). For a flight case (`flights:`) every flight is reconstructed
// with the database held and judged the same way (aerofit/jobs/validate_job.hpp). Writes
// OUT_DIR/validate_summary.json and OUT_DIR/validate_residuals.csv (the columns of the fit's
// residuals.csv), and with --report OUT_DIR/report.html (docs/report.md).
#pragma once

#include <ostream>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace aerofit::app {

struct ValidateOptions {
  std::string case_path;
  std::string aero_path;
  /// N: a shot's channel is consistent when the RMS of its normalised residuals
  /// (residual / sigma) is at most N.
  double tolerance_sigma = 3.0;
  std::string out_dir;  // empty: ./out/<case name>-validate/
  bool report = false;  // then write OUT_DIR/report.html (app/report_command.hpp)
};

/// Registers the subcommand; `options` receives its arguments.
CLI::App* AddValidateCommand(CLI::App& app, ValidateOptions* options);

/// Runs the command. Exit status (app::ExitStatus): 0 the database is consistent
/// with every shot within the tolerance; 1 it is not (the worst shots, channels and
/// stations are listed), or the output (or the report) could not be written; 2 bad input (one line
/// "aerofit: error: FILE:LINE: KEY: message", nothing written), among it a database
/// whose reference (length, area, axis lengths, rate non-dimensionalisation, centre
/// of mass) is not the case's.
int RunValidate(const ValidateOptions& options, std::ostream& out, std::ostream& err);

}  // namespace aerofit::app

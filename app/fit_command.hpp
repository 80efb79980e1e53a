// `aerofit fit CASE.yaml [-o OUT_DIR] [--quiet]`: read a fit case
// (docs/fit-case.md), fit the free aero coefficients and each shot's initial state
// to the range data (estimation::FitRange), and write OUT_DIR/fitted.aero.yaml (only
// when the fit converged), fitted_states.yaml (likewise), fit_summary.json and
// residuals.csv; a readable report on stdout.
#pragma once

#include <ostream>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace aerofit::app {

struct FitCommandOptions {
  std::string case_path;
  std::string out_dir;  // empty: ./out/<case name>-fit/
  bool quiet = false;   // no progress and no report on stdout
  bool report = false;  // then write OUT_DIR/report.html (app/report_command.hpp)
  int threads = -1;     // --threads N; < 0: the case's settings.threads (0: every core)
};

/// Registers the subcommand; `options` receives its arguments.
CLI::App* AddFitCommand(CLI::App& app, FitCommandOptions* options);

/// Runs the command. Exit status (app::ExitStatus): 0 converged and written; 1 the
/// fit did not converge (fit_summary.json and residuals.csv are written, marked
/// "converged": false, and no database), or an output could not be written; 2 bad
/// input (one line "aerofit: error: FILE:LINE: KEY: message", nothing written).
int RunFit(const FitCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace aerofit::app

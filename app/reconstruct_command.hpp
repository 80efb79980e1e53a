// `aerofit reconstruct CASE.yaml [-o OUT_DIR] [--quiet]`: read a flight case
// (docs/flight-case.md), reconstruct each flight by multiple shooting
// (estimation::Reconstruct, docs/reconstruct.md) and write OUT_DIR/
// reconstructed.aero.yaml (only when converged), trajectory_<flight>.csv,
// residuals.csv and reconstruct_summary.json; a readable report on stdout, and with
// --report OUT_DIR/report.html (docs/report.md).
#pragma once

#include <ostream>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace aerofit::app {

struct ReconstructCommandOptions {
  std::string case_path;
  std::string out_dir;  // empty: ./out/<case name>-reconstruct/
  bool quiet = false;   // no progress lines and no report on stdout
  bool report = false;  // then write OUT_DIR/report.html (app/report_command.hpp)
  int threads = 0;      // evaluating the segments; 0: every core
};

CLI::App* AddReconstructCommand(CLI::App& app, ReconstructCommandOptions* options);

/// Exit status: 0 converged and written; 1 not converged (summary and residuals
/// written, marked "converged": false, no database) or an output not written; 2 bad
/// input (one line naming file, line and key or column; nothing written). With
/// `report`, also 1 when the report could not be written.
int RunReconstruct(const ReconstructCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace aerofit::app

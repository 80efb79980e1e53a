// `aerofit disperse CASE.yaml --from FIT_DIR [--samples N] [--seed S] [--threads K]
// [--sample-files] [-o OUT_DIR] [--report]`: Monte Carlo replays of a fit case's shots
// drawing the fitted aero terms from the fit's covariance and the case's stated
// `dispersions:` (docs/disperse.md); writes the percentile envelopes, the
// last-station scatter and disperse_summary.json.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace aerofit::app {

struct DisperseCommandOptions {
  std::string case_path;
  std::string from_dir;
  int samples = 1000;
  std::uint64_t seed = 1;
  int threads = 0;  // 0: every core
  bool sample_files = false;
  std::string out_dir;  // empty: ./out/<case name>-disperse/
  bool report = false;
};

CLI::App* AddDisperseCommand(CLI::App& app, DisperseCommandOptions* options);

/// Exit status: 0 ok; 1 the fitted flight failed, every sample failed, or the output
/// could not be written; 2 bad input. Nothing is written unless the study ran.
int RunDisperse(const DisperseCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace aerofit::app

// `aerofit replay CASE.yaml --aero FITTED.yaml [--states FITTED_STATES.yaml]
// [-o OUT_DIR]`: fly every shot of a fit case with the given aero database from its
// fitted initial state (fitted_states.yaml, written by `aerofit fit`), and write each
// shot's trajectory at its station times (replay_<shot>.csv) and the residuals
// against the data (replay_residuals.csv, the format of residuals.csv).
#pragma once

#include <ostream>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace aerofit::app {

struct ReplayOptions {
  std::string case_path;
  std::string aero_path;
  std::string states_path;  // empty: fitted_states.yaml beside the aero database
  std::string out_dir;      // empty: ./out/<case name>-replay/
  bool report = false;      // then write OUT_DIR/report.html (app/report_command.hpp)
};

/// Registers the subcommand; `options` receives its arguments.
CLI::App* AddReplayCommand(CLI::App& app, ReplayOptions* options);

/// Runs the command. Exit status (app::ExitStatus): 0 ok; 1 an integration failed or
/// the output could not be written; 2 bad input. Nothing is written unless every
/// shot flies, and then all files appear together.
int RunReplay(const ReplayOptions& options, std::ostream& out, std::ostream& err);

}  // namespace aerofit::app

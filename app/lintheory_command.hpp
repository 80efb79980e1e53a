// `aerofit lintheory FIT_CASE.yaml [-o OUT_DIR]`: the linear-theory reduction of every
// shot of a fit case separately (estimation::ReduceShot, docs/linear-theory.md), as
// ranges reduce a shot before any 6-DOF fit: OUT_DIR/lintheory.csv (one row per
// shot, shaped like DREV-TM-9703's Table VII), lintheory.json (every value with its
// 1-sigma, the arms, the notes, the reference settings), and a table on stdout.
#pragma once

#include <ostream>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace aerofit::app {

struct LintheoryOptions {
  std::string case_path;
  std::string out_dir;  // empty: ./out/<case name>-lintheory/
  bool quiet = false;
  bool report = false;  // then OUT_DIR/report.html (aerofit report OUT_DIR)
};

CLI::App* AddLintheoryCommand(CLI::App& app, LintheoryOptions* options);

/// Exit status: 0 every shot reduced (a shot without epicyclic motion still counts,
/// with its note); 1 a shot's reduction failed (the others are still written), or
/// an output could not be written; 2 bad input (one FILE:LINE: KEY line, nothing
/// written).
int RunLintheory(const LintheoryOptions& options, std::ostream& out, std::ostream& err);

}  // namespace aerofit::app

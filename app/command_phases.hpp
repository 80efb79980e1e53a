// The one skeleton of every command (docs/decisions.md, "One command skeleton"):
// read the inputs, guard the outputs, run the job, write, print. Each phase is a
// callable; RunPhases calls them in order and turns what one throws into the
// command line's contract, in one place: one line "aerofit: error: ..." on `err`
// and the exit status (ExitStatus). What each command does is in its phases; how a
// failure is told is here.
//
//  phase  | data::InputError | jobs::JobError         | another std::exception
//  read,  | 2, its text      | 2 or 1 (its kind)      | 1, "INPUT: text" (a bug: every
//  guard  |                  |                        |   reader throws InputError)
//  run    | 2, its text      | 2 or 1 (its kind)      | 1, its text
//  write  | 2, its text      | 2 or 1 (its kind)      | 1, "cannot write the output: text"
//  print  | not caught: printing reports nothing of its own
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "aerofit/data/output_guard.hpp"

namespace aerofit::app {

/// Exit status of every command.
enum ExitStatus : int {
  kExitOk = 0,
  kExitFailure = 1,   // the job failed (an integration, a fit that did not converge),
                      // or an output could not be written
  kExitBadInput = 2,  // bad input: one line "aerofit: error: FILE:LINE: KEY: message"
};

struct CommandPhases {
  /// Reads the inputs. An exit status ends the command there: a refusal it has told
  /// itself, or a command that hands over to another skeleton (a campaign's group
  /// fits, the kinematic mode). Absent: nothing to read.
  std::function<std::optional<int>()> read = nullptr;
  /// Checks, before anything runs, that no output would replace an input
  /// (docs/case-format.md; GuardedOutputs). Absent: nothing to check.
  std::function<void()> guard = nullptr;
  /// Runs the job. Absent: nothing to run (the inputs are the result).
  std::function<void()> run = nullptr;
  /// Writes the outputs: all of them or none (data::AtomicFileSet).
  std::function<void()> write = nullptr;
  /// Prints the result and gives the exit status (kExitFailure for a result that is
  /// written but not a success: a fit that did not converge). Absent: kExitOk.
  std::function<int()> print = nullptr;
};

/// OUT_DIR: the folder given with -o, else out/<default_name>.
std::filesystem::path OutputFolder(const std::string& given, const std::string& default_name);

/// The guard of a command's outputs, checked: `outputs` under the key -o, and the
/// report's files (report.html, report/) in each of `report_dirs` under --report.
/// Throws data::InputError naming the input that one of them would replace.
data::OutputGuard GuardedOutputs(const std::vector<std::string>& inputs,
                                 const std::vector<std::filesystem::path>& outputs,
                                 const std::vector<std::filesystem::path>& report_dirs = {});

/// The folders whose report a command writes: {dir} with --report, else none.
inline std::vector<std::filesystem::path> ReportDirs(bool report,
                                                     const std::filesystem::path& dir) {
  return report ? std::vector<std::filesystem::path>{dir} : std::vector<std::filesystem::path>{};
}

/// Runs the phases in order; the first that fails ends the command with its error
/// line on `err` and its exit status. `input_path` names the input in the line of an
/// unexpected failure while reading.
int RunPhases(const std::string& input_path, const CommandPhases& phases, std::ostream& err);

}  // namespace aerofit::app

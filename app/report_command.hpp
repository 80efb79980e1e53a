// `aerofit report RUN_DIR [--quiet]`: the report of a fit, a replay, a
// reconstruction or a validation (docs/report.md), the kind told by the files the
// folder holds (fit_summary.json, replay_residuals.csv, reconstruct_summary.json,
// validate_summary.json, lintheory.json of aerofit lintheory, groups.json of a fit
// with Mach groups), made from the run's own output files only, so that it can
// be rebuilt at any time without refitting: RUN_DIR/report.html and its figures in
// RUN_DIR/report/. `--report` on fit, replay, reconstruct and validate calls it at
// the end of the run.
//
// The job itself is jobs::Report (jobs/report_job.hpp).
#pragma once

#include <filesystem>
#include <ostream>
#include <string>

#include "jobs/report_job.hpp"  // AddReportOutputs

namespace CLI {
class App;
}  // namespace CLI

namespace aerofit::app {

struct ReportOptions {
  std::string run_dir;
  bool quiet = false;  // no "wrote" line on stdout
  /// The kind of run (fit, replay, reconstruct, validate, lintheory, groups); empty:
  /// told by the files RUN_DIR holds. "groups" also makes the page of every
  /// group_<name>/ folder with a fit_summary.json.
  std::string kind;
};

/// Registers the subcommand; `options` receives its arguments.
CLI::App* AddReportCommand(CLI::App& app, ReportOptions* options);

/// Runs the command. Exit status (app::ExitStatus): 0 written; 1 python3 or
/// matplotlib missing, the script failed, or the output could not be written; 2 bad
/// input: RUN_DIR is not the output of fit, replay, reconstruct or validate, an
/// output of the report would replace one of the run's files it reads (every file
/// in RUN_DIR but report.html: aerofit/data/output_guard.hpp), or a file the report needs
/// is missing or malformed (one line "aerofit: error:
/// FILE[:LINE]: message"). All figures and the page are made in a temporary folder
/// in RUN_DIR and moved into place together (report.html last, by a rename), so a
/// failure leaves the previous report, or none, and nothing half-written.
int RunReport(const ReportOptions& options, std::ostream& out, std::ostream& err);

}  // namespace aerofit::app

// The `report` job (docs/report.md): the report of a fit, a replay, a
// reconstruction, a validation, a linear-theory reduction, a campaign or a Monte
// Carlo study, the kind told by the files the folder holds (fit_summary.json,
// replay_residuals.csv, reconstruct_summary.json, validate_summary.json,
// groups.json, lintheory.json, disperse_summary.json), made from the run's own
// output files only, so that it can be rebuilt at any time without refitting:
// RUN_DIR/report.html and its figures in RUN_DIR/report/.
//
// The figures are drawn by app/report/aerofit_report.py with Debian's
// python3-matplotlib (Agg backend). The job finds the script in the source tree the
// library was built from (AEROFIT_SOURCE_DIR) unless the environment variable
// AEROFIT_REPORT_SCRIPT names it, and runs it with /usr/bin/python3 unless
// AEROFIT_PYTHON names another interpreter. It evaluates the fitted coefficient
// curves itself (aerofit/jobs/summaries/report_curves.hpp) and hands them to the script as JSON.
// `aerofit report`, `--report` of the other commands, and aerofit.report of the
// Python module call it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "aerofit/data/output_guard.hpp"
#include "aerofit/jobs/job_error.hpp"

namespace aerofit::jobs {

/// A report written.
struct ReportRun {
  std::filesystem::path html;  // RUN_DIR/report.html
  std::string kind;            // fit, replay, reconstruct, validate, lintheory, groups, disperse
  int figures = 0;             // in RUN_DIR/report/
  /// The script's "aerofit: warning: ..." lines (a figure it could not draw).
  std::vector<std::string> warnings;
  /// A campaign's groups whose page failed, each as the error it raised; the
  /// groups' page and the other groups' pages are written.
  struct GroupFailure {
    JobError::Kind kind;
    std::string message;  // the error line without "aerofit: error: "
  };
  std::vector<GroupFailure> group_failures;
  std::vector<ReportRun> groups;  // the groups' pages written (group_pages)

  /// "aerofit report: wrote RUN_DIR/report.html (N figures in RUN_DIR/report)".
  std::string FullReport() const;
};

/// Writes the report of the run in `run_dir`; `kind` empty: told by the files it
/// holds ("groups" also makes the page of every group_<name>/ with a
/// fit_summary.json). All figures and the page are made in a temporary folder in
/// RUN_DIR and moved into place together (report.html last, by a rename), so a
/// failure leaves the previous report, or none, and nothing half-written. Throws
/// data::InputError for a file the report needs that is malformed; JobError
/// kBadInput when RUN_DIR is not a run's folder or an output would replace one of
/// the run's files, kFailed when python3 or matplotlib is missing, the script
/// fails, or the output cannot be written. A message may hold several lines (the
/// script's own error lines), each but the first beginning "aerofit: error: ".
/// `group_pages` false: a campaign's page only (the command makes the groups' pages
/// itself, to report each failure as it comes).
ReportRun Report(const std::string& run_dir, const std::string& kind = "", bool group_pages = true);

/// The kind of run `dir` holds, from its files ("" when none).
std::string RunKindOf(const std::filesystem::path& dir);

/// A campaign's group folders with a fit (group_<name>/fit_summary.json), sorted.
std::vector<std::filesystem::path> GroupRunDirs(const std::filesystem::path& dir);

/// Declares to `guard` what a report of `dir` writes or replaces: report.html (by a
/// rename, no temporary), the figures folder report/ and the staging folders beside
/// it; `key` names the option that asks for it ("--report", "RUN_DIR").
void AddReportOutputs(const std::filesystem::path& dir, const std::string& key,
                      data::OutputGuard* guard);

}  // namespace aerofit::jobs

#include "app/lintheory_command.hpp"

#include <filesystem>
#include <optional>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/data/result_manifest.hpp"
#include "aerofit/jobs/fit_inputs.hpp"
#include "aerofit/jobs/fit_summary.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/lintheory_job.hpp"
#include "app/report_command.hpp"
#include "app/simulate_command.hpp"
#include "data/created_directories.hpp"
#include "data/input_record.hpp"

namespace aerofit::app {

// What a library user needs too is in aerofit::jobs (jobs/); this file runs the command.
using namespace aerofit::jobs;  // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;

namespace {
constexpr char kCsvFile[] = "lintheory.csv";
constexpr char kJsonFile[] = "lintheory.json";
}  // namespace

CLI::App* AddLintheoryCommand(CLI::App& app, LintheoryOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "lintheory",
      "Linear-theory reduction of each range shot of a fit case: drag, the tricyclic arms, "
      "roll, swerve, C_m_alpha, C_m(q+alpha_dot), C_N_alpha, Magnus and S_g with 1-sigma");
  cmd->add_option("case", options->case_path, "Fit case (YAML, docs/fit-case.md)")
      ->required()
      ->type_name("CASE.yaml");
  cmd->add_option("-o,--out", options->out_dir, "Output folder (default out/<case name>-lintheory)")
      ->type_name("OUT_DIR");
  cmd->add_flag("--quiet", options->quiet, "No table on stdout");
  cmd->add_flag("--report", options->report,
                "Then write OUT_DIR/report.html and its figures (as aerofit report OUT_DIR)");
  return cmd;
}

int RunLintheory(const LintheoryOptions& options, std::ostream& out, std::ostream& err) {
  data::FitCase c;
  FitInputs in;
  data::InputRecord inputs;
  fs::path dir;
  try {
    c = data::ReadFitCase(options.case_path);
    in = MakeFitInputs(c, false);
    dir = options.out_dir.empty() ? fs::path("out") / (c.name + "-lintheory")
                                  : fs::path(options.out_dir);
    data::OutputGuard guard(inputs.files());
    guard.AddFile(dir / kCsvFile, "-o");
    guard.AddFile(dir / kJsonFile, "-o");
    guard.AddFile(dir / data::ManifestFileName("lintheory"), "-o");
    if (options.report) AddReportOutputs(dir, "--report", &guard);
    guard.Check();
  } catch (const data::InputError& e) {
    err << "aerofit: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "aerofit: error: " << options.case_path << ": " << e.what() << "\n";
    return kExitFailure;
  }
  LinearTheoryRun run;
  try {
    run = LinearTheory(c, std::move(in));
  } catch (const JobError& e) {
    err << "aerofit: error: " << e.what() << "\n";
    return e.kind() == JobError::Kind::kBadInput ? kExitBadInput : kExitFailure;
  }
  const std::vector<estimation::LinearReduction>& shots = run.shots;
  const bool all_ok = run.AllReduced();
  try {
    data::CreatedDirectories created(dir);
    data::AtomicFileSet files;
    files.Write((dir / kCsvFile).string(), run.TableCsv());
    files.Write((dir / kJsonFile).string(), run.SummaryJson());
    files.Seal(dir / data::ManifestFileName("lintheory"), "lintheory");
    files.Commit();
    created.Keep();
  } catch (const std::exception& e) {
    err << "aerofit: error: " << dir.string() << ": " << e.what() << "\n";
    return kExitFailure;
  }
  if (!options.quiet) {
    out << run.FullReport() << "  written: " << (dir / kCsvFile).string() << ", "
        << (dir / kJsonFile).string() << "\n";
  }
  for (const auto& r : shots)
    if (!r.ok)
      err << "aerofit: shot " << r.shot
          << ": not reduced: " << (r.notes.empty() ? "" : r.notes.back()) << "\n";
  const int report_status =
      options.report ? RunReport({dir.string(), options.quiet, "lintheory"}, out, err) : kExitOk;
  return all_ok && report_status == kExitOk ? kExitOk : kExitFailure;
}

}  // namespace aerofit::app

#include "app/lintheory_command.hpp"

#include <filesystem>
#include <optional>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/data/result_manifest.hpp"
#include "aerofit/jobs/fit_inputs.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/lintheory_job.hpp"
#include "aerofit/jobs/summaries/fit_summary.hpp"
#include "app/command_phases.hpp"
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

int RunLintheory(const LintheoryOptions& options, std::ostream& out, std::ostream& err) {
  data::FitCase c;
  FitInputs in;
  data::InputRecord inputs;
  fs::path dir;
  LinearTheoryRun run;
  const auto outputs = [&] {
    return std::vector<fs::path>{dir / kCsvFile, dir / kJsonFile,
                                 dir / data::ManifestFileName("lintheory")};
  };
  const auto write = [&] {
    data::CreatedDirectories created(dir);
    data::AtomicFileSet files;
    files.Write((dir / kCsvFile).string(), run.TableCsv());
    files.Write((dir / kJsonFile).string(), run.SummaryJson());
    files.Seal(dir / data::ManifestFileName("lintheory"), "lintheory");
    files.Commit();
    created.Keep();
  };
  const auto print = [&] {
    if (!options.quiet) {
      out << run.FullReport() << "  written: " << (dir / kCsvFile).string() << ", "
          << (dir / kJsonFile).string() << "\n";
    }
    for (const auto& r : run.shots)
      if (!r.ok)
        err << "aerofit: shot " << r.shot
            << ": not reduced: " << (r.notes.empty() ? "" : r.notes.back()) << "\n";
    const int report_status =
        options.report ? RunReport({dir.string(), options.quiet, "lintheory"}, out, err) : kExitOk;
    return run.AllReduced() && report_status == kExitOk ? kExitOk : kExitFailure;
  };
  return RunPhases(
      options.case_path,
      {.read = [&]() -> std::optional<int> {
         c = data::ReadFitCase(options.case_path);
         in = MakeFitInputs(c, false);
         dir = OutputFolder(options.out_dir, c.name + "-lintheory");
         return std::nullopt;
       },
       .guard = [&] { GuardedOutputs(inputs.files(), outputs(), ReportDirs(options.report, dir)); },
       .run = [&] { run = LinearTheory(c, std::move(in)); },
       .write = write,
       .print = print},
      err);
}

}  // namespace aerofit::app

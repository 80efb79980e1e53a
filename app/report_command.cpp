#include "app/report_command.hpp"

#include <filesystem>

#include "aerofit/data/input_error.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "app/command_phases.hpp"
#include "app/simulate_command.hpp"

namespace aerofit::app {

// What a library user needs too is in aerofit::jobs (jobs/); this file runs the command.
using namespace aerofit::jobs;  // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;

int RunReport(const ReportOptions& options, std::ostream& out, std::ostream& err) {
  const fs::path dir(options.run_dir);
  std::error_code ec;
  const std::string kind =
      options.kind.empty() && fs::is_directory(dir, ec) ? RunKindOf(dir) : options.kind;
  // A campaign's groups: each group's fit page first, so that the groups' page links
  // to them; a group that fails still leaves the others' pages and the groups' page.
  int group_status = kExitOk;
  if (kind == "groups")
    for (const fs::path& g : GroupRunDirs(dir)) {
      const int s = RunReport({g.string(), true, "fit"}, out, err);
      if (s != kExitOk) group_status = s;
    }
  const int status = RunPhases(options.run_dir,
                               {.run =
                                    [&] {
                                      const ReportRun run =
                                          Report(options.run_dir, kind, /*group_pages=*/false);
                                      for (const std::string& w : run.warnings) err << w << "\n";
                                      if (!options.quiet) out << run.FullReport();
                                    }},
                               err);
  if (status != kExitOk) return status;
  return group_status;
}

}  // namespace aerofit::app

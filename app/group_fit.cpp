#include "app/group_fit.hpp"

#include <filesystem>
#include <functional>
#include <optional>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/jobs/campaign_job.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "app/command_phases.hpp"
#include "app/report_command.hpp"
#include "app/simulate_command.hpp"

namespace aerofit::app {

// What a library user needs too is in aerofit::jobs (jobs/); this file runs the command.
using namespace aerofit::jobs;  // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;

int RunGroupFits(const data::FitCase& c, const std::string& dir_text,
                 const std::vector<std::string>& inputs, const FitCommandOptions& options,
                 std::ostream& out, std::ostream& err) {
  const fs::path dir(dir_text);
  std::optional<data::OutputGuard> guard;
  CampaignRun run;
  // The groups' page and each group's fit page.
  std::vector<fs::path> report_dirs;
  if (options.report) {
    for (const auto& n : GroupNames(c)) report_dirs.push_back(dir / ("group_" + n));
    report_dirs.push_back(dir);
  }
  const auto fit = [&] {
    const auto progress = [&out](const std::string& line) {
      out << line;
      out.flush();  // the fit's own progress lines come from printf
    };
    run = FitCampaign(c, options.threads,
                      options.quiet ? std::function<void(const std::string&)>() : progress);
  };
  const auto print = [&] {
    if (!options.quiet)
      out << run.FullReport() << "  wrote " << (dir / kGroupTableCsvFile).string() << ", "
          << (dir / kGroupTableJsonFile).string() << " and group_<name>/ per group\n";
    for (const GroupFit& g : run.groups)
      if (!g.run.result.converged)
        err << "aerofit: error: " << c.path << ": group " << g.name
            << ": the fit did not converge: " << g.run.result.termination << "\n";
    // The groups' page and each group's fit page, converged or not.
    const int report_status =
        options.report ? RunReport({dir.string(), options.quiet, "groups"}, out, err) : kExitOk;
    return run.AllConverged() && report_status == kExitOk ? kExitOk : kExitFailure;
  };
  return RunPhases(
      c.path,
      {.guard = [&] { guard = GuardedOutputs(inputs, CampaignOutputPaths(dir, c), report_dirs); },
       .run = fit,
       .write = [&] { WriteCampaign(run, dir, *guard); },
       .print = print},
      err);
}

}  // namespace aerofit::app

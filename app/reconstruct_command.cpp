#include "app/reconstruct_command.hpp"

#include <filesystem>
#include <optional>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/kinematic_job.hpp"
#include "aerofit/jobs/reconstruct_job.hpp"
#include "app/command_phases.hpp"
#include "app/report_command.hpp"
#include "app/simulate_command.hpp"
#include "data/input_record.hpp"

namespace aerofit::app {

// What a library user needs too is in aerofit::jobs (jobs/); this file runs the command.
using namespace aerofit::jobs;  // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;

namespace {

/// `mode: kinematic` (docs/kinematic.md): the IMU as the input, one flight.
int RunKinematicReconstruct(const data::FlightCase& c, const ReconstructCommandOptions& options,
                            const std::vector<std::string>& input_files, std::ostream& out,
                            std::ostream& err) {
  const fs::path dir = OutputFolder(options.out_dir, c.name + "-reconstruct");
  KinematicRun run;
  const auto guard = [&] {
    if (options.report)
      throw data::InputError(c.path, c.mode_line, "--report",
                             "the report reads 6-DOF reconstructions; the kinematic mode's "
                             "tables are its trajectory and summary files");
    // Checked before the fit as after it (WriteKinematicChecked): nothing may
    // replace an input.
    GuardedOutputs(input_files, ReconstructOutputPaths(dir, c));
  };
  const auto reconstruct = [&] {
    if (!options.quiet) {
      out << "aerofit reconstruct: " << c.name << ": kinematic mode (the IMU as the input), flight "
          << c.flights.at(0).id << "\n";
      out.flush();
    }
    run = ReconstructKinematic(c, MakeKinematicInputs(c, !options.quiet));
    run.input_files = input_files;
  };
  const auto print = [&] {
    if (!options.quiet) {
      out << run.FullReport();
      out << "  wrote " << (dir / kReconstructSummaryFile).string() << "\n";
    }
    if (!run.result.converged) {
      err << "aerofit: error: " << c.path
          << ": the kinematic reconstruction did not converge after " << run.result.iterations
          << " iterations: " << run.result.termination << "; no database written\n";
      return int{kExitFailure};
    }
    return int{kExitOk};
  };
  return RunPhases(options.case_path,
                   {.guard = guard,
                    .run = reconstruct,
                    .write = [&] { WriteKinematicChecked(run, dir); },
                    .print = print},
                   err);
}

// What `aerofit reconstruct` prints of a written reconstruction, then its report; the
// exit status.
int PrintReconstruct(const ReconstructRun& run, const data::FlightCase& c, const fs::path& dir,
                     const ReconstructCommandOptions& options, std::ostream& out,
                     std::ostream& err) {
  const estimation::ReconstructResult& r = run.result;
  if (!options.quiet) {
    out << run.FullReport();
    out << "  wrote " << (dir / kReconstructSummaryFile).string() << "\n        "
        << (dir / kReconstructResidualsFile).string() << "\n        "
        << (dir / "trajectory_<flight>.csv").string() << "\n";
    if (r.converged) out << "        " << (dir / kReconstructedDatabaseFile).string() << "\n";
  }
  // The report of a reconstruction that did not converge still shows its residuals.
  const int report_status =
      options.report ? RunReport({dir.string(), options.quiet, ""}, out, err) : kExitOk;
  if (!r.converged) {
    err << "aerofit: error: " << c.path << ": the reconstruction did not converge after "
        << r.iterations << " iterations: " << r.termination << "; no database written ("
        << (dir / kReconstructSummaryFile).string() << " says \"converged\": false)\n";
    return kExitFailure;
  }
  return report_status == kExitOk ? kExitOk : kExitFailure;
}

}  // namespace

int RunReconstruct(const ReconstructCommandOptions& options, std::ostream& out, std::ostream& err) {
  data::FlightCase c;
  ReconstructInputs in;
  data::InputRecord inputs;  // the case, its database and tables, the flight data
  std::optional<data::OutputGuard> guard;
  fs::path dir;
  ReconstructRun run;
  const auto read = [&]() -> std::optional<int> {
    c = data::ReadFlightCase(options.case_path);
    if (c.mode == data::FlightMode::kKinematic) {
      const std::vector<std::string> files = inputs.files();
      return RunKinematicReconstruct(c, options, files, out, err);
    }
    in = MakeReconstructInputs(c, !options.quiet);
    in.options.threads = options.threads;
    dir = OutputFolder(options.out_dir, c.name + "-reconstruct");
    return std::nullopt;
  };
  const auto reconstruct = [&] {
    if (!options.quiet) {
      out << "aerofit reconstruct: " << c.name << ": " << in.flights.size() << " flight"
          << (in.flights.size() == 1 ? "" : "s") << ", " << in.options.segments
          << " segments each\n";
      out.flush();
    }
    run = Reconstruct(c, std::move(in));
  };
  return RunPhases(options.case_path,
                   {.read = read,
                    // No output may replace an input (docs/case-format.md), the database that a
                    // reconstruction that does not converge removes as stale among them.
                    .guard =
                        [&] {
                          guard = GuardedOutputs(inputs.files(), ReconstructOutputPaths(dir, c),
                                                 ReportDirs(options.report, dir));
                        },
                    .run = reconstruct,
                    .write = [&] { WriteReconstruct(run, dir, *guard); },
                    .print = [&] { return PrintReconstruct(run, c, dir, options, out, err); }},
                   err);
}

}  // namespace aerofit::app

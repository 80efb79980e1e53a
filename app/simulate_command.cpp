#include "app/simulate_command.hpp"

#include <filesystem>
#include <stdexcept>
#include <vector>

#include "aerofit/data/case_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/simulate_job.hpp"
#include "data/input_record.hpp"

namespace aerofit::app {

// What a library user needs too is in aerofit::jobs (jobs/); this file runs the command.
using namespace aerofit::jobs;  // NOLINT(google-build-using-namespace)
namespace {

namespace fs = std::filesystem;

}  // namespace

int RunSimulate(const SimulateOptions& options, std::ostream& out, std::ostream& err) {
  data::CaseFile c;
  data::InputRecord inputs;  // the case, its database and tables
  const RangeDataOptions& range = options.range_data;
  const FlightDataOptions& flight = options.flight_data;
  SimulateJobOptions job;
  fs::path dir;
  SimulateRun run;
  return RunPhases(options.case_path,
                   {.read = [&]() -> std::optional<int> {
                      c = data::ReadCase(options.case_path);
                      if (!range.path.empty()) job.range_data = range;
                      if (!flight.path.empty()) job.flight_data = flight;
                      job.noise_seed = range.noise_seed;  // --noise-seed, for both
                      if (const std::string bad = CheckSimulateJobOptions(c, job); !bad.empty()) {
                        err << "aerofit: error: " << bad << " (see aerofit simulate --help)\n";
                        return kExitBadInput;
                      }
                      dir = OutputFolder(options.out_dir, c.name);
                      return std::nullopt;
                    },
                    // No output may replace an input, nor another output (docs/case-format.md).
                    .guard = [&] { CheckSimulateOutputs(inputs.files(), dir, job); },
                    .run = [&] { run = RunSimulateJob(c, job); },
                    .write = [&] { WriteSimulate(run, dir); },
                    .print =
                        [&] {
                          const std::vector<fs::path> written = SimulateOutputPaths(dir, job);
                          out << run.FullReport() << "  wrote " << written[0].string() << "\n"
                              << "        " << written[1].string() << "\n";
                          if (run.range_data)
                            out << "        " << range.path << " (range data, "
                                << run.range_data->stations.size() << " stations, shot "
                                << run.range_data->shot << ")\n";
                          if (run.flight_data)
                            out << "        " << flight.path << " (flight data, "
                                << run.flight_data->rows.size() << " rows, "
                                << data::FormatG(run.flight_data->rows.front().t_s, 6) << " to "
                                << data::FormatG(run.flight_data->rows.back().t_s, 6) << " s)\n";
                          return int{kExitOk};
                        }},
                   err);
}

}  // namespace aerofit::app

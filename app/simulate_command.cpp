#include "app/simulate_command.hpp"

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>

#include "data/atomic_file.hpp"
#include "data/case_file.hpp"
#include "data/created_directories.hpp"
#include "data/flight_data.hpp"
#include "data/input_error.hpp"
#include "data/input_record.hpp"
#include "data/numbers.hpp"
#include "data/output_guard.hpp"
#include "jobs/job_error.hpp"
#include "jobs/simulate_job.hpp"

namespace aerofit::app {

// What a library user needs too is in aerofit::jobs (jobs/); this file runs the command.
using namespace aerofit::jobs;  // NOLINT(google-build-using-namespace)
namespace {

namespace fs = std::filesystem;

}  // namespace

CLI::App* AddSimulateCommand(CLI::App& app, SimulateOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Fly one case: read CASE.yaml, integrate, write the trajectory and a summary");
  cmd->add_option("case", options->case_path, "Case file (YAML, docs/case-format.md)")
      ->required()
      ->type_name("CASE.yaml");
  cmd->add_option("-o,--output", options->out_dir,
                  "Output folder (default: ./out/<case name>/); created only on success")
      ->type_name("OUT_DIR");
  AddRangeDataOptions(cmd, &options->range_data);
  AddFlightDataOptions(cmd, &options->flight_data);
  // --noise-seed seeds the range data's noise and the flight data's: it needs one.
  CLI::Option* seed = cmd->get_option("--noise-seed");
  seed->remove_needs(cmd->get_option("--range-data"));
  cmd->parse_complete_callback([cmd] {
    if (cmd->count("--noise-seed") > 0 && cmd->count("--range-data") == 0 &&
        cmd->count("--flight-data") == 0)
      throw CLI::RequiresError("--noise-seed", "--range-data or --flight-data");
  });
  cmd->footer(
      "Writes OUT_DIR/trajectory.csv and OUT_DIR/simulate_summary.json (and OUT.csv with\n"
      "--range-data or --flight-data).\n"
      "Exit status: 0 ok, 1 integration failed or output not written, 2 bad input.");
  return cmd;
}

int RunSimulate(const SimulateOptions& options, std::ostream& out, std::ostream& err) {
  data::CaseFile c;
  data::InputRecord inputs;  // the case, its database and tables
  try {
    c = data::ReadCase(options.case_path);
  } catch (const data::InputError& e) {
    err << "aerofit: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    // Not expected (every reader reports InputError); a bug, but still one line.
    err << "aerofit: error: " << options.case_path << ": " << e.what() << "\n";
    return kExitFailure;
  }
  const RangeDataOptions& range = options.range_data;
  if (const std::string bad = CheckRangeDataOptions(range, c.name); !bad.empty()) {
    err << "aerofit: error: " << bad << " (see aerofit simulate --help)\n";
    return kExitBadInput;
  }
  const FlightDataOptions& flight = options.flight_data;
  std::string bad_flight = CheckFlightDataOptions(flight);
  if (bad_flight.empty() && !flight.path.empty() && !range.path.empty() &&
      fs::path(flight.path).lexically_normal() == fs::path(range.path).lexically_normal())
    bad_flight = "--flight-data: names the file of --range-data";
  dynamics::OutputPlan flight_plan;
  std::vector<unsigned> flight_masks;
  if (bad_flight.empty() && !flight.path.empty())
    bad_flight = FlightDataPlan(c, flight, &flight_plan, &flight_masks);
  if (!bad_flight.empty()) {
    err << "aerofit: error: " << bad_flight << " (see aerofit simulate --help)\n";
    return kExitBadInput;
  }
  const fs::path dir =
      options.out_dir.empty() ? fs::path("out") / c.name : fs::path(options.out_dir);
  const fs::path trajectory = dir / "trajectory.csv";
  const fs::path summary = dir / "simulate_summary.json";
  // No output may replace an input, nor another output (docs/case-format.md).
  try {
    data::OutputGuard guard(inputs.files());
    guard.AddFile(trajectory, "-o");
    guard.AddFile(summary, "-o");
    if (!range.path.empty()) guard.AddFile(range.path, "--range-data");
    if (!flight.path.empty()) guard.AddFile(flight.path, "--flight-data");
    guard.Check();
  } catch (const data::InputError& e) {
    err << "aerofit: error: " << e.what() << "\n";
    return kExitBadInput;
  }

  SimulateRun run;
  try {
    run = Simulate(c);
  } catch (const JobError& e) {
    err << "aerofit: error: " << e.what() << "\n";
    return e.kind() == JobError::Kind::kBadInput ? kExitBadInput : kExitFailure;
  } catch (const std::exception& e) {
    err << "aerofit: error: " << e.what() << "\n";
    return kExitFailure;
  }
  const dynamics::SimulationResult& result = run.result;

  data::RangeShotData range_shot;
  if (!range.path.empty()) {
    range_shot = RangeDataFromSimulation(result, range, c.name);
    if (range_shot.stations.empty()) {
      err << "aerofit: error: " << c.path
          << ": output: --range-data needs station or time samples (output.stations_x_m or "
             "output times)\n";
      return kExitBadInput;
    }
  }
  data::FlightData flight_data;
  if (!flight.path.empty()) {
    // The same flight again, sampled at the flight-data times: sample times do not
    // change the integrator's steps (samples come from its dense output), so this is
    // the trajectory above, sampled elsewhere.
    dynamics::SimulationResult sampled;
    try {
      sampled = dynamics::Simulate(c.model, c.t0_s, c.initial_state, flight_plan, c.settings);
    } catch (const std::exception& e) {
      err << "aerofit: error: " << c.name << ": integration failed: " << e.what() << "\n";
      return kExitFailure;
    }
    if (!sampled.ok()) {
      err << "aerofit: error: " << c.name
          << ": integration failed at t = " << data::FormatG(sampled.t_final_s, 9)
          << " s: " << sampled.termination << "\n";
      return kExitFailure;
    }
    flight_data =
        FlightDataFromSimulation(c.model, sampled, flight_masks, flight, range.noise_seed);
    if (flight_data.rows.empty()) {
      err << "aerofit: error: " << c.path
          << ": output: --flight-data: the flight ends before its first sample\n";
      return kExitBadInput;
    }
  }
  try {
    const std::string csv = run.TrajectoryCsv();
    const std::string json = run.SummaryJson();
    data::CreatedDirectories created(dir);
    data::AtomicFileSet files;
    files.Write(trajectory.string(), csv);
    files.Write(summary.string(), json);
    // Range and flight data are written in place (atomically each) before the
    // commit, and removed again if anything fails.
    auto folder_of = [](const std::string& path) {
      const fs::path parent = fs::path(path).parent_path();
      return parent.empty() ? fs::path(".") : parent;
    };
    std::optional<data::CreatedDirectories> range_dir, flight_dir;
    std::vector<fs::path> written;
    try {
      if (!range.path.empty()) {
        range_dir.emplace(folder_of(range.path));
        data::WriteRangeData(range.path, {range_shot});
        written.emplace_back(range.path);
      }
      if (!flight.path.empty()) {
        flight_dir.emplace(folder_of(flight.path));
        data::WriteFlightData(flight.path, flight_data,
                              {.comment = FlightDataComment(c, flight, range.noise_seed)});
        written.emplace_back(flight.path);
      }
      files.Commit();
    } catch (...) {
      std::error_code ec;
      for (const fs::path& p : written) fs::remove(p, ec);
      throw;
    }
    if (range_dir) range_dir->Keep();
    if (flight_dir) flight_dir->Keep();
    created.Keep();
  } catch (const std::exception& e) {
    err << "aerofit: error: cannot write the output: " << e.what() << "\n";
    return kExitFailure;
  }
  out << run.FullReport() << "  wrote " << trajectory.string() << "\n"
      << "        " << summary.string() << "\n";
  if (!range.path.empty())
    out << "        " << range.path << " (range data, " << range_shot.stations.size()
        << " stations, shot " << range_shot.shot << ")\n";
  if (!flight.path.empty())
    out << "        " << flight.path << " (flight data, " << flight_data.rows.size() << " rows, "
        << data::FormatG(flight_data.rows.front().t_s, 6) << " to "
        << data::FormatG(flight_data.rows.back().t_s, 6) << " s)\n";
  return kExitOk;
}

}  // namespace aerofit::app

#include "aerofit/jobs/simulate_job.hpp"

#include <chrono>
#include <sstream>
#include <system_error>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/summaries/simulate_summary.hpp"
#include "data/created_directories.hpp"
#include "data/input_record.hpp"
#include "data/settings_names.hpp"
#include "dynamics/derived.hpp"
#include "estimation/toolkit/job_control.hpp"
#include "jobs/job_memory.hpp"

namespace aerofit::jobs {

namespace fs = std::filesystem;

namespace {

// The file of the range data (DIR/range_data.csv when no path is given), and of the
// flight data.
fs::path RangeDataPath(const fs::path& dir, const RangeDataOptions& o) {
  return o.path.empty() ? dir / "range_data.csv" : fs::path(o.path);
}
fs::path FlightDataPath(const fs::path& dir, const FlightDataOptions& o) {
  return o.path.empty() ? dir / "flight_data.csv" : fs::path(o.path);
}

}  // namespace

std::string SimulateRun::RangeDataCsv() const {
  return range_data ? data::RangeDataText({*range_data}) : std::string();
}

std::string SimulateRun::FlightDataCsv() const {
  if (!flight_data || !options.flight_data) return "";
  return data::FlightDataText(
      *flight_data,
      {.comment = FlightDataComment(case_file, *options.flight_data, options.noise_seed)});
}

std::string SimulateRun::TrajectoryCsv() const { return data::TrajectoryCsv(trajectory); }

std::string SimulateRun::SummaryJson() const {
  return SimulateSummaryJson(case_file, result, static_cast<long>(trajectory.rows()), wall_s);
}

std::string SimulateRun::FullReport() const {
  const data::CaseFile& c = case_file;
  const dynamics::SimulationSettings& s = c.settings;
  std::ostringstream out;
  out << "aerofit simulate: " << c.name << "\n"
      << "  integrator " << data::NameOf(data::IntegratorNames(), s.integrator) << " ("
      << data::NameOf(data::FormulationNames(), s.formulation) << ", "
      << data::NameOf(data::AttitudeNames(), s.attitude) << "), rtol "
      << data::FormatG(s.relative_tolerance, 3) << ", atol "
      << data::FormatG(s.absolute_tolerance, 3) << "\n"
      << "  ended: " << result.termination << " at t = " << data::FormatG(result.t_final_s, 6)
      << " s; " << trajectory.rows() << " samples, " << result.rhs_evaluations
      << " right-hand-side evaluations, " << data::FormatG(wall_s, 3) << " s\n";
  if (!result.samples.empty()) {
    const auto f = dynamics::ComputeFlightQuantities(c.model, result.samples.back().x,
                                                     result.samples.back().t_s);
    out << "  final: h = " << data::FormatG(f.altitude_m, 6)
        << " m, V = " << data::FormatG(f.airspeed_m_s, 6) << " m/s, Mach "
        << data::FormatG(f.mach, 4) << "\n";
  }
  if (const std::string warning = AtmosphereRangeWarning(c, result); !warning.empty())
    out << "  warning: " << warning << "\n";
  return out.str();
}

SimulateRun Simulate(const data::CaseFile& c) {
  CheckJobMemory(EstimateSimulateMemory(c), "simulation", c.path);  // before it flies
  SimulateRun run;
  run.case_file = c;
  const auto start = std::chrono::steady_clock::now();
  try {
    run.result = dynamics::Simulate(c.model, c.t0_s, c.initial_state, c.plan, c.settings);
  } catch (const std::exception& e) {
    throw JobError(JobError::Kind::kFailed, c.name + ": integration failed: " + e.what());
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!run.result.ok())
    throw JobError(JobError::Kind::kFailed, c.name + ": integration failed at t = " +
                                                data::FormatG(run.result.t_final_s, 9) +
                                                " s: " + run.result.termination);
  run.trajectory = data::MakeTrajectoryTable(c.model, run.result);
  return run;
}

std::string CheckSimulateJobOptions(const data::CaseFile& c, const SimulateJobOptions& o) {
  if (o.range_data)
    if (std::string bad = CheckRangeDataOptions(*o.range_data, c.name); !bad.empty()) return bad;
  if (!o.flight_data) return "";
  const FlightDataOptions& flight = *o.flight_data;
  if (std::string bad = CheckFlightDataOptions(flight); !bad.empty()) return bad;
  if (o.range_data && !flight.path.empty() && !o.range_data->path.empty() &&
      fs::path(flight.path).lexically_normal() == fs::path(o.range_data->path).lexically_normal())
    return "--flight-data: names the file of --range-data";
  dynamics::OutputPlan plan;
  std::vector<unsigned> masks;
  return FlightDataPlan(c, flight, &plan, &masks);
}

SimulateRun RunSimulateJob(const data::CaseFile& c, const SimulateJobOptions& o) {
  if (const std::string bad = CheckSimulateJobOptions(c, o); !bad.empty())
    throw JobError(JobError::Kind::kBadInput, bad);
  estimation::ThrowIfCancelled();
  SimulateRun run = Simulate(c);
  run.options = o;
  estimation::ThrowIfCancelled();
  if (o.range_data) {
    RangeDataOptions range = *o.range_data;
    range.noise_seed = o.noise_seed;
    run.range_data = RangeDataFromSimulation(run.result, range, c.name);
    if (run.range_data->stations.empty())
      throw data::InputError(c.path, 0, "output",
                             "--range-data needs station or time samples (output.stations_x_m "
                             "or output times)");
  }
  if (o.flight_data) {
    const FlightDataOptions& flight = *o.flight_data;
    dynamics::OutputPlan plan;
    std::vector<unsigned> masks;
    FlightDataPlan(c, flight, &plan, &masks);  // checked above
    // The same flight again, sampled at the flight-data times: sample times do not
    // change the integrator's steps (samples come from its dense output), so this is
    // the trajectory above, sampled elsewhere.
    dynamics::SimulationResult sampled;
    try {
      sampled = dynamics::Simulate(c.model, c.t0_s, c.initial_state, plan, c.settings);
    } catch (const std::exception& e) {
      throw JobError(JobError::Kind::kFailed, c.name + ": integration failed: " + e.what());
    }
    if (!sampled.ok())
      throw JobError(JobError::Kind::kFailed,
                     c.name + ": integration failed at t = " + data::FormatG(sampled.t_final_s, 9) +
                         " s: " + sampled.termination);
    estimation::ThrowIfCancelled();
    run.flight_data = FlightDataFromSimulation(c.model, sampled, masks, flight, o.noise_seed);
    if (run.flight_data->rows.empty())
      throw data::InputError(c.path, 0, "output",
                             "--flight-data: the flight ends before its first sample");
  }
  return run;
}

SimulateRun SimulateAt(const std::string& case_path, const SimulateJobOptions& options) {
  data::InputRecord record;  // the case, its database and tables
  const data::CaseFile c = data::ReadCase(case_path);
  SimulateRun run = RunSimulateJob(c, options);
  run.input_files = record.files();
  return run;
}

std::vector<fs::path> SimulateOutputPaths(const fs::path& dir, const SimulateJobOptions& o) {
  std::vector<fs::path> paths = {dir / "trajectory.csv", dir / "simulate_summary.json"};
  if (o.range_data) paths.push_back(RangeDataPath(dir, *o.range_data));
  if (o.flight_data) paths.push_back(FlightDataPath(dir, *o.flight_data));
  return paths;
}

void CheckSimulateOutputs(const std::vector<std::string>& inputs, const fs::path& dir,
                          const SimulateJobOptions& o) {
  data::OutputGuard guard(inputs);
  guard.AddFile(dir / "trajectory.csv", "-o");
  guard.AddFile(dir / "simulate_summary.json", "-o");
  if (o.range_data) guard.AddFile(RangeDataPath(dir, *o.range_data), "--range-data");
  if (o.flight_data) guard.AddFile(FlightDataPath(dir, *o.flight_data), "--flight-data");
  guard.Check();
}

void WriteSimulate(const SimulateRun& run, const fs::path& dir) {
  const std::string csv = run.TrajectoryCsv();
  const std::string json = run.SummaryJson();
  data::CreatedDirectories created(dir);
  data::AtomicFileSet files;
  files.Write((dir / "trajectory.csv").string(), csv);
  files.Write((dir / "simulate_summary.json").string(), json);
  // Range and flight data are written in place (atomically each) before the
  // commit, and removed again if anything fails.
  auto folder_of = [](const fs::path& path) {
    const fs::path parent = path.parent_path();
    return parent.empty() ? fs::path(".") : parent;
  };
  std::optional<data::CreatedDirectories> range_dir, flight_dir;
  std::vector<fs::path> written;
  try {
    if (run.range_data && run.options.range_data) {
      const fs::path path = RangeDataPath(dir, *run.options.range_data);
      range_dir.emplace(folder_of(path));
      data::WriteRangeData(path.string(), {*run.range_data});
      written.push_back(path);
    }
    if (run.flight_data && run.options.flight_data) {
      const fs::path path = FlightDataPath(dir, *run.options.flight_data);
      flight_dir.emplace(folder_of(path));
      data::WriteFlightData(path.string(), *run.flight_data,
                            {.comment = FlightDataComment(run.case_file, *run.options.flight_data,
                                                          run.options.noise_seed)});
      written.push_back(path);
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
}

void WriteSimulateChecked(const SimulateRun& run, const fs::path& dir) {
  CheckSimulateOutputs(run.input_files, dir, run.options);
  WriteSimulate(run, dir);
}

}  // namespace aerofit::jobs

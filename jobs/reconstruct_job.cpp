#include "aerofit/jobs/reconstruct_job.hpp"

#include <stdexcept>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/result_manifest.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/summaries/fit_summary.hpp"
#include "aerofit/jobs/summaries/reconstruct_summary.hpp"
#include "data/created_directories.hpp"
#include "data/input_record.hpp"
#include "estimation/toolkit/memory_estimate.hpp"

namespace aerofit::jobs {

namespace fs = std::filesystem;

std::string ReconstructRun::SummaryJson() const {
  return ReconstructSummaryJson(flight_case, inputs, result, time_utc, kReconstructedDatabaseFile);
}

std::string ReconstructRun::ResidualsCsv() const { return FlightResidualsCsv(result.residuals); }

std::string ReconstructRun::TrajectoryCsv(std::size_t f) const {
  const auto& fe = result.flights.at(f);
  return ReconstructTrajectoryCsv(result.trajectories.at(f), inputs.flights.at(f).model.atmosphere,
                                  fe.density_scale,
                                  inputs.options.density_scale ? fe.density_scale_sigma : 0.0);
}

std::string WindTableCsv(const estimation::FlightEstimate& fe) {
  // The format of environment.wind's table (docs/case-format.md), so that a later
  // case can fly the estimated wind; the sigmas are in reconstruct_summary.json.
  std::string text = "h_m,north_m_s,east_m_s,down_m_s\n";
  // A node outside the flown altitude range has no estimate: its row is left out
  // (the table holds its end rows beyond them), never written as a number
  // (reconstruct_summary.json says which and why).
  for (std::size_t k = 0; k < fe.wind_altitude_m.size(); ++k) {
    if (k < fe.wind_outside_flown_range.size() && fe.wind_outside_flown_range[k]) continue;
    text += data::CsvCell(fe.wind_altitude_m[k]) + "," + data::CsvCell(fe.wind_m_s[0][k]) + "," +
            data::CsvCell(fe.wind_m_s[1][k]) + "," + data::CsvCell(fe.wind_m_s[2][k]) + "\n";
  }
  return text;
}

std::string ReconstructRun::FullReport() const {
  return ReconstructReport(flight_case, inputs, result);
}

ReconstructRun Reconstruct(const data::FlightCase& c, ReconstructInputs in) {
  // Refused before anything is built when it would not fit in memory
  // (docs/decisions.md, "Memory estimate before a fit").
  const estimation::MemoryEstimate memory =
      estimation::EstimateReconstructMemory(in.flights, in.free, in.options);
  if (const std::string refusal = estimation::MemoryRefusal(memory, "reconstruction");
      !refusal.empty())
    throw JobError(JobError::Kind::kBadInput, c.path + ": " + refusal);
  ReconstructRun run;
  run.flight_case = c;
  run.time_utc = NowUtc();
  try {
    run.result = estimation::Reconstruct(in.flights, c.model.aero, in.free, in.options);
  } catch (const std::exception& e) {
    throw JobError(JobError::Kind::kFailed,
                   c.path + ": the reconstruction failed: " + std::string(e.what()));
  }
  run.inputs = std::move(in);
  return run;
}

ReconstructRun ReconstructCaseAt(const std::string& case_path, bool progress, int threads) {
  data::InputRecord record;  // the case, its database and tables, the flight data
  const data::FlightCase c = data::ReadFlightCase(case_path);
  data::RequireSixDofMode(c, "the 6-DOF reconstruction (jobs::ReconstructCaseAt)");
  ReconstructInputs in = MakeReconstructInputs(c, progress);
  in.options.threads = threads;
  ReconstructRun run = Reconstruct(c, std::move(in));
  run.input_files = record.files();
  return run;
}

std::vector<fs::path> ReconstructOutputPaths(const fs::path& dir, const data::FlightCase& c) {
  std::vector<fs::path> paths{dir / kReconstructResidualsFile};
  for (const data::FlightCaseFlight& f : c.flights)
    paths.push_back(dir / ("trajectory_" + f.id + ".csv"));
  if (c.wind_estimate.given)
    for (const data::FlightCaseFlight& f : c.flights)
      paths.push_back(dir / ("wind_" + f.id + ".csv"));
  paths.push_back(dir / kReconstructSummaryFile);
  for (const std::string& f : data::AeroDatabaseFiles((dir / kReconstructedDatabaseFile).string()))
    paths.emplace_back(f);
  paths.push_back(dir / data::ManifestFileName("reconstruct"));
  return paths;
}

void WriteReconstructChecked(const ReconstructRun& run, const fs::path& dir) {
  data::OutputGuard guard(run.input_files);
  for (const fs::path& p : ReconstructOutputPaths(dir, run.flight_case)) guard.AddFile(p, "dir");
  guard.Check();
  WriteReconstruct(run, dir, guard);
}

void WriteReconstruct(const ReconstructRun& run, const fs::path& dir,
                      const data::OutputGuard& guard) {
  const data::FlightCase& c = run.flight_case;
  const estimation::ReconstructResult& r = run.result;
  data::CreatedDirectories created(dir);
  data::AtomicFileSet files;
  files.Write((dir / kReconstructResidualsFile).string(), run.ResidualsCsv());
  for (std::size_t f = 0; f < r.trajectories.size(); ++f)
    files.Write((dir / ("trajectory_" + r.flights[f].id + ".csv")).string(), run.TrajectoryCsv(f));
  for (const estimation::FlightEstimate& fe : r.flights)
    if (!fe.wind_altitude_m.empty())
      files.Write((dir / ("wind_" + fe.id + ".csv")).string(), WindTableCsv(fe));
  files.Write((dir / kReconstructSummaryFile).string(), run.SummaryJson());
  if (r.converged) {
    data::AeroDatabaseMetadata meta;
    meta.name = c.name + "-reconstruct";
    meta.description = "reconstructed by aerofit reconstruct from case " + c.name + " (" + c.path +
                       "), starting from " + c.aero_database_path + ", " + run.time_utc;
    meta.source = "aerofit reconstruct " + c.path + " (reconstruct_summary.json beside this file)";
    meta.centre_of_mass_m = c.aero_metadata.centre_of_mass_m;
    data::WriteAeroDatabase((dir / kReconstructedDatabaseFile).string(), r.database, meta, &files);
  } else {
    // An earlier run's would look like this one's; never a file this run read.
    if (!guard.IsInput(dir / kReconstructedDatabaseFile))
      files.Remove((dir / kReconstructedDatabaseFile).string());
  }
  files.Seal(dir / data::ManifestFileName("reconstruct"), "reconstruct");
  files.Commit();
  created.Keep();
}

}  // namespace aerofit::jobs

#include "aerofit/jobs/disperse_job.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/data/result_manifest.hpp"
#include "aerofit/estimation/dispersion/sample_statistics.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/summaries/json.hpp"
#include "data/created_directories.hpp"
#include "estimation/toolkit/memory_estimate.hpp"

namespace aerofit::jobs {
namespace {

namespace fs = std::filesystem;

// The names of a shot's deviations in the scatter file, in ShotDeviation's order.
const char* const kDeviationColumns[] = {"d_x_m",
                                         "d_y_m",
                                         "d_z_m",
                                         "d_u_m_s",
                                         "d_v_m_s",
                                         "d_w_m_s",
                                         "d_p_rad_s",
                                         "d_q_rad_s",
                                         "d_r_rad_s",
                                         "d_attitude_x_rad",
                                         "d_attitude_y_rad",
                                         "d_attitude_z_rad",
                                         "density_scale",
                                         "mass_scale",
                                         "inertia_scale",
                                         "d_xi_m",
                                         "d_eta_m",
                                         "d_zeta_m",
                                         "d_wind_north_m_s",
                                         "d_wind_east_m_s",
                                         "d_wind_down_m_s"};

std::string Row(const std::vector<double>& cells) {
  std::string line;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (k) line += ',';
    line += data::CsvCell(cells[k]);
  }
  return line + "\n";
}

}  // namespace

std::uint64_t EstimateDisperseMemory(const DisperseInputs& in, const DisperseOptions& o) {
  const std::uint64_t count = static_cast<std::uint64_t>(std::max(0, o.Count()));
  const std::uint64_t p = in.terms.size();
  constexpr std::uint64_t kCellText = 2 * 25;  // a cell of text, in the stream and its copy
  const std::uint64_t scatter_cells = kDispersedQuantities + 2 + p + std::size(kDeviationColumns);
  std::uint64_t per_sample = 8 * p + sizeof(std::vector<ShotDeviation>);
  for (const DispersedFlight& f : in.flights) {
    per_sample += sizeof(ShotDeviation) + sizeof(std::string) + 8 + 8;  // + alpha, column
    per_sample += 8ull * kDispersedQuantities * f.times_s.size();
    per_sample += kCellText * scatter_cells;
    if (o.sample_files) per_sample += 256;  // a pending file of the set, its name
  }
  constexpr std::uint64_t kFixed = 64ull << 20;  // the program, the inputs, the flights
  return kFixed + count * per_sample;
}

void CheckDisperseMemory(const DisperseInputs& in, const DisperseOptions& o) {
  const std::uint64_t bytes = EstimateDisperseMemory(in, o);
  if (bytes <= estimation::MemoryLimit()) return;
  std::size_t times = 0;
  for (const DispersedFlight& f : in.flights) times += f.times_s.size();
  throw JobError(JobError::Kind::kBadInput,
                 "--samples: the disperse needs about " + estimation::FormatBytes(bytes) +
                     " of memory (" + std::to_string(o.Count()) + " samples x " +
                     std::to_string(in.flights.size()) + " shots, " + std::to_string(times) +
                     " station times in all), more than the limit of " +
                     estimation::MemoryLimitText() +
                     ": give fewer samples, or raise the limit with aerofit "
                     "--max-memory-bytes N (or AEROFIT_MAX_MEMORY_BYTES) on a machine that has "
                     "it");
}

DisperseRun Disperse(const DisperseInputs& in, const DisperseOptions& o) {
  if (o.samples < 1) throw JobError(JobError::Kind::kBadInput, "--samples: must be at least 1");
  CheckDisperseMemory(in, o);  // before anything is drawn
  DisperseRun run;
  try {
    static_cast<estimation::MonteCarloStudy&>(run) = estimation::FlyMonteCarlo(in, o);
  } catch (const estimation::MonteCarloError& e) {
    if (e.kind() == estimation::MonteCarloError::Kind::kCovariance)
      throw JobError(JobError::Kind::kBadInput,
                     (fs::path(in.from_dir) / "fit_summary.json").string() + ": " + e.what());
    throw JobError(JobError::Kind::kFailed, in.case_path + ": " + e.what());
  }
  run.inputs = in;
  run.options = o;
  return run;
}

void AppendPackedSamples(const std::vector<double>& packed, int count,
                         const std::vector<std::string>& failures, DisperseRun* run) {
  estimation::AppendPackedSamples(packed, count, failures, run);
  run->options.count = -1;
  run->options.first_sample = run->first_sample;
}

void RequireFlownSamples(const DisperseRun& run) {
  if (run.Samples() > 0 && run.FailedSamples() == run.Samples())
    throw JobError(
        JobError::Kind::kFailed,
        run.inputs.case_path + ": every sample failed, the first: " + run.failures.front());
}

DisperseRun DisperseAt(const std::string& case_path, const std::string& from_dir,
                       const DisperseOptions& options) {
  DisperseRun run = Disperse(ReadDisperseInputs(case_path, from_dir), options);
  RequireFlownSamples(run);
  return run;
}

std::string DisperseRun::EnvelopeCsv(std::size_t j) const {
  const DispersedShot& shot = shots[j];
  std::ostringstream out;
  out << "t_s";
  for (int q = 0; q < kDispersedQuantities; ++q) {
    out << "," << DispersedQuantityName(q) << "_nominal";
    for (double pc : kEnvelopePercentiles)
      out << "," << DispersedQuantityName(q) << "_p" << estimation::PercentileLabel(pc);
  }
  out << "\n";
  std::vector<double> column(static_cast<std::size_t>(Samples()));
  for (int g = 0; g < shot.Times(); ++g) {
    std::vector<double> cells{shot.times_s[g]};
    for (int q = 0; q < kDispersedQuantities; ++q) {
      cells.push_back(shot.nominal[static_cast<std::size_t>(g) * kDispersedQuantities + q]);
      for (int s = 0; s < Samples(); ++s) column[s] = shot.Value(s, g, q);
      for (double pc : estimation::Percentiles(column, kEnvelopePercentiles)) cells.push_back(pc);
    }
    out << Row(cells);
  }
  return out.str();
}

std::string DisperseRun::ScatterCsv(std::size_t j) const {
  const DispersedShot& shot = shots[j];
  std::ostringstream out;
  out << "sample";
  for (int q = 0; q < kDispersedQuantities; ++q) out << "," << DispersedQuantityName(q);
  out << ",alpha_t_max_deg";
  for (const DispersedTerm& t : inputs.terms) out << "," << t.name;
  for (const char* c : kDeviationColumns) out << "," << c;
  out << "\n";
  const int last = shot.Times() - 1;
  for (int s = 0; s < Samples(); ++s) {
    std::vector<double> cells{static_cast<double>(first_sample + s)};
    for (int q = 0; q < kDispersedQuantities; ++q) cells.push_back(shot.Value(s, last, q));
    cells.push_back(shot.alpha_t_max_deg[s]);
    for (Eigen::Index k = 0; k < aero_draws.cols(); ++k) cells.push_back(aero_draws(s, k));
    const ShotDeviation& d = deviations[s][j];
    for (double v : d.state) cells.push_back(v);
    // The chart's attitude step is half the rotation (estimation/range/state_chart.hpp).
    for (int k = 9; k < 12; ++k) cells[cells.size() - 12 + k] = 2.0 * d.state[k];
    for (double v : {d.density_scale, d.mass_scale, d.inertia_scale}) cells.push_back(v);
    for (double v : d.centre_of_mass_m) cells.push_back(v);
    for (double v : d.wind_ned_m_s) cells.push_back(v);
    out << Row(cells);
  }
  return out.str();
}

std::string DisperseRun::SampleCsv(int s, std::size_t j) const {
  const DispersedShot& shot = shots[j];
  std::ostringstream out;
  out << "t_s";
  for (int q = 0; q < kDispersedQuantities; ++q) out << "," << DispersedQuantityName(q);
  out << "\n";
  for (int g = 0; g < shot.Times(); ++g) {
    std::vector<double> cells{shot.times_s[g]};
    for (int q = 0; q < kDispersedQuantities; ++q) cells.push_back(shot.Value(s, g, q));
    out << Row(cells);
  }
  return out.str();
}

std::vector<fs::path> DisperseOutputPaths(const fs::path& dir, const DisperseInputs& c,
                                          const DisperseOptions& o) {
  std::vector<fs::path> paths;
  for (const DispersedFlight& s : c.flights) paths.push_back(dir / ("envelope_" + s.id + ".csv"));
  for (const DispersedFlight& s : c.flights) paths.push_back(dir / ("scatter_" + s.id + ".csv"));
  if (o.sample_files) {
    for (int i = o.First(); i < o.First() + o.Count(); ++i)
      for (const DispersedFlight& s : c.flights)
        paths.push_back(dir / "samples" / ("sample_" + std::to_string(i) + "_" + s.id + ".csv"));
  }
  paths.push_back(dir / kDisperseSummaryFile);
  paths.push_back(dir / data::ManifestFileName("disperse"));
  return paths;
}

std::vector<fs::path> DisperseOutputPaths(const fs::path& dir, const DisperseRun& run) {
  return DisperseOutputPaths(dir, run.inputs, run.options);
}

void WriteDisperseChecked(const DisperseRun& run, const fs::path& dir) {
  data::OutputGuard guard(run.inputs.files);
  for (const fs::path& p : DisperseOutputPaths(dir, run)) guard.AddFile(p, "dir");
  guard.Check();
  WriteDisperse(run, dir);
}

void WriteDisperse(const DisperseRun& run, const fs::path& dir) {
  data::CreatedDirectories created(dir);
  std::optional<data::CreatedDirectories> samples;
  if (run.options.sample_files) samples.emplace(dir / "samples");
  data::AtomicFileSet files;
  for (std::size_t j = 0; j < run.shots.size(); ++j)
    files.Write((dir / ("envelope_" + run.shots[j].shot + ".csv")).string(), run.EnvelopeCsv(j));
  for (std::size_t j = 0; j < run.shots.size(); ++j)
    files.Write((dir / ("scatter_" + run.shots[j].shot + ".csv")).string(), run.ScatterCsv(j));
  if (run.options.sample_files)
    for (int s = 0; s < run.Samples(); ++s)
      for (std::size_t j = 0; j < run.shots.size(); ++j)
        files.Write(
            (dir / "samples" /
             ("sample_" + std::to_string(run.first_sample + s) + "_" + run.shots[j].shot + ".csv"))
                .string(),
            run.SampleCsv(s, j));
  files.Write((dir / kDisperseSummaryFile).string(), run.SummaryJson());
  files.Seal(dir / data::ManifestFileName("disperse"), "disperse");
  files.Commit();
  if (samples) samples->Keep();
  created.Keep();
}

}  // namespace aerofit::jobs

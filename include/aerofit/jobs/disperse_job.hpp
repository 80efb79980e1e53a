// The `disperse` job (docs/disperse.md): Monte Carlo replays of a fit case's shots
// that draw the fitted aero terms from the fit's covariance (correlations included)
// and the stated dispersions of the case's `dispersions:` block (initial state,
// density, mass properties, wind), and reduce them to percentile envelopes against
// time and to the last-station scatter. `aerofit disperse`, aerofit.disperse of the
// Python module and a user's program call it.
//
// Sample i draws from its own generator, seeded by (seed, i) only
// (estimation::SampleGenerator), in a fixed order: the aero terms, then per shot of
// the case 21 standard normals (position 3, velocity 3, rates 3, attitude 3,
// density, mass, inertia, centre of mass 3, wind 3), each drawn whether or not its
// sigma is zero. So a sample's numbers depend on (seed, i) alone: the same seed gives
// the same result on any number of threads or processes, and changing one sigma
// leaves every other draw where it was.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "aerofit/jobs/disperse_inputs.hpp"

namespace aerofit::jobs {

struct DisperseOptions {
  int samples = 1000;
  std::uint64_t seed = 1;
  int threads = 0;            // 0: every core
  bool sample_files = false;  // also a CSV per sample and shot (samples/)
  /// The samples [first_sample, first_sample + count) of the study; count -1: to
  /// `samples`. What one MPI rank (or a user splitting a study) runs.
  int first_sample = 0;
  int count = -1;

  /// The range these options run, clamped to the study: [First(), First() + Count()).
  int First() const { return std::clamp(first_sample, 0, samples); }
  int Count() const { return count < 0 ? samples - First() : std::min(count, samples - First()); }
};

/// The quantities each sample is followed in, in column order.
enum DispersedQuantity {
  kDispersedX,
  kDispersedY,
  kDispersedZ,
  kDispersedAltitude,
  kDispersedAirspeed,
  kDispersedMach,
  kDispersedAlphaTotal,
  kDispersedQuantities
};
/// x_m, y_m, z_m, altitude_m, airspeed_m_s, mach, alpha_t_deg.
const char* DispersedQuantityName(int q);

/// The percentiles of every envelope.
inline constexpr std::array<double, 5> kEnvelopePercentiles{1.0, 5.0, 50.0, 95.0, 99.0};

/// Normal draws per shot and sample after the aero terms'.
inline constexpr int kShotDraws = 21;

/// One shot of every sample, at the shot's station times.
struct DispersedShot {
  std::string shot;
  std::vector<double> times_s;
  /// At the station times, in the units of DispersedQuantityName: the fitted flight
  /// (nominal[g * Q + q]) and sample s (values[(s * G + g) * Q + q]; NaN for a
  /// sample that failed).
  std::vector<double> nominal;
  std::vector<double> values;
  /// Per sample, the largest alpha_T of the flight (sampled 10 times per station
  /// interval: the pitch cycle can be shorter than two stations).
  std::vector<double> alpha_t_max_deg;
  double nominal_alpha_t_max_deg = 0.0;

  int Times() const { return static_cast<int>(times_s.size()); }
  double Value(int sample, int g, int q) const {
    return values[(static_cast<std::size_t>(sample) * times_s.size() + g) * kDispersedQuantities +
                  q];
  }
};

/// What one sample drew, beside the aero terms: the deviations of a shot.
struct ShotDeviation {
  std::array<double, 12> state{};  // the chart's (estimation::StateChart) tangent step
  double density_scale = 1.0, mass_scale = 1.0, inertia_scale = 1.0;
  std::array<double, 3> centre_of_mass_m{}, wind_ned_m_s{};
};

struct DisperseRun {
  DisperseInputs inputs;
  DisperseOptions options;
  int first_sample = 0;        // the study's index of sample 0 here
  Eigen::MatrixXd aero_draws;  // per sample (row) the drawn terms (columns as inputs.terms)
  std::vector<std::vector<ShotDeviation>> deviations;  // [sample][shot]
  std::vector<DispersedShot> shots;
  std::vector<std::string> failures;  // "sample I shot ID: why", in sample order
  double wall_time_s = 0.0;

  int Samples() const { return static_cast<int>(aero_draws.rows()); }
  int FailedSamples() const;
  /// envelope_<shot>.csv: t_s, then per quantity its nominal and percentiles.
  std::string EnvelopeCsv(std::size_t shot) const;
  /// scatter_<shot>.csv: per sample at the last station time every quantity and the
  /// largest alpha_T, then the drawn aero terms and the shot's deviations.
  std::string ScatterCsv(std::size_t shot) const;
  /// samples/sample_<i>_<shot>.csv: one sample at the station times.
  std::string SampleCsv(int sample, std::size_t shot) const;
  /// disperse_summary.json (format aerofit-disperse-summary, version 1).
  std::string SummaryJson() const;
  /// What `aerofit disperse` prints: per shot the spread at the last station.
  std::string FullReport() const;
};

/// What the study will hold at its peak, in bytes, estimated before anything is
/// drawn: per sample its aero draws and deviations, every quantity at every station
/// time of every shot, and the scatter's text (docs/disperse.md, "Memory").
std::uint64_t EstimateDisperseMemory(const DisperseInputs& in, const DisperseOptions& options);

/// Throws JobError kBadInput, naming --samples, the estimate and the limit
/// (estimation::MemoryLimitText), when the estimate exceeds the memory limit.
void CheckDisperseMemory(const DisperseInputs& in, const DisperseOptions& options);

/// Draws and flies the samples. Throws JobError kBadInput when the covariance is not
/// positive semi-definite (naming fit_summary.json) or the study would not fit in
/// memory (CheckDisperseMemory), kFailed when the fitted (nominal) flight of a shot
/// fails. A sample that fails is kept as NaN and named in `failures`.
DisperseRun Disperse(const DisperseInputs& in, const DisperseOptions& options);

/// The samples of `run` as numbers, for gathering a study run in parts (MPI ranks):
/// per sample its aero draws, then per shot its 21 deviations, its values at the
/// station times and its largest alpha_T.
std::vector<double> PackedSamples(const DisperseRun& run);

/// Appends to `run` the `count` samples that PackedSamples packed from the run of
/// the next index range of the same study, with that run's `failures`. Afterwards
/// `run` is what one run of the whole range would have given, digit for digit.
/// Throws std::invalid_argument when `packed` does not hold `count` samples of
/// `run`'s case.
void AppendPackedSamples(const std::vector<double>& packed, int count,
                         const std::vector<std::string>& failures, DisperseRun* run);

/// A study is a result only when some sample flew: throws JobError kFailed
/// "CASE: every sample failed, the first: ..." otherwise. For the whole study (an MPI
/// rank's part may fail alone); DisperseAt and the command call it.
void RequireFlownSamples(const DisperseRun& run);

/// ReadDisperseInputs, Disperse and RequireFlownSamples: what a library user calls.
DisperseRun DisperseAt(const std::string& case_path, const std::string& from_dir,
                       const DisperseOptions& options);

/// The files WriteDisperse writes into `dir`.
std::vector<std::filesystem::path> DisperseOutputPaths(const std::filesystem::path& dir,
                                                       const DisperseRun& run);
/// Before a run: the same paths from its inputs and options alone.
std::vector<std::filesystem::path> DisperseOutputPaths(const std::filesystem::path& dir,
                                                       const DisperseInputs& in,
                                                       const DisperseOptions& options);

/// Writes every file together, or none. Throws std::runtime_error.
void WriteDisperse(const DisperseRun& run, const std::filesystem::path& dir);

/// WriteDisperse after checking that no output would replace one of the files the
/// study read (data::InputError otherwise, key `dir`).
void WriteDisperseChecked(const DisperseRun& run, const std::filesystem::path& dir);

inline constexpr char kDisperseSummaryFile[] = "disperse_summary.json";

}  // namespace aerofit::jobs

// The `disperse` job (docs/disperse.md): Monte Carlo replays of a fit case's shots
// that draw the fitted aero terms from the fit's covariance (correlations included)
// and the stated dispersions of the case's `dispersions:` block (initial state,
// density, mass properties, wind), and reduce them to percentile envelopes against
// time and to the last-station scatter. `aerofit disperse`, aerofit.disperse of the
// Python module and a user's program call it. The draws and the flights are the
// Monte Carlo engine's (aerofit/estimation/dispersion/monte_carlo.hpp, where their
// order and seeding are told); this job reads its inputs, checks the memory, runs it
// and writes what it gives.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "aerofit/jobs/disperse_inputs.hpp"

namespace aerofit::jobs {

struct DisperseOptions : estimation::MonteCarloOptions {
  bool sample_files = false;  // also a CSV per sample and shot (samples/)
};

using estimation::DispersedQuantity;
using estimation::DispersedQuantityName;
using estimation::DispersedShot;
using estimation::kDispersedAirspeed;
using estimation::kDispersedAlphaTotal;
using estimation::kDispersedAltitude;
using estimation::kDispersedMach;
using estimation::kDispersedQuantities;
using estimation::kDispersedX;
using estimation::kDispersedY;
using estimation::kDispersedZ;
using estimation::kShotDraws;
using estimation::PackedSamples;
using estimation::ShotDeviation;

/// The percentiles of every envelope.
inline constexpr std::array<double, 5> kEnvelopePercentiles{1.0, 5.0, 50.0, 95.0, 99.0};

/// A study: the engine's samples (estimation::MonteCarloStudy), with the inputs and
/// options that made them.
struct DisperseRun : estimation::MonteCarloStudy {
  DisperseInputs inputs;
  DisperseOptions options;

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

/// Draws and flies the samples (estimation::FlyMonteCarlo). Throws JobError
/// kBadInput when `options.samples` < 1, when the covariance is not
/// positive semi-definite (naming fit_summary.json) or the study would not fit in
/// memory (CheckDisperseMemory), kFailed when the fitted (nominal) flight of a shot
/// fails. A sample that fails is kept as NaN and named in `failures`.
DisperseRun Disperse(const DisperseInputs& in, const DisperseOptions& options);

/// estimation::AppendPackedSamples, and `run`'s options then say the whole range.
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

#pragma once
// What simulate, lintheory, replay and validate hold at their peak, estimated from
// their inputs before they start and refused past the memory limit with the figure
// (issue 26, "every job bounded before it starts"), as fit, reconstruct and disperse
// are. Per-sample and per-station constants are measured (bench/job_memory.sh, in
// docs/performance.md), rounded up.
#include <cstdint>

#include "aerofit/data/case_file.hpp"
#include "aerofit/data/fit_case.hpp"
#include "estimation/toolkit/memory_estimate.hpp"

namespace aerofit::jobs {

struct ValidateInputs;

/// A sample of a flown trajectory while a job holds it: the integrator's sample, its
/// row of the trajectory table and its row of CSV text (1.05 kB measured at the 36
/// columns of trajectory.csv; 1.7 kB with --range-data's rows beside it).
inline constexpr std::uint64_t kTrajectorySampleBytes = 2048;
/// A station in linear theory: its rows of the arms' least-squares problems and the
/// shot's tables (1.5 kB measured at 100,000 stations of one shot).
inline constexpr std::uint64_t kLinearTheoryStationBytes = 2048;
/// The program, its libraries and the inputs as read (measured 20-50 MB).
inline constexpr std::uint64_t kJobBaseBytes = std::uint64_t{64} << 20;

/// simulate: a sample per requested time and station.
estimation::MemoryEstimate EstimateSimulateMemory(const data::CaseFile& c);
/// lintheory: each shot's stations (the shots are reduced one at a time, their rows
/// kept).
estimation::MemoryEstimate EstimateLinearTheoryMemory(const data::FitCase& c);
/// replay: each shot flown at its stations and at kTrajectorySubdivisions samples
/// between them, every shot's files kept until written.
estimation::MemoryEstimate EstimateReplayMemory(const data::FitCase& c);
/// validate: the largest one-shot state fit (a range case, shots fitted one at a
/// time) or the reconstruction of the flights (a flight case), as fit and
/// reconstruct estimate them.
estimation::MemoryEstimate EstimateValidateMemory(const ValidateInputs& in);

/// Throws JobError (bad input) naming `file` and the refusal when `e` is past the
/// limit (estimation::MemoryRefusal's line).
void CheckJobMemory(const estimation::MemoryEstimate& e, const std::string& job,
                    const std::string& file);

}  // namespace aerofit::jobs

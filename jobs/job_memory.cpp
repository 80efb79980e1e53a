#include "jobs/job_memory.hpp"

#include <algorithm>

#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/summaries/fit_trajectories.hpp"
#include "aerofit/jobs/validate_job.hpp"

namespace aerofit::jobs {
namespace {

std::string Count(std::uint64_t n, const std::string& what) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out.push_back(',');
    out.push_back(digits[i]);
  }
  // "1 shot", "2 shots": `what` is given in the plural.
  if (n == 1 && what.size() > 1 && what.back() == 's')
    return out + " " + what.substr(0, what.size() - 1);
  return out + " " + what;
}

}  // namespace

estimation::MemoryEstimate EstimateSimulateMemory(const data::CaseFile& c) {
  // The start, the end and a ground sample beside the requested ones.
  const std::uint64_t samples = c.plan.times_s.size() + c.plan.stations_x_m.size() + 3;
  estimation::MemoryEstimate e;
  e.bytes = kJobBaseBytes + samples * kTrajectorySampleBytes;
  e.made_of = Count(samples, "samples of the trajectory");
  return e;
}

estimation::MemoryEstimate EstimateLinearTheoryMemory(const data::FitCase& c) {
  std::uint64_t stations = 0;
  for (const data::FitShot& s : c.shots) stations += s.data.stations.size();
  estimation::MemoryEstimate e;
  e.bytes = kJobBaseBytes + stations * kLinearTheoryStationBytes;
  e.made_of = Count(stations, "stations") + " in " + Count(c.shots.size(), "shots");
  return e;
}

estimation::MemoryEstimate EstimateReplayMemory(const data::FitCase& c) {
  std::uint64_t samples = 0;
  for (const data::FitShot& s : c.shots)
    samples += s.data.stations.size() * (1 + kTrajectorySubdivisions);
  estimation::MemoryEstimate e;
  e.bytes = kJobBaseBytes + samples * kTrajectorySampleBytes;
  e.made_of = Count(samples, "trajectory samples") + " in " + Count(c.shots.size(), "shots");
  return e;
}

estimation::MemoryEstimate EstimateValidateMemory(const ValidateInputs& in) {
  if (in.kind == ValidateKind::kFlight) {
    estimation::MemoryEstimate e = estimation::EstimateReconstructMemory(
        in.flight_inputs.flights, in.flight_inputs.free, in.flight_inputs.options);
    e.bytes += kJobBaseBytes;
    return e;
  }
  // One shot at a time: the largest, plus every shot's residual rows kept.
  estimation::MemoryEstimate largest;
  std::uint64_t rows = 0;
  for (const estimation::ShotMeasurements& shot : in.range_inputs.shots) {
    const estimation::MemoryEstimate e =
        estimation::EstimateRangeFitMemory({shot}, in.range_inputs.free, in.range_inputs.options);
    if (e.bytes > largest.bytes) largest = e;
    rows += shot.stations.size();
  }
  largest.bytes += kJobBaseBytes + rows * 6 * 128;  // six channels' residual rows
  return largest;
}

void CheckJobMemory(const estimation::MemoryEstimate& e, const std::string& job,
                    const std::string& file) {
  if (const std::string refusal = estimation::MemoryRefusal(e, job); !refusal.empty())
    throw JobError(JobError::Kind::kBadInput, file + ": " + refusal);
}

}  // namespace aerofit::jobs

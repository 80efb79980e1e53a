// The `simulate` job (docs/case-format.md): fly one case. `aerofit simulate`, the
// Python module's aerofit.simulate and a user's program call it; what the command
// writes (trajectory.csv, simulate_summary.json) and prints comes from the result.
#pragma once

#include <string>

#include "data/case_file.hpp"
#include "data/trajectory_writer.hpp"
#include "dynamics/simulate.hpp"

namespace aerofit::jobs {

/// One case flown.
struct SimulateRun {
  data::CaseFile case_file;
  dynamics::SimulationResult result;
  data::TrajectoryTable trajectory;  // one row per sample, as trajectory.csv has it
  double wall_s = 0;                 // wall time of the integration

  /// trajectory.csv
  std::string TrajectoryCsv() const;
  /// simulate_summary.json
  std::string SummaryJson() const;
  /// What `aerofit simulate` prints before the files it wrote: the integrator, how
  /// the flight ended, its final altitude, speed and Mach, and any atmosphere warning.
  std::string FullReport() const;
};

/// Flies `c`. Throws JobError (kFailed) "NAME: integration failed ..." when the
/// integration throws or stops before its end.
SimulateRun Simulate(const data::CaseFile& c);

}  // namespace aerofit::jobs

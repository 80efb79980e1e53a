// The simulated trajectory as CSV (docs/case-format.md, "Output files"): one row per
// sample, the state and the derived flight quantities, angles in degrees, the kind
// of sample (time, station, ground, end, start) last.
#pragma once

#include <string>
#include <vector>

#include "dynamics/simulate.hpp"
#include "dynamics/vehicle_model.hpp"

namespace aerofit::data {

/// The header, in column order.
const std::vector<std::string>& TrajectoryColumns();

/// The CSV text (header line, then one row per sample; 15 significant digits).
/// An end sample at the time of the sample before it (a requested time that falls
/// on t_end) is not repeated.
std::string TrajectoryCsv(const dynamics::VehicleModel<double>& model,
                          const dynamics::SimulationResult& result);

/// Writes TrajectoryCsv to PATH.tmp and renames it to `path`. Throws std::runtime_error.
void WriteTrajectory(const std::string& path, const dynamics::VehicleModel<double>& model,
                     const dynamics::SimulationResult& result);

}  // namespace aerofit::data

// The simulated trajectory as CSV (docs/case-format.md, "Output files"): one row per
// sample, the state and the derived flight quantities, angles in degrees, the kind
// of sample (time, station, ground, end, start) last.
#pragma once

#include <string>
#include <vector>

#include "aerofit/dynamics/simulation_result.hpp"
#include "aerofit/dynamics/vehicle_model.hpp"

namespace aerofit::data {

/// The header, in column order.
const std::vector<std::string>& TrajectoryColumns();

/// The trajectory as columns, in the units their names carry: what the CSV prints,
/// and what the Python module gives as numpy arrays.
struct TrajectoryTable {
  /// values[c][row] of the numeric column TrajectoryColumns()[c] (every column but
  /// the last, "event").
  std::vector<std::vector<double>> values;
  std::vector<std::string> events;  // the "event" column: time, station, ground, end, start
  std::size_t rows() const { return events.size(); }
};

/// One row per sample. An end sample at the time of the sample before it (a
/// requested time that falls on t_end) is not repeated.
TrajectoryTable MakeTrajectoryTable(const dynamics::VehicleModel<double>& model,
                                    const dynamics::SimulationResult& result);

/// The CSV text of a table: header line, then one row per sample, 15 significant digits.
std::string TrajectoryCsv(const TrajectoryTable& table);

/// TrajectoryCsv(MakeTrajectoryTable(model, result)).
std::string TrajectoryCsv(const dynamics::VehicleModel<double>& model,
                          const dynamics::SimulationResult& result);

/// Writes TrajectoryCsv to PATH.tmp and renames it to `path`. Throws std::runtime_error.
void WriteTrajectory(const std::string& path, const dynamics::VehicleModel<double>& model,
                     const dynamics::SimulationResult& result);

}  // namespace aerofit::data

// A case file (docs/case-format.md): one YAML per simulated flight — the vehicle,
// its environment, the aero database it flies with, the initial state, what to
// output, and how to integrate. Everything is validated and converted to SI and
// radians here, so the rest of aerofit never sees a degree or a missing value.
#pragma once

#include <string>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/dynamics/simulation_settings.hpp"
#include "aerofit/dynamics/state.hpp"
#include "aerofit/dynamics/trajectory.hpp"
#include "aerofit/dynamics/vehicle_model.hpp"

namespace aerofit::data {

struct CaseFile {
  std::string path;                // as given to ReadCase
  std::string name;                // a file-name-safe identifier: [A-Za-z0-9_.-]+
  std::string description;         // optional
  std::string aero_database_path;  // resolved against the case file's directory
  AeroDatabaseMetadata aero_metadata;
  /// Vehicle, gravity, atmosphere and aero database; r_cm_m is the vehicle's centre
  /// of mass, which equals the database's (ReadCase checks).
  dynamics::VehicleModel<double> model;
  double t0_s = 0.0;
  /// Position (planet frame, z down), body velocity, body rates (rad/s), Euler
  /// parameters (dim 13), see aerofit/dynamics/state.hpp.
  dynamics::QuaternionState<double> initial_state = dynamics::QuaternionState<double>::Zero();
  dynamics::OutputPlan plan;
  dynamics::SimulationSettings settings;
};

/// Reads, converts and validates a case file and the files it names. Throws
/// InputError naming file, line and key on any bad input.
CaseFile ReadCase(const std::string& path);

}  // namespace aerofit::data

// The kinematic reconstruction job (docs/kinematic.md): a flight case with `mode:
// kinematic` reconstructed with the IMU as the input (aerofit/estimation/flight/kinematic_fit.hpp).
// `aerofit reconstruct`, the Python module and a user's program call it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "aerofit/data/flight_case.hpp"
#include "aerofit/estimation/flight/kinematic_fit.hpp"

namespace aerofit::jobs {

struct KinematicInputs {
  estimation::FlightMeasurements flight;
  std::vector<estimation::FreeCoefficient> free;
  estimation::KinematicOptions options;
};

/// Converts a kinematic flight case (one flight; data::FlightCase::mode kKinematic).
KinematicInputs MakeKinematicInputs(const data::FlightCase& c, bool progress);

struct KinematicRun {
  data::FlightCase flight_case;
  KinematicInputs inputs;
  estimation::KinematicResult result;
  std::string time_utc;
  std::vector<std::string> input_files;

  std::string SummaryJson() const;    // reconstruct_summary.json, "mode": "kinematic"
  std::string ResidualsCsv() const;   // residuals.csv
  std::string TrajectoryCsv() const;  // trajectory_<flight>.csv
  std::string FullReport() const { return result.FullReport(); }
};

/// Runs the kinematic reconstruction of the case. Throws JobError (kFailed) when the
/// estimator throws; a fit that does not converge is a result.
KinematicRun ReconstructKinematic(const data::FlightCase& c, KinematicInputs in);

/// Whether the flight case at `path` says `mode: kinematic` (its YAML read, nothing
/// else: for a caller that dispatches, as the Python module's aerofit.reconstruct).
/// Throws InputError as the YAML reader does.
bool IsKinematicCaseFile(const std::string& path);

/// Reads the case and reconstructs it (it must say `mode: kinematic`).
KinematicRun ReconstructKinematicCaseAt(const std::string& case_path, bool progress = false);

/// Writes residuals.csv, trajectory_<flight>.csv, reconstruct_summary.json and, when
/// converged, reconstructed.aero.yaml (else removes an earlier one) into `dir`, after
/// checking that no output would replace an input (data::InputError, key `dir`).
void WriteKinematicChecked(const KinematicRun& run, const std::filesystem::path& dir);

}  // namespace aerofit::jobs

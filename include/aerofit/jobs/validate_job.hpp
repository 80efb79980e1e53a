// The `validate` job (docs/validate.md): is an aero database consistent with a
// case's data? For a range case (`shots:`) each shot's initial state is fitted with
// the database held and its residuals judged per shot and channel against the stated
// sigmas; for a flight case (`flights:`) each flight is reconstructed with the
// database held (the segment states, and the sensor biases where the case estimates
// them) and judged the same way. `aerofit validate`, the Python module's
// aerofit.validate and a user's program call it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/fit_case.hpp"
#include "aerofit/data/flight_case.hpp"
#include "aerofit/dynamics/aero_database.hpp"
#include "aerofit/jobs/fit_inputs.hpp"
#include "aerofit/jobs/reconstruct_inputs.hpp"

namespace aerofit::jobs {

enum class ValidateKind { kRange, kFlight };

/// A case and a database, read and checked against each other: what Validate runs.
struct ValidateInputs {
  ValidateKind kind = ValidateKind::kRange;
  std::string case_name, case_path, aero_path;
  data::AeroDatabaseFile database;              // as read
  dynamics::AeroDatabase<double> flown;         // as flown (tie_yaw_to_pitch applied)
  std::optional<data::FitCase> range_case;      // kRange
  FitInputs range_inputs;                       // kRange: no free coefficient
  std::optional<data::FlightCase> flight_case;  // kFlight
  ReconstructInputs flight_inputs;              // kFlight: no free coefficient
  std::vector<std::string> files;               // every file read, as the readers named them
};

/// Reads the case at `case_path` (a range case, or a flight case when it has
/// `flights:` and no `shots:`) and the database at `aero_path`, and checks that the
/// database shares the case's reference, centre of mass and static model. Throws
/// data::InputError naming the database key that differs.
ValidateInputs ReadValidateInputs(const std::string& case_path, const std::string& aero_path);

/// The verdict, with its files.
struct ValidateRun {
  ValidateKind kind = ValidateKind::kRange;
  std::string case_name;
  double tolerance_sigma = 3.0;
  bool consistent = false;
  /// What failed, worst first ("shot3 theta_deg", "f1 accel_x_m_s2 (worst at ...)").
  std::vector<std::string> failed;
  std::vector<std::string> input_files;  // what ValidateAt read (the output guard)

  const std::string& SummaryJson() const { return summary_json_; }    // validate_summary.json
  const std::string& ResidualsCsv() const { return residuals_csv_; }  // validate_residuals.csv
  /// The table `aerofit validate` prints, with the verdict.
  const std::string& FullReport() const { return report_; }

  std::string summary_json_, residuals_csv_, report_;  // filled by Validate
};

/// Judges the database against the case: a shot's (flight's) channel is consistent
/// when the RMS of residual/sigma is at most `tolerance_sigma`. Throws JobError:
/// kBadInput unless `tolerance_sigma` is a positive number; kFailed "CASE: the state
/// fit failed: ..." when the estimator throws.
ValidateRun Validate(const ValidateInputs& in, double tolerance_sigma);

/// ReadValidateInputs and Validate: what a library user calls.
ValidateRun ValidateAt(const std::string& case_path, const std::string& aero_path,
                       double tolerance_sigma = 3.0);

/// The files WriteValidate writes into `dir`.
std::vector<std::filesystem::path> ValidateOutputPaths(const std::filesystem::path& dir);

/// Writes validate_summary.json and validate_residuals.csv into `dir` (created if
/// need be), both or neither. Throws std::runtime_error when they cannot be written.
void WriteValidate(const ValidateRun& run, const std::filesystem::path& dir);

/// Writes the run into `dir` as WriteValidate does, after checking that no output
/// would replace one of run.input_files (data::InputError otherwise, key `dir`).
void WriteValidateChecked(const ValidateRun& run, const std::filesystem::path& dir);

inline constexpr char kValidateSummaryFile[] = "validate_summary.json";
inline constexpr char kValidateResidualsFile[] = "validate_residuals.csv";

}  // namespace aerofit::jobs

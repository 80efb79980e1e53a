#include "aerofit/jobs/validate_job.hpp"

#include <cmath>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/data/result_manifest.hpp"
#include "aerofit/estimation/toolkit/free_coefficients.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "data/created_directories.hpp"
#include "data/database_check.hpp"
#include "data/input_record.hpp"
#include "data/text_file.hpp"
#include "data/yaml_map.hpp"
#include "jobs/job_memory.hpp"
#include "jobs/validate_kinds.hpp"

namespace aerofit::jobs {
namespace {

namespace fs = std::filesystem;

// A range case has `shots:`, a flight case `flights:`.
ValidateKind KindOf(const std::string& path) {
  const YAML::Node root = data::LoadYamlFile(path);  // InputError if unreadable
  if (root.IsMap() && root["flights"] && !root["shots"]) return ValidateKind::kFlight;
  return ValidateKind::kRange;
}

bool SameCurve(const dynamics::Curve<double>& a, const dynamics::Curve<double>& b) {
  return a.form == b.form && a.argument == b.argument && a.coefficients == b.coefficients &&
         a.nodes == b.nodes && a.mach_nodes == b.mach_nodes && a.values == b.values;
}

// The database against a range case: the same reference, so that its coefficients
// mean what the case's do. Throws InputError at the database key that differs.
// Returns the database to fly: with tie_yaw_to_pitch, C_n(r-beta_dot) set from
// C_m(q+alpha_dot).
dynamics::AeroDatabase<double> CheckRangeDatabase(const data::AeroDatabaseFile& file,
                                                  const std::string& path, const data::FitCase& c) {
  const dynamics::AeroDatabase<double>& db = file.database;
  const data::YamlMap root(path, data::LoadYamlFile(path), "", 1);
  data::CheckDatabaseAgainstCase(file, path, data::ReferenceOf(c));
  if (db.static_model == dynamics::StaticModel::kBodyAxes)
    for (const data::FitShot& s : c.shots)
      if ((s.model.r_cm_m - c.model.r_cm_m).cwiseAbs().maxCoeff() > data::kCentreOfMassTolerance_m)
        root.Fail("static_model", "body_axes, but shot " + s.id + " of " + c.path +
                                      " moves the centre of mass (conditions.centre_of_mass_m), "
                                      "which only an axisymmetric database allows");
  dynamics::AeroDatabase<double> fly = db;
  if (c.tie_yaw_to_pitch) {
    estimation::TieYawToPitch(&fly);
    if (!db.c_n_r_minus_beta_dot.IsZero() &&
        !SameCurve(db.c_n_r_minus_beta_dot, fly.c_n_r_minus_beta_dot)) {
      const std::optional<data::YamlMap> dynamic = root.OptionalMap("dynamic");
      const std::string message =
          "differs from C_m_q_plus_alpha_dot (with beta for alpha), but the fit case " + c.path +
          " ties yaw to pitch (tie_yaw_to_pitch: true); remove it or make it the same curve";
      if (dynamic) dynamic->Fail("C_n_r_minus_beta_dot", message);
      throw data::InputError(path, 0, "dynamic.C_n_r_minus_beta_dot", message);
    }
  }
  return fly;
}

}  // namespace

ValidateInputs ReadValidateInputs(const std::string& case_path, const std::string& aero_path) {
  data::InputRecord record;  // the case and its files, the database and its tables
  ValidateInputs in;
  in.kind = KindOf(case_path);
  in.case_path = case_path;
  in.aero_path = aero_path;
  if (in.kind == ValidateKind::kRange) {
    in.range_case = data::ReadFitCase(case_path);
    in.case_name = in.range_case->name;
    in.range_inputs = MakeFitInputs(*in.range_case, false);
    in.range_inputs.free.clear();  // the database is held: only the states are fitted
    if (!data::InputExists(aero_path))
      throw data::InputError(aero_path, 0, "--aero", "no such file");
    in.database = data::ReadAeroDatabaseFile(aero_path);
    in.flown = CheckRangeDatabase(in.database, aero_path, *in.range_case);
  } else {
    in.flight_case = data::ReadFlightCase(case_path);
    data::RequireSixDofMode(*in.flight_case, "validate");
    in.case_name = in.flight_case->name;
    if (!data::InputExists(aero_path))
      throw data::InputError(aero_path, 0, "--aero", "no such file");
    in.database = data::ReadAeroDatabaseFile(aero_path);
    // The case's reference, centre of mass and static model, or the database's
    // numbers mean something else.
    data::CheckDatabaseAgainstCase(in.database, aero_path, data::ReferenceOf(*in.flight_case));
    in.flight_inputs = MakeReconstructInputs(*in.flight_case, false, /*free_database=*/false);
    in.flown = in.database.database;
    if (in.flight_case->tie_yaw_to_pitch) estimation::TieYawToPitch(&in.flown);
  }
  in.files = record.files();
  return in;
}

ValidateRun Validate(const ValidateInputs& in, double tolerance_sigma) {
  if (!std::isfinite(tolerance_sigma) || !(tolerance_sigma > 0.0))
    throw JobError(JobError::Kind::kBadInput,
                   "tolerance_sigma: must be a positive number of "
                   "sigmas, got " +
                       data::FormatG(tolerance_sigma, 6));
  CheckJobMemory(EstimateValidateMemory(in), "validation", in.case_path);
  ValidateRun run = in.kind == ValidateKind::kRange ? ValidateRange(in, tolerance_sigma)
                                                    : ValidateFlight(in, tolerance_sigma);
  run.input_files = in.files;
  return run;
}

ValidateRun ValidateAt(const std::string& case_path, const std::string& aero_path,
                       double tolerance_sigma) {
  return Validate(ReadValidateInputs(case_path, aero_path), tolerance_sigma);
}

std::vector<fs::path> ValidateOutputPaths(const fs::path& dir) {
  return {dir / kValidateSummaryFile, dir / kValidateResidualsFile,
          dir / data::ManifestFileName("validate")};
}

void WriteValidateChecked(const ValidateRun& run, const fs::path& dir) {
  data::OutputGuard guard(run.input_files);
  for (const fs::path& p : ValidateOutputPaths(dir)) guard.AddFile(p, "dir");
  guard.Check();
  WriteValidate(run, dir);
}

void WriteValidate(const ValidateRun& run, const fs::path& dir) {
  data::CreatedDirectories created(dir);
  data::AtomicFileSet files;
  files.Write((dir / kValidateResidualsFile).string(), run.ResidualsCsv());
  files.Write((dir / kValidateSummaryFile).string(), run.SummaryJson());
  files.Seal(dir / data::ManifestFileName("validate"), "validate");
  files.Commit();
  created.Keep();
}

}  // namespace aerofit::jobs

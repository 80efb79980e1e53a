#include "data/database_check.hpp"

#include <algorithm>
#include <cmath>

#include "aerofit/data/numbers.hpp"
#include "data/settings_names.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data {

namespace {

bool SameLength(double a, double b) {
  return std::abs(a - b) <= kReferenceRelativeTolerance * std::max(std::abs(a), std::abs(b));
}

std::string VectorText(const Eigen::Vector3d& v) {
  std::string s = "(";  // appended piece by piece: GCC 12 warns falsely on a + chain
  for (int i = 0; i < 3; ++i) {
    s.append(FormatG(v[i], 6));
    s.append(i < 2 ? ", " : ")");
  }
  return s;
}

}  // namespace

CaseReference ReferenceOf(const FitCase& c) {
  CaseReference r;
  r.database = &c.model.aero;
  r.centre_of_mass_m = c.aero_metadata.centre_of_mass_m;
  r.description =
      "the fit case " + c.path + " (its vehicle's database " + c.aero_database_path + ")";
  return r;
}

CaseReference ReferenceOf(const FlightCase& c) {
  CaseReference r;
  r.database = &c.model.aero;
  r.centre_of_mass_m = c.aero_metadata.centre_of_mass_m;
  r.description = "the flight case " + c.path + " (its database " + c.aero_database_path + ")";
  r.same_static_model = true;
  return r;
}

void CheckDatabaseAgainstCase(const AeroDatabaseFile& file, const std::string& path,
                              const CaseReference& reference) {
  const dynamics::AeroDatabase<double>& db = file.database;
  const dynamics::AeroDatabase<double>& want = *reference.database;
  const YamlMap root(path, LoadYamlFile(path), "", 1);
  const YamlMap ref = root.Map("reference");
  const std::string of_case = " of " + reference.description;
  auto length = [&](const char* key, double value, double expected, const char* what) {
    if (SameLength(value, expected)) return;
    ref.Fail(key, FormatG(value, 10) + " differs from the " + what + " " + FormatG(expected, 10) +
                      of_case + ": its coefficients are normalised by another reference");
  };
  length("length_m", db.reference_length_m, want.reference_length_m, "reference length");
  length("area_m2", db.reference_area_m2, want.reference_area_m2, "reference area");
  length("roll_length_m", db.roll_length_m, want.roll_length_m, "roll length");
  length("pitch_length_m", db.pitch_length_m, want.pitch_length_m, "pitch length");
  length("yaw_length_m", db.yaw_length_m, want.yaw_length_m, "yaw length");
  if (db.rate_nondim != want.rate_nondim)
    ref.Fail("rate_nondim", NameOf(RateNondimNames(), db.rate_nondim) +
                                " differs from the rate non-dimensionalisation " +
                                NameOf(RateNondimNames(), want.rate_nondim) + of_case);
  const Eigen::Vector3d& cm = file.metadata.centre_of_mass_m;
  if ((cm - reference.centre_of_mass_m).cwiseAbs().maxCoeff() > kCentreOfMassTolerance_m)
    ref.Fail("centre_of_mass_m",
             VectorText(cm) + " m differs from the centre of mass " +
                 VectorText(reference.centre_of_mass_m) + " m" + of_case +
                 "; dynamic coefficients cannot be moved to another centre of mass");
  if (reference.same_static_model && db.static_model != want.static_model)
    root.Fail("static_model", NameOf(StaticModelNames(), db.static_model) +
                                  " differs from the static model " +
                                  NameOf(StaticModelNames(), want.static_model) + of_case);
}

}  // namespace aerofit::data

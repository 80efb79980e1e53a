#pragma once
// One database-against-case check (issue 12, "one of each concept"): a database given
// to replay or validate must be defined with the case's reference geometry, rate
// non-dimensionalisation and centre of mass, or its coefficients mean something else.
// A mismatch is reported at the database's own key and line (reference.length_m, ...),
// naming the case's value.
#include <Eigen/Core>
#include <string>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/fit_case.hpp"
#include "aerofit/data/flight_case.hpp"
#include "aerofit/dynamics/aero_database.hpp"

namespace aerofit::data {

/// The centre of mass of a case and of its databases must agree to this, m: they are
/// written exactly, so this only allows for a hand-typed rounding.
inline constexpr double kCentreOfMassTolerance_m = 1e-9;
/// Reference lengths and areas must agree to this, relative.
inline constexpr double kReferenceRelativeTolerance = 1e-9;

/// What the database is checked against: the case's database and centre of mass, and
/// how to name them in a message ("the fit case capsule.yaml (its vehicle's database
/// start.aero.yaml)").
struct CaseReference {
  const dynamics::AeroDatabase<double>* database = nullptr;
  Eigen::Vector3d centre_of_mass_m = Eigen::Vector3d::Zero();
  std::string description;
  /// Also require the same static model (axisymmetric or body axes).
  bool same_static_model = false;
};

/// The reference of a fit case (its vehicle's database and centre of mass).
CaseReference ReferenceOf(const FitCase& c);
/// The reference of a flight case, the static model included.
CaseReference ReferenceOf(const FlightCase& c);

/// Throws InputError at the key of database file `path` (already read into `file`)
/// whose value differs from the case's.
void CheckDatabaseAgainstCase(const AeroDatabaseFile& file, const std::string& path,
                              const CaseReference& reference);

}  // namespace aerofit::data

// The aero database file (docs/aero-database.md): reference geometry, the centre of
// mass the coefficients belong to, the rate non-dimensionalisation, and every
// coefficient curve. What WriteAeroDatabase writes, ReadAeroDatabase reads back
// unchanged (every number printed exactly).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "aerofit/dynamics/aero_database.hpp"

namespace aerofit::data {

class AtomicFileSet;  // aerofit/data/atomic_file.hpp

/// What the file says besides the dynamics::AeroDatabase itself.
struct AeroDatabaseMetadata {
  std::string name;         // optional in the file
  std::string description;  // optional
  std::string source;       // optional: where the numbers came from (a fit, a report)
  /// r_CM from the model origin O to the centre of mass, model axes parallel to body
  /// axes, m: the centre of mass the dynamic coefficients belong to.
  Eigen::Vector3d centre_of_mass_m = Eigen::Vector3d::Zero();
};

struct AeroDatabaseFile {
  dynamics::AeroDatabase<double> database;
  AeroDatabaseMetadata metadata;
};

/// Reads and validates an aero database YAML (and the CSV tables it names, relative
/// to it). Throws InputError naming file, line and key.
AeroDatabaseFile ReadAeroDatabaseFile(const std::string& path);
dynamics::AeroDatabase<double> ReadAeroDatabase(const std::string& path);

/// Writes the database to `path`, tables to PATHSTEM.KEY.csv beside it, each through
/// a temporary file renamed into place (the YAML last). Throws std::invalid_argument
/// for a database that is not valid (or holds curves of the static model it does
/// not use), std::runtime_error when a file cannot be written.
void WriteAeroDatabase(const std::string& path, const dynamics::AeroDatabase<double>& database,
                       const AeroDatabaseMetadata& metadata);

/// The same, staged in `files` (committed with the rest of a result set).
void WriteAeroDatabase(const std::string& path, const dynamics::AeroDatabase<double>& database,
                       const AeroDatabaseMetadata& metadata, AtomicFileSet* files);

/// One file's path and contents.
struct FileText {
  std::string path;
  std::string text;
};

/// What WriteAeroDatabase(path, ...) writes, not written: each table, then the
/// YAML, so that a database can be read back from memory (data::InMemoryFile) by
/// the same reader. Throws as WriteAeroDatabase does for a database that is not valid.
std::vector<FileText> AeroDatabaseTexts(const std::string& path,
                                        const dynamics::AeroDatabase<double>& database,
                                        const AeroDatabaseMetadata& metadata);

/// Every file WriteAeroDatabase(path, ...) may write, whatever the database: `path`
/// and PATHSTEM.KEY.csv beside it for every curve key (static, either model, and
/// dynamic), for the outputs a run declares before it runs (aerofit/data/output_guard.hpp).
std::vector<std::string> AeroDatabaseFiles(const std::string& path);

}  // namespace aerofit::data

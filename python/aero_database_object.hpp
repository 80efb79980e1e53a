// aerofit.AeroDatabase (docs/python.md, "Aero databases"): an aero database file
// held in Python, loaded from a file or a dict, taken from a fit or a reconstruction,
// evaluated, saved, and passed wherever a function takes a database path. Passed, it
// is the YAML and CSV texts data::WriteAeroDatabase would write, read back through
// data::InMemoryFile by the same reader (python/file_argument.hpp), so a job sees
// exactly what a saved file would give it.
#pragma once

#include <string>
#include <vector>

#include "aerofit/data/aero_database_io.hpp"

namespace aerofit::python {

struct AeroDatabaseObject {
  data::AeroDatabaseFile file;
  /// The files it was read from (none for a fit's): save() never replaces one of
  /// them (docs/case-format.md, "Outputs never replace inputs").
  std::vector<std::string> inputs;
};

}  // namespace aerofit::python

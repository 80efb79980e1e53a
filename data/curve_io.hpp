// One coefficient curve in the aero database YAML: a constant, a polynomial in an
// angle (rad or deg) or in Mach, or a C1 table in a CSV file beside the YAML
// (docs/aero-database.md, "Curves").
#pragma once

#include <string>
#include <string_view>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/dynamics/curve.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data {

/// Reads the curve under `key` of `block`. A table's CSV is named relative to
/// block.file(). Angles are converted to radians. Throws InputError.
dynamics::Curve<double> ReadCurve(const YamlMap& block, std::string_view key);

/// Reads a table CSV: `ARG_deg|ARG_rad|mach,value`, or `mach,ARG_deg|ARG_rad,value`
/// in long form on a full grid. Throws InputError naming the CSV's line and column.
dynamics::Curve<double> ReadCurveTable(const std::string& csv_path);

/// The curve as a one-line YAML flow mapping. A table is written (through `files`)
/// to `table_path`, and referred to in the YAML as `table_name` (relative to the
/// YAML file). Angles are written in radians, every number exactly.
std::string CurveToYaml(const dynamics::Curve<double>& curve, const std::string& table_name,
                        const std::string& table_path, AtomicFileSet* files);

/// The same, a table's CSV text put in `*table_csv` instead of written (left empty
/// for a curve without a table), for a database held in memory (the Python module's
/// aerofit.AeroDatabase, read back through data::InMemoryFile).
std::string CurveToYaml(const dynamics::Curve<double>& curve, const std::string& table_name,
                        std::string* table_csv);

/// "alpha", "beta", "alpha_t", "mach" (the names used in the files).
const char* ArgumentName(dynamics::CurveArgument argument);

}  // namespace aerofit::data

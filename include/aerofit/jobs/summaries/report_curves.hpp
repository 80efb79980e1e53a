// The coefficient curves of a run's database for `aerofit report` (docs/report.md):
// each curve's value and its derivative with respect to each of its terms (the curve
// is linear in its polynomial coefficients and table values alike), over the range
// of its argument that the run's trajectories cover and a quarter of that width
// beyond each end (drawn as extrapolation). Written as the JSON the report script
// reads (CURVES.json); evaluated here with the curve code the fit itself uses.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "aerofit/dynamics/aero_database.hpp"
#include "aerofit/dynamics/curve.hpp"

namespace aerofit::jobs {

/// The range of one curve argument over the trajectories (deg, or Mach).
struct ArgumentRange {
  double lo, hi, sum;
  long count = 0;
  ArgumentRange();
  void Add(double v);  // ignores NaN (an empty cell)
  bool Empty() const { return count == 0; }
};

struct DataRanges {
  ArgumentRange alpha_deg, beta_deg, alpha_t_deg, mach;
  /// The range a curve of `argument` is drawn over; a constant is drawn against alpha_T.
  const ArgumentRange& Of(dynamics::CurveArgument argument) const;
};

/// The ranges over trajectory files (CSV with columns mach and alpha_t_deg, and
/// alpha_deg and beta_deg where present: fit_trajectory_SHOT.csv of a fit,
/// trajectory_FLIGHT.csv of a reconstruction). Throws data::InputError naming the
/// file and a missing column.
DataRanges ReadDataRanges(const std::vector<std::string>& trajectory_files);

/// CURVES.json of every curve of the database's static model and the dynamic
/// ones. A (Mach, angle) table is drawn against its angle at the mean Mach of the
/// data, unless `mach_slice_angle_rad` holds its key: then against Mach at that
/// angle node (a reconstruction, whose free terms are the nodes at one angle).
std::string CurvesJson(const dynamics::AeroDatabase<double>& db, const DataRanges& ranges,
                       const std::map<std::string, double>& mach_slice_angle_rad = {});

/// The names of a curve's argument and form as the summaries write them:
/// alpha, beta, alpha_t, mach, none; constant, polynomial, table, table_mach.
const char* CurveArgumentName(dynamics::CurveArgument argument);
const char* CurveFormName(dynamics::Curve<double>::Form form);

}  // namespace aerofit::jobs

// The `lintheory` job (docs/linear-theory.md): each range shot of a fit case reduced
// on its own by linear theory (drag, the tricyclic arms, roll, swerve, C_m_alpha,
// C_m(q+alpha_dot), C_N_alpha, Magnus, S_g with 1-sigma). `aerofit lintheory` and the
// Python module's aerofit.lintheory call it.
#pragma once

#include <string>
#include <vector>

#include "aerofit/data/fit_case.hpp"
#include "aerofit/estimation/linear/linear_reduction.hpp"
#include "aerofit/jobs/fit_inputs.hpp"

namespace aerofit::jobs {

/// Every shot's reduction, in the order of the case.
struct LinearTheoryRun {
  data::FitCase fit_case;
  std::vector<estimation::LinearReduction> shots;
  std::string time_utc;  // when it ran, ISO 8601

  /// True when every shot was reduced (a shot that was not says why in its notes).
  bool AllReduced() const;
  std::string TableCsv() const;     // lintheory.csv (the Table VII-shaped table)
  std::string SummaryJson() const;  // lintheory.json (every value's 1-sigma and notes)
  /// What `aerofit lintheory` prints before the files it wrote.
  std::string FullReport() const;
};

/// Reduces every shot of `c` from `in` (MakeFitInputs of it), each flying the case's
/// starting database for the values linear theory holds.
LinearTheoryRun LinearTheory(const data::FitCase& c, FitInputs in);

/// Reads the fit case at `case_path` and reduces it: what a library user calls.
/// Throws data::InputError for bad input.
LinearTheoryRun LinearTheoryAt(const std::string& case_path);

}  // namespace aerofit::jobs

// From a fit case (data::FitCase, docs/fit-case.md) to what estimation::FitRange
// takes: per shot its measurements with its own model, the free coefficients with
// their starting values and bounds, and the solver options. Also the integrator
// settings `replay` flies the shots with, so that fit and replay integrate alike.
#pragma once

#include <string>
#include <vector>

#include "aerofit/data/fit_case.hpp"
#include "aerofit/dynamics/simulation_settings.hpp"
#include "aerofit/estimation/range/range_fit.hpp"

namespace aerofit::jobs {

struct FitInputs {
  std::vector<estimation::ShotMeasurements> shots;  // in the order of the case
  std::vector<estimation::FreeCoefficient> free;    // in the order of the case's `free`
  estimation::FitOptions options;
};

/// Converts the case. The integrator must be dop853 (the fit differentiates through
/// the templated DOP853 integrator): any other is refused with an InputError at
/// settings.integrator. `settings.max_steps` is used when the case gives it;
/// otherwise estimation's own small limit (FitOptions), which keeps a trial step far
/// from the data from integrating for minutes.
/// \param[in] progress  one line per Ceres iteration on stdout
FitInputs MakeFitInputs(const data::FitCase& c, bool progress);

/// The settings each shot is replayed with: the case's (dop853, quaternion
/// attitude, exact formulation, its tolerances). Throws InputError for another
/// integrator, as MakeFitInputs does.
dynamics::SimulationSettings ReplaySettings(const data::FitCase& c);

/// One `free` entry of a fit or flight case as the estimators take it (its Mach
/// terms described from `aero`). Throws InputError at `case_path`, the entry's line,
/// key `free`, for a coefficient that is not a curve of the database.
estimation::FreeCoefficient FreeCoefficientOf(const data::FreeCoefficientSpec& f,
                                              const dynamics::AeroDatabase<double>& aero,
                                              const std::string& case_path);

/// The case's loss as written in it and in the summary: none, huber, cauchy.
estimation::LossKind LossKindOf(const std::string& loss);

}  // namespace aerofit::jobs

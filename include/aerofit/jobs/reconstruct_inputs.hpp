// From a flight case (data::FlightCase, docs/flight-case.md) to what
// estimation::Reconstruct takes: the flights (fitted channels only, sigmas
// resolved), the free coefficients and the options. `reconstruct` and the flight
// `validate` both start here.
#pragma once

#include <vector>

#include "aerofit/data/flight_case.hpp"
#include "aerofit/estimation/flight/flight_fit.hpp"

namespace aerofit::jobs {

struct ReconstructInputs {
  std::vector<estimation::FlightMeasurements> flights;
  std::vector<estimation::FreeCoefficient> free;
  estimation::ReconstructOptions options;
};

/// Converts the case. `free_database` false holds every coefficient (validate: only
/// the states, biases and density scale are fitted).
/// \param[in] progress  one line per Ceres iteration on stdout
ReconstructInputs MakeReconstructInputs(const data::FlightCase& c, bool progress,
                                        bool free_database = true);

}  // namespace aerofit::jobs

// The `priors:` list of a flight case (docs/flight-case.md, "priors"): holds and
// Gaussian priors on named scalar parameters of the reconstruction. Internal to the
// data library and jobs::MakeReconstructInputs.
#pragma once

#include <string>

#include "aerofit/data/flight_case.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data {

/// A parameter name as written to its SI name: a name ending in `_deg` or `_deg_s`
/// becomes `_rad` or `_rad_s`, and `*to_si` the factor pi/180 (1 otherwise).
std::string SiParameterName(const std::string& name, double* to_si);

/// Reads `root`'s optional `priors:` list into c->priors: each item
/// `{parameter: NAME, value: V, sigma: S}` or `{parameter: NAME, held: V}`. Checks
/// the keys, a sigma that is not finite and positive, `held` given with `value` or
/// `sigma`, and a parameter named twice; not the names themselves (they depend on
/// the free coefficients and flights: jobs::MakeReconstructInputs checks them).
void ReadFlightCasePriors(const YamlMap& root, FlightCase* c);

}  // namespace aerofit::data

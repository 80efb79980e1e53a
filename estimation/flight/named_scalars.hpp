// The reconstruction's named scalar parameters, the one registry that priors and
// holds name (docs/reconstruct.md, "Priors and holds"): each name with where its
// value lives (a parameter block and a component of it, or an Euler angle of the
// first segment's state). A new kind of parameter needs only its entries here.
// Internal to the estimation library.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "estimation/flight/flight_stages.hpp"

namespace aerofit::estimation {

struct NamedScalar {
  std::string name;
  double* block = nullptr;  // null when only the names were asked for
  int block_size = 0;
  int index = 0;       // the component; for an Euler angle 0 phi, 1 theta, 2 psi
  double sign = 1.0;   // the scalar is sign * block[index] (the altitude is -z)
  bool euler = false;  // an Euler angle of a 13-state's attitude (not holdable)
  bool state = false;  // in a segment's state (its manifold is a product)
};

/// Every named scalar of the reconstruction, in the covariance's order: the free
/// terms, then per flight its gyro and accelerometer biases, density scale, wind
/// nodes and first-segment initial state. `s` null: names only.
std::vector<NamedScalar> NamedScalars(const std::vector<std::string>& flight_ids,
                                      const std::vector<FreeCoefficient>& free,
                                      const ReconstructOptions& o, FlightStart* s);

/// The registry entry of `name`, or null.
const NamedScalar* FindNamedScalar(const std::vector<NamedScalar>& all, const std::string& name);

/// The held components of each block (ReconstructOptions::priors with held), after
/// setting each to its held value in the blocks of `s`.
std::map<const double*, std::vector<int>> ApplyHolds(const std::vector<FreeCoefficient>& free,
                                                     const ReconstructOptions& o, FlightStart* s);

}  // namespace aerofit::estimation

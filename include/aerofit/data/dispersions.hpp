// The dispersions of a Monte Carlo study (`aerofit disperse`): a case's optional
// `dispersions:` block (docs/fit-case.md, "dispersions"), read by both the fit case and
// the flight (reconstruct) case. The fit and the reconstruction ignore it.
#pragma once

#include <array>

namespace aerofit::data {

// Declared only: a public header (cmake/public_headers.cmake) that does not pull in
// the internal data/yaml_map.hpp.
class YamlMap;

/// The stated 1-sigma dispersions of a Monte Carlo study (`aerofit disperse`), from a
/// case's optional `dispersions:` block (docs/fit-case.md, "dispersions"). SI inside.
/// Each is an independent normal draw about the nominal; 0 means not dispersed.
struct Dispersions {
  bool given = false;  // the case has a dispersions block
  int line = 0;        // the block's line (0 when absent)
  // aero: fitted (default) draws the fitted terms from the fit's covariance; aero: none
  // holds them
  bool aero_from_fit = true;
  std::array<double, 3> position_m{};         // x, y, z of the initial position (planet axes)
  std::array<double, 3> velocity_body_m_s{};  // u, v, w
  std::array<double, 3> rates_rad_s{};        // p, q, r
  std::array<double, 3> attitude_rad{};       // small rotation about the body x, y, z axes
  double density_relative = 0.0;              // 1-sigma of the density's scale factor
  double mass_relative = 0.0;                 // of the mass's scale factor
  double inertia_relative = 0.0;              // of the inertia tensor's scale factor
  std::array<double, 3> centre_of_mass_m{};   // xi, eta, zeta offsets
  std::array<double, 3> wind_ned_m_s{};       // a steady wind added: north, east, down
  /// True when any dispersion above is non-zero or aero_from_fit.
  bool Any() const;
};

/// Reads `root`'s optional `dispersions` mapping (root is the case's top-level map).
/// Absent: a default Dispersions (given = false). Throws InputError naming file, line, key.
Dispersions ReadDispersions(const YamlMap& root);

}  // namespace aerofit::data

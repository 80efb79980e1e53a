// What a static-pressure port reads (the flight channel p_pa): the atmosphere's
// static pressure at the vehicle plus the static-source position error, seen
// through an optional first-order lag (docs/reconstruct.md, "Static pressure").
//
//   reading = p(h) + K(M) q_c(p, M) - tau dp/dt
//
// p(h): the case atmosphere's pressure (dynamics::Atmosphere::Pressure; the density
// scale of a reconstruction does not act on it). q_c: the impact pressure, the
// pitot-minus-static pressure of an ideal probe (gamma = 1.4):
//   M <= 1: isentropic, q_c = p ((1 + 0.2 M^2)^3.5 - 1);
//   M > 1: Rayleigh's pitot formula (normal shock ahead of the probe),
//          q_c = p (166.9216 M^7 / (7 M^2 - 1)^2.5 - 1);
// the two agree at M = 1 (q_c/p = 0.8929). K(M): the position-error coefficient
// dP/q_c, a constant, or linear in Mach between `mach_nodes` (end values held).
// Lag: a pneumatic line of time constant tau obeys dp_s/dt = (P - p_s) / tau, whose
// solution for a slowly varying input is p_s = P - tau dP/dt + O(tau^2 d2P/dt2);
// the model takes that first-order term with dP/dt = (dp/dh)(dh/dt) of the static
// pressure alone (dp/dh a central difference of p(h) over 1 m, dh/dt = -V_Z planet).
// It holds when tau is small beside the time over which dp/dt changes (tau |d2p/dt2|
// << |dp/dt|) and the change of K q_c over tau is small beside the noise.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace aerofit::estimation {

/// The static-source model of a flight's pressure channel: the Mach nodes of K
/// (none or one: K constant) and the lag. K's values are a parameter block (free)
/// or held (ReconstructOptions::static_source).
struct StaticSourceModel {
  std::vector<double> mach_nodes;  // increasing; empty: K is one constant
  double lag_s = 0.0;              // tau >= 0; 0: no lag
  int KCount() const { return mach_nodes.size() > 1 ? static_cast<int>(mach_nodes.size()) : 1; }
};

/// A static-source K's parameter name: "ID static source K", or with Mach nodes
/// "ID static source K@M0.5".
inline std::string StaticSourceKName(const std::string& flight, const StaticSourceModel& source,
                                     int k) {
  std::string name = flight + " static source K";
  if (source.mach_nodes.size() > 1) {
    char m[32];
    std::snprintf(m, sizeof m, "@M%.10g", source.mach_nodes[static_cast<std::size_t>(k)]);
    name += m;
  }
  return name;
}

}  // namespace aerofit::estimation

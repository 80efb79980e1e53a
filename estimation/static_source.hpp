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

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "dynamics/equations_of_motion.hpp"
#include "dynamics/rotation.hpp"
#include "dynamics/wind_angles.hpp"

namespace aerofit::estimation {

/// The static-source model of a flight's pressure channel: the Mach nodes of K
/// (none or one: K constant) and the lag. K's values are a parameter block (free)
/// or held (ReconstructOptions::static_source).
struct StaticSourceModel {
  std::vector<double> mach_nodes;  // increasing; empty: K is one constant
  double lag_s = 0.0;              // tau >= 0; 0: no lag
  int KCount() const { return mach_nodes.size() > 1 ? static_cast<int>(mach_nodes.size()) : 1; }
};

/// Impact pressure q_c (Pa) of an ideal pitot probe at static pressure p and Mach M.
template <typename T>
T ImpactPressure(const T& p_pa, const T& mach) {
  using std::pow;
  const T m2 = mach * mach;
  if (mach <= T(1.0)) return p_pa * (pow(T(1.0) + T(0.2) * m2, T(3.5)) - T(1.0));
  // (gamma+1)^2 M^2 / (4 gamma M^2 - 2 (gamma-1)))^(gamma/(gamma-1)) ((1 - gamma + 2
  // gamma M^2) / (gamma + 1)) with gamma = 1.4: 166.9216 M^7 / (7 M^2 - 1)^2.5.
  constexpr double kRayleigh = 166.92158009401058;  // 1.2^3.5 * 6^2.5
  return p_pa * (T(kRayleigh) * pow(mach, T(7.0)) / pow(T(7.0) * m2 - T(1.0), T(2.5)) - T(1.0));
}

/// K at Mach M: k[0] when there are no nodes, else linear between the nodes, the
/// end values held outside.
template <typename T>
T StaticSourceK(const std::vector<double>& mach_nodes, const T* k, const T& mach) {
  const std::size_t n = mach_nodes.size();
  if (n <= 1) return k[0];
  const double m = dynamics::ScalarPart(mach);
  if (m <= mach_nodes.front()) return k[0];
  if (m >= mach_nodes.back()) return k[n - 1];
  std::size_t i = 0;
  while (i + 2 < n && m >= mach_nodes[i + 1]) ++i;
  const T s = (mach - T(mach_nodes[i])) / T(mach_nodes[i + 1] - mach_nodes[i]);
  return k[i] + s * (k[i + 1] - k[i]);
}

/// The static port's reading (Pa) at the 13-state x, with K's values `k`.
template <typename T>
T PredictStaticPressure(const dynamics::VehicleModel<T>& model,
                        const dynamics::QuaternionState<T>& x, const StaticSourceModel& source,
                        const T* k) {
  const T h = -x[2];
  const T p = model.atmosphere.Pressure(h);
  const dynamics::Vec3<T> v_air =
      dynamics::AirVelocityBody<T, dynamics::kQuaternionStateSize>(model, x);
  const T mach = v_air.norm() / model.atmosphere.Evaluate(h).speed_of_sound_m_s;
  T reading = p + StaticSourceK(source.mach_nodes, k, mach) * ImpactPressure(p, mach);
  if (source.lag_s > 0.0) {
    const dynamics::Mat3<T> t_bp = dynamics::BodyToPlanet<T, dynamics::kQuaternionStateSize>(x);
    const T h_dot = -(t_bp.row(2).dot(x.template segment<3>(dynamics::kVelocityIndex)));
    const T dp_dh = (model.atmosphere.Pressure(h + T(0.5)) - model.atmosphere.Pressure(h - T(0.5)));
    reading -= T(source.lag_s) * dp_dh * h_dot;
  }
  return reading;
}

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

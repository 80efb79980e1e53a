// What a static-pressure port reads (aerofit/estimation/flight/static_source.hpp's model), in the
// state's scalar: the impact pressure, K at a Mach number and the port's reading.
// Internal: the templated model behind it reaches no public header.
#pragma once

#include <cmath>
#include <vector>

#include "aerofit/dynamics/rotation.hpp"
#include "aerofit/estimation/flight/static_source.hpp"
#include "dynamics/equations_of_motion.hpp"
#include "dynamics/wind_angles.hpp"

namespace aerofit::estimation {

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

}  // namespace aerofit::estimation

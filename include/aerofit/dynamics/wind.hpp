// The wind: the velocity of the air mass relative to the flat planet, in planet
// axes (north, east, down), steady or a profile in altitude (docs/model.md, "Wind").
// Aerodynamics act on the air-relative velocity (eq 64 with the wind removed).
// Templated like the aero database: a reconstruction may fit the profile's nodes.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "aerofit/dynamics/hermite.hpp"
#include "aerofit/dynamics/rotation.hpp"

namespace aerofit::dynamics {

template <typename T>
struct WindSample {
  Vec3<T> velocity_planet_m_s;  // W_P(h): north, east, down
  Vec3<T> shear_planet_per_s;   // dW_P / dh, 1/s
};

template <typename T>
struct Wind {
  /// Altitude nodes (m, strictly increasing). Empty: no wind. One node: a steady
  /// wind. More: a profile interpolated C1 (as the atmosphere tables), the end
  /// values held outside it.
  std::vector<double> altitude_m;
  /// The air's velocity at each node, planet axes, m/s.
  std::vector<T> north_m_s, east_m_s, down_m_s;

  bool IsZero() const { return altitude_m.empty(); }

  static Wind Steady(const Vec3<double>& w_planet_m_s) {
    Wind m;
    m.altitude_m = {0.0};
    m.north_m_s = {T(w_planet_m_s[0])};
    m.east_m_s = {T(w_planet_m_s[1])};
    m.down_m_s = {T(w_planet_m_s[2])};
    return m;
  }

  /// W_P(h) and its altitude derivative at geometric altitude h (m).
  WindSample<T> Evaluate(const T& h_m) const {
    WindSample<T> s;
    const std::vector<T>* columns[3] = {&north_m_s, &east_m_s, &down_m_s};
    for (int k = 0; k < 3; ++k)
      HermiteEvaluateWithSlope(altitude_m, columns[k]->data(), h_m, &s.velocity_planet_m_s[k],
                               &s.shear_planet_per_s[k]);
    return s;
  }

  template <typename U>
  Wind<U> cast() const {
    Wind<U> m;
    m.altitude_m = altitude_m;
    for (const T& v : north_m_s) m.north_m_s.push_back(U(v));
    for (const T& v : east_m_s) m.east_m_s.push_back(U(v));
    for (const T& v : down_m_s) m.down_m_s.push_back(U(v));
    return m;
  }

  bool IsValid(std::string* error) const {
    const std::size_t n = altitude_m.size();
    if (north_m_s.size() != n || east_m_s.size() != n || down_m_s.size() != n) {
      if (error) *error = "the wind needs north, east and down components at every altitude";
      return false;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(altitude_m[i]) || !std::isfinite(ScalarPart(north_m_s[i])) ||
          !std::isfinite(ScalarPart(east_m_s[i])) || !std::isfinite(ScalarPart(down_m_s[i]))) {
        if (error) *error = "the wind's altitudes and components must be finite";
        return false;
      }
      if (i > 0 && !(altitude_m[i] > altitude_m[i - 1])) {
        if (error) *error = "the wind's altitudes must be strictly increasing";
        return false;
      }
    }
    return true;
  }
};

}  // namespace aerofit::dynamics

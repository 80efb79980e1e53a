// Uniform gravity of a flat, non-rotating planet (lecture eqs 48-57).
#pragma once

#include <string>

#include "aerofit/dynamics/rotation.hpp"

namespace aerofit::dynamics {

struct Gravity {
  double g_m_s2 = 9.80665;

  static Gravity Earth() { return {9.80665}; }  // standard gravity
  static Gravity Mars() { return {3.72076}; }   // Mars mean surface gravity

  /// Gravity force in body axes: [T_BP]^T (0, 0, W), W = m g. eqs (48)-(53)
  /// The moment about the centre of mass is zero, eqs (54)-(57).
  template <typename T>
  Vec3<T> ForceBody(double mass_kg, const Mat3<T>& t_bp) const {
    const double weight_n = mass_kg * g_m_s2;  // eq (48)
    // Third row of [T_BP] is the planet k_P axis seen in body axes.
    return Vec3<T>(t_bp(2, 0) * weight_n, t_bp(2, 1) * weight_n, t_bp(2, 2) * weight_n);
  }
};

}  // namespace aerofit::dynamics

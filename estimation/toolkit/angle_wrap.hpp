#pragma once
// One angle wrap for the estimator, its reports and replay (issue 12, "one angle
// wrap"; it had two forms, std::remainder and a count of whole turns): a difference
// of two angles (measured minus simulated, or a reading against its predecessor)
// brought to [-pi, pi] by whole turns, so that range and flight data may give phi and
// psi wrapped to any interval or unwrapped (issue 11, "angles as measured"). The
// turns are counted on the scalar part: for a Jet the derivative is the
// difference's own, and T = double gives the same number the fit minimised.
#include <cmath>

#include "aerofit/dynamics/scalar.hpp"

namespace aerofit::estimation {

template <typename T>
T WrappedAngleDifference(const T& d) {
  const double turns = std::round(dynamics::ScalarPart(d) / (2 * M_PI));
  return d - T(turns * 2 * M_PI);
}

}  // namespace aerofit::estimation

// What a GNSS receiver reports (the flight channels gnss_n_m, gnss_e_m, gnss_d_m):
// the position of the CM (the antenna is taken at the CM) in the planet frame,
// north-east-down from the case's site (aerofit/data/geodetic.hpp converts the file's
// latitude, longitude and ellipsoidal height), `latency_s` late: the fix logged at
// time t is the position at t - latency, predicted to first order as
// x(t) - latency v_P(t) (the error, latency^2 |dV/dt| / 2, is 5 cm for a 0.1 s
// latency at 1 g).
#pragma once

#include <array>

#include "aerofit/dynamics/rotation.hpp"
#include "aerofit/dynamics/state.hpp"

namespace aerofit::estimation {

template <typename T>
std::array<T, 3> PredictGnssFix(const dynamics::QuaternionState<T>& x, const T& latency_s) {
  const dynamics::Mat3<T> t_bp = dynamics::BodyToPlanet<T, dynamics::kQuaternionStateSize>(x);
  const dynamics::Vec3<T> v_planet = t_bp * x.template segment<3>(dynamics::kVelocityIndex);
  return {x[0] - latency_s * v_planet[0], x[1] - latency_s * v_planet[1],
          x[2] - latency_s * v_planet[2]};
}

}  // namespace aerofit::estimation

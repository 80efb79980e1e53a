// The initial state of a shot from its own data, so that no user types one: the
// position and velocity from a quadratic fit of X_P(t), Y_P(t), Z_P(t) over the
// first stations (at least 1/200 of the record apart), the attitude and Euler-angle rates likewise,
// and the body rates from the Euler-angle rates (inverse of eqs 19-21). A channel not measured in
// the first stations is taken as 0; without phi, the roll rate p is the
// shot's given spin (a twist or p0, ShotMeasurements::spin), else 0 (no spin).
#pragma once

#include "aerofit/dynamics/state.hpp"
#include "aerofit/estimation/range/measurements.hpp"

namespace aerofit::estimation {

/// \param[in] shot      the measured stations (at least 3)
/// \param[in] stations  how many first stations to fit (>= 3)
/// \return the 13-state at the time of the first station.
dynamics::QuaternionState<double> InitialStateFromData(const ShotMeasurements& shot, int stations);

}  // namespace aerofit::estimation

// One simulated flight in double: the runtime choice of attitude form (quaternion
// or Euler), formulation (exact explicit, implicit residual, pseudo-explicit) and
// integrator (Dormand-Prince, RK4, CVODES BDF/Adams, IDAS).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "aerofit/dynamics/simulation_result.hpp"
#include "aerofit/dynamics/simulation_settings.hpp"
#include "aerofit/dynamics/state.hpp"
#include "aerofit/dynamics/trajectory.hpp"
#include "aerofit/dynamics/vehicle_model.hpp"

namespace aerofit::dynamics {

/// Simulates from (t0, x0) with the given output plan and settings.
/// A singular Euler form (theta = +-90 deg) ends with status kRhsFailed and a
/// termination text that says so; it never returns garbage.
SimulationResult Simulate(const VehicleModel<double>& model, double t0_s,
                          const QuaternionState<double>& x0, const OutputPlan& plan,
                          const SimulationSettings& settings);

/// The state of a failed integration and its likely cause, for the termination text:
/// " at the last accepted state (t = 1.2 s: h = 3 km, V = 250 m/s, Mach 0.8,
/// alpha_T = 170 deg, rho = 0.9 kg/m^3); likely cause: ...". The causes looked for, in
/// order: a non-finite state, a density out of range (non-finite, negative, denser
/// than 1000 kg/m^3, or beyond the atmosphere's defined altitudes), a non-finite
/// coefficient (named), alpha_T near 180 deg where the body-axis forces of the
/// database's curves jump. x is the 13-state quaternion form at time t_s.
std::string DescribeFailedState(const VehicleModel<double>& model, double t_s,
                                const QuaternionState<double>& x);

}  // namespace aerofit::dynamics

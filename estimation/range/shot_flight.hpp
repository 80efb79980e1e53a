// A range shot's flight, the heavy template of the range fit: DOP853 through the
// 6-DOF right-hand side, in double (the residuals) and in the fit's Jets (the
// Jacobian), in the body axes or in the non-rolling frame. Instantiated once, in
// shot_flight_body_axes.cpp and shot_flight_non_rolling.cpp (the Pinocchio/Drake
// pattern of explicit instantiation for a list of scalars): every other translation
// unit sees only these declarations, so the integrator is not rebuilt in each file
// of the range fit, and the two frames compile on two cores at once.
#pragma once

#include <ceres/jet.h>

#include "dynamics/equations_of_motion.hpp"
#include "dynamics/propagate.hpp"

namespace aerofit::estimation {

/// Jet width of the dynamic autodiff: one pass for up to 24 parameters per shot
/// (13 state + 11 aero).
inline constexpr int kResidualStride = 24;
using ShotJet = ceres::Jet<double, kResidualStride>;

template <typename T>
struct ModelRhs {
  const dynamics::VehicleModel<T>* model;
  bool operator()(double t_s, const dynamics::QuaternionState<T>& x,
                  dynamics::QuaternionState<T>* xdot) const {
    return dynamics::EvaluateRhsAt<T, dynamics::kQuaternionStateSize>(*model, t_s, x, xdot);
  }
};

/// The flight from x0 (body axes, at t0_s) by DOP853 in the body axes.
template <typename T>
dynamics::Trajectory<T, dynamics::kQuaternionStateSize> FlyShotInBodyAxes(
    const dynamics::VehicleModel<T>& model, const dynamics::RungeKuttaSettings& settings,
    double t0_s, const dynamics::QuaternionState<T>& x0, const dynamics::OutputPlan& plan);

/// The same flight in the non-rolling frame (dynamics/non_rolling.hpp: the same
/// equations, fewer steps for a spinning body of revolution); its samples are
/// body-axis states.
template <typename T>
dynamics::Trajectory<T, dynamics::kQuaternionStateSize> FlyShotNonRolling(
    const dynamics::VehicleModel<T>& model, const dynamics::RungeKuttaSettings& settings,
    double t0_s, const dynamics::QuaternionState<T>& x0, const dynamics::OutputPlan& plan);

/// A shot's flight in the frame the fit chose for it (ShotMeasurements::non_rolling).
template <typename T>
dynamics::Trajectory<T, dynamics::kQuaternionStateSize> FlyShot(
    const dynamics::VehicleModel<T>& model, const dynamics::RungeKuttaSettings& settings,
    double t0_s, const dynamics::QuaternionState<T>& x0, const dynamics::OutputPlan& plan,
    bool non_rolling) {
  return non_rolling ? FlyShotNonRolling<T>(model, settings, t0_s, x0, plan)
                     : FlyShotInBodyAxes<T>(model, settings, t0_s, x0, plan);
}

#define AEROFIT_SHOT_FLIGHT(PREFIX, NAME, T)                                         \
  PREFIX template dynamics::Trajectory<T, dynamics::kQuaternionStateSize> NAME<T>(   \
      const dynamics::VehicleModel<T>&, const dynamics::RungeKuttaSettings&, double, \
      const dynamics::QuaternionState<T>&, const dynamics::OutputPlan&);
AEROFIT_SHOT_FLIGHT(extern, FlyShotInBodyAxes, double)
AEROFIT_SHOT_FLIGHT(extern, FlyShotInBodyAxes, ShotJet)
AEROFIT_SHOT_FLIGHT(extern, FlyShotNonRolling, double)
AEROFIT_SHOT_FLIGHT(extern, FlyShotNonRolling, ShotJet)

}  // namespace aerofit::estimation

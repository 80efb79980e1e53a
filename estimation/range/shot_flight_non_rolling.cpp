// FlyShotNonRolling for the range fit's scalars (estimation/range/shot_flight.hpp).
#include "dynamics/dop853.hpp"
#include "dynamics/non_rolling.hpp"
#include "estimation/range/shot_flight.hpp"

namespace aerofit::estimation {

template <typename T>
dynamics::Trajectory<T, dynamics::kQuaternionStateSize> FlyShotNonRolling(
    const dynamics::VehicleModel<T>& model, const dynamics::RungeKuttaSettings& settings,
    double t0_s, const dynamics::QuaternionState<T>& x0, const dynamics::OutputPlan& plan) {
  return dynamics::PropagateNonRolling<dynamics::Dop853, T>(ModelRhs<T>{&model}, settings, t0_s, x0,
                                                            plan);
}

AEROFIT_SHOT_FLIGHT(, FlyShotNonRolling, double)
AEROFIT_SHOT_FLIGHT(, FlyShotNonRolling, ShotJet)

}  // namespace aerofit::estimation

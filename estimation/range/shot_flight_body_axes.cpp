// FlyShotInBodyAxes for the range fit's scalars (estimation/range/shot_flight.hpp).
#include "dynamics/dop853.hpp"
#include "dynamics/propagate.hpp"
#include "estimation/range/shot_flight.hpp"

namespace aerofit::estimation {

template <typename T>
dynamics::Trajectory<T, dynamics::kQuaternionStateSize> FlyShotInBodyAxes(
    const dynamics::VehicleModel<T>& model, const dynamics::RungeKuttaSettings& settings,
    double t0_s, const dynamics::QuaternionState<T>& x0, const dynamics::OutputPlan& plan) {
  ModelRhs<T> rhs{&model};
  dynamics::Dop853<T, dynamics::kQuaternionStateSize, ModelRhs<T>> stepper(rhs, settings);
  return dynamics::Propagate<T, dynamics::kQuaternionStateSize>(stepper, t0_s, x0, plan);
}

AEROFIT_SHOT_FLIGHT(, FlyShotInBodyAxes, double)
AEROFIT_SHOT_FLIGHT(, FlyShotInBodyAxes, ShotJet)

}  // namespace aerofit::estimation

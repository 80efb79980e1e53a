// How a flight is simulated: attitude form, formulation and integrator, with their
// tolerances. A light header (no integrator, no equations of motion), so that the
// case readers and the jobs' option types need not include aerofit/dynamics/simulate.hpp.
#pragma once

#include <limits>
#include <string>

#include "aerofit/dynamics/state.hpp"

namespace aerofit::dynamics {

/// The three forms of the lecture's "Numerical Integration" section.
enum class Formulation {
  kExact,           // explicit, Case 2: u', v', w', then alpha_dot, beta_dot, then moments
  kImplicit,        // F(x', x) = 0 solved by IDAS (ode15i-like)
  kPseudoExplicit,  // alpha_dot, beta_dot by backward differences over the last step
};

/// kDormandPrince: adaptive 5(4) pair; kDop853: adaptive 8(5,3); kVerner98: Verner's
/// 9(8), the fastest at tight tolerance over many cycles; kRk4: fixed step; CVODES
/// BDF/Adams; IDAS.
enum class IntegratorKind {
  kDormandPrince,
  kRk4,
  kCvodesBdf,
  kCvodesAdams,
  kIdas,
  kDop853,
  kVerner98
};

struct SimulationSettings {
  AttitudeForm attitude = AttitudeForm::kQuaternion;
  Formulation formulation = Formulation::kExact;
  IntegratorKind integrator = IntegratorKind::kDop853;
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-12;
  double fixed_step_s = 1e-5;  // RK4 and pseudo-explicit
  double max_step_s = std::numeric_limits<double>::infinity();
  long max_steps = 10'000'000;

  /// Checks the combination: implicit needs IDAS; pseudo-explicit needs RK4.
  bool IsValid(std::string* error) const;
};

const char* ToString(Formulation f);
const char* ToString(IntegratorKind k);

}  // namespace aerofit::dynamics

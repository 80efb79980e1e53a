// The simulation settings' check and the names of formulations and integrators, apart
// from Simulate (simulate.cpp) so that the readers (aerofit::data) can link them without
// the integrators: the fuzzing build (fuzz/) compiles this file and not simulate.cpp.
#include <cmath>
#include <string>

#include "aerofit/dynamics/simulate.hpp"

namespace aerofit::dynamics {

bool SimulationSettings::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (attitude != AttitudeForm::kQuaternion && attitude != AttitudeForm::kEuler)
    return fail("unknown attitude form");
  switch (integrator) {
    case IntegratorKind::kDormandPrince:
    case IntegratorKind::kDop853:
    case IntegratorKind::kVerner98:
    case IntegratorKind::kRk4:
    case IntegratorKind::kCvodesBdf:
    case IntegratorKind::kCvodesAdams:
    case IntegratorKind::kIdas:
      break;
    default:
      return fail("unknown integrator");
  }
  switch (formulation) {
    case Formulation::kExact:
      break;  // every integrator
    case Formulation::kImplicit:
      if (integrator != IntegratorKind::kIdas)
        return fail(std::string("the implicit formulation F(x', x) = 0 needs an implicit-ODE "
                                "solver: integrator idas, not ") +
                    ToString(integrator));
      break;
    case Formulation::kPseudoExplicit:
      if (integrator != IntegratorKind::kRk4)
        return fail(std::string("the pseudo-explicit formulation holds its finite-difference "
                                "alpha_dot, beta_dot over fixed steps: integrator rk4, not ") +
                    ToString(integrator));
      break;
    default:
      return fail("unknown formulation");
  }
  if (integrator == IntegratorKind::kRk4) {
    if (!(fixed_step_s > 0.0) || !std::isfinite(fixed_step_s))
      return fail("fixed_step_s must be positive and finite for rk4");
  } else {
    if (!(relative_tolerance > 0.0) || !std::isfinite(relative_tolerance))
      return fail("relative_tolerance must be positive and finite");
    if (!(absolute_tolerance >= 0.0) || !std::isfinite(absolute_tolerance))
      return fail("absolute_tolerance must be non-negative and finite");
  }
  if (!(max_step_s > 0.0)) return fail("max_step_s must be positive (infinity: no limit)");
  if (max_steps <= 0) return fail("max_steps must be positive");
  return true;
}

const char* ToString(Formulation f) {
  switch (f) {
    case Formulation::kExact:
      return "exact";
    case Formulation::kImplicit:
      return "implicit";
    case Formulation::kPseudoExplicit:
      return "pseudo_explicit";
  }
  return "?";
}

const char* ToString(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::kDormandPrince:
      return "dopri5";
    case IntegratorKind::kDop853:
      return "dop853";
    case IntegratorKind::kVerner98:
      return "vern9";
    case IntegratorKind::kRk4:
      return "rk4";
    case IntegratorKind::kCvodesBdf:
      return "cvodes_bdf";
    case IntegratorKind::kCvodesAdams:
      return "cvodes_adams";
    case IntegratorKind::kIdas:
      return "idas";
  }
  return "?";
}

}  // namespace aerofit::dynamics

// Settings and outcome of the Runge-Kutta integrators (runge_kutta.hpp, dop853.hpp,
// verner98.hpp).
#pragma once

#include <limits>

namespace aerofit::dynamics {

struct RungeKuttaSettings {
  double relative_tolerance = 1e-9;
  double absolute_tolerance = 1e-12;
  double initial_step_s = 0.0;  // 0: chosen from the first derivative
  double max_step_s = std::numeric_limits<double>::infinity();
  double min_step_s = 1e-14;
  long max_steps = 10'000'000;
  double fixed_step_s = 1e-4;  // RK4 only
};

/// The frame a body's rotational state is integrated in (dynamics/non_rolling.hpp).
enum class IntegrationFrame {
  /// The non-rolling frame for a body of revolution (its inertia and aerodynamics
  /// independent of the roll angle, estimation::RollInvariant) that rolls more than
  /// kNonRollingRevolutions over its flight at its starting spin; else the body axes.
  kAuto,
  kBody,        // the body axes, always
  kNonRolling,  // the non-rolling frame, always (exact for any body)
};

/// kAuto's threshold: below it the body axes' steps are set by the yaw, not the roll.
inline constexpr double kNonRollingRevolutions = 20.0;

/// Status of an integration.
enum class IntegrationStatus { kOk, kRhsFailed, kStepTooSmall, kTooManySteps, kNonFinite };

inline const char* ToString(IntegrationStatus s) {
  switch (s) {
    case IntegrationStatus::kOk:
      return "ok";
    case IntegrationStatus::kRhsFailed:
      return "right-hand side refused to evaluate";
    case IntegrationStatus::kStepTooSmall:
      return "step size fell below the minimum";
    case IntegrationStatus::kTooManySteps:
      return "too many steps";
    case IntegrationStatus::kNonFinite:
      return "state became non-finite";
  }
  return "?";
}

}  // namespace aerofit::dynamics

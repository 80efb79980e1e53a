// One simulated flight's samples and how it ended (dynamics::Simulate's result). A
// light header for the writers.
#pragma once

#include <string>
#include <vector>

#include "aerofit/dynamics/state.hpp"
#include "aerofit/dynamics/trajectory.hpp"

namespace aerofit::dynamics {

struct SimulationResult {
  /// Samples, always as 13-state quaternion-form states (Euler-form runs converted
  /// with eqs 23, 32-36), in time order.
  std::vector<TrajectorySample<double, kQuaternionStateSize>> samples;
  IntegrationStatus status = IntegrationStatus::kOk;
  std::string termination;  // "end time", "ground", "last station", or why it failed
  double t_final_s = 0.0;
  long rhs_evaluations = 0;
  long steps = 0;
  bool ok() const { return status == IntegrationStatus::kOk; }
};

}  // namespace aerofit::dynamics

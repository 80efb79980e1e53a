// What an integration is asked for and what it returns: the output plan, the
// samples and the trajectory (dynamics/propagate.hpp drives a stepper through them).
// A light header: readers, writers and settings use these types without the
// integrators or the equations of motion.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "aerofit/dynamics/rk_settings.hpp"

namespace aerofit::dynamics {

struct OutputPlan {
  double t_end_s = 1.0;                  // terminal
  std::vector<double> times_s;           // samples, increasing
  std::vector<double> stations_x_m;      // a sample each time X_P reaches one, increasing
  bool stop_at_ground = true;            // terminal when h = -Z_P reaches 0 descending
  bool stop_after_last_station = false;  // terminal at the last station
  bool renormalise_quaternion = true;    // eqs (37)-(39) after every step
  /// Samples to reserve room for at the start (0: none), when the caller knows every
  /// one will be reached: a fit's shot in Jets (2.8 kB a sample) would otherwise hold
  /// its samples twice over each time the vector regrows.
  std::size_t reserve_samples = 0;
};

enum class SampleKind { kTime, kStation, kGround, kEnd, kStart };

template <typename T, int N>
struct TrajectorySample {
  T t_s;
  Eigen::Matrix<T, N, 1> x;
  SampleKind kind;
  int index;  // which requested time or station
};

template <typename T, int N>
struct Trajectory {
  std::vector<TrajectorySample<T, N>> samples;
  IntegrationStatus status = IntegrationStatus::kOk;
  double t_final_s = 0.0;
  std::string termination;  // "end time", "ground", "last station", or the failure
};

}  // namespace aerofit::dynamics

// Drives any stepper (Runge-Kutta, CVODES, IDAS) from t0 to the end of a flight:
// samples at requested times, and events located on the stepper's dense output —
// a range station (X_P reaches a value), the ground (h = -Z_P falls to 0), the end
// time.
//
// Stepper concept: Start(t0, x0), Step(t_limit) -> IntegrationStatus, t(), y(),
// Interpolate(t) within the last step, last_step_start(), Derivative(t, x, &xdot),
// Project(x).
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "aerofit/dynamics/rotation.hpp"
#include "aerofit/dynamics/state.hpp"
#include "aerofit/dynamics/trajectory.hpp"
#include "dynamics/runge_kutta.hpp"

namespace aerofit::dynamics {

namespace detail {

/// Value part of component i of the stepper's interpolant at t.
template <typename Stepper>
double ComponentAt(const Stepper& st, double t, int i) {
  return ScalarPart(st.Interpolate(t)[i]);
}

/// Root of the value part of x_i(t) - target within [ta, tb] (Illinois method).
template <typename Stepper>
double LocateCrossing(const Stepper& st, double ta, double tb, int i, double target) {
  double fa = ComponentAt(st, ta, i) - target, fb = ComponentAt(st, tb, i) - target;
  int side = 0;
  for (int it = 0; it < 100 && (tb - ta) > 1e-15 * std::max(1.0, std::abs(tb)); ++it) {
    const double tc = (fa * tb - fb * ta) / (fa - fb);
    const double fc = ComponentAt(st, tc, i) - target;
    if (fc == 0.0) return tc;
    if ((fc > 0) == (fb > 0)) {
      tb = tc;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      ta = tc;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  return std::abs(fa) < std::abs(fb) ? ta : tb;
}

/// Sample at the event x_i = target near t_root: one Newton step carried out in T,
/// t = t_root - (x_i - target) / x_i', so the event time carries the right
/// derivative (implicit function theorem) when T is a Jet.
template <typename T, int N, typename Stepper>
TrajectorySample<T, N> EventSample(Stepper& st, double t_root, int i, double target,
                                   SampleKind kind, int index) {
  using Vec = Eigen::Matrix<T, N, 1>;
  const Vec x_root = st.Interpolate(t_root);
  Vec f;
  if (!st.Derivative(t_root, x_root, &f)) return {T(t_root), x_root, kind, index};
  const T dt = -(x_root[i] - T(target)) / f[i];
  return {T(t_root) + dt, Vec(x_root + f * dt), kind, index};
}

template <typename T, int N>
void Renormalise(Eigen::Matrix<T, N, 1>* x) {
  if constexpr (kHasQuaternion<N>) {
    x->template segment<4>(kAttitudeIndex) =
        RenormalisedQuaternion<T>(x->template segment<4>(kAttitudeIndex));  // eqs (38)-(39)
  }
}

}  // namespace detail

template <typename T, int N, typename Stepper>
Trajectory<T, N> Propagate(Stepper& st, double t0, const Eigen::Matrix<T, N, 1>& x0,
                           const OutputPlan& plan) {
  using Vec = Eigen::Matrix<T, N, 1>;
  Trajectory<T, N> traj;
  traj.samples.reserve(plan.reserve_samples);
  std::size_t next_time = 0, next_station = 0;
  while (next_time < plan.times_s.size() && plan.times_s[next_time] < t0) ++next_time;
  traj.status = st.Start(t0, x0);
  if (traj.status != IntegrationStatus::kOk) {
    traj.termination = ToString(traj.status);
    return traj;
  }
  // Stations already behind the start are skipped; a time equal to t0 is sampled.
  while (next_station < plan.stations_x_m.size() &&
         plan.stations_x_m[next_station] < ScalarPart(x0[0]))
    ++next_station;
  while (next_time < plan.times_s.size() && plan.times_s[next_time] == t0) {
    traj.samples.push_back({T(t0), x0, SampleKind::kTime, static_cast<int>(next_time)});
    ++next_time;
  }
  for (;;) {
    const double ta = st.t();
    const Vec ya = st.y();
    traj.status = st.Step(plan.t_end_s);
    if (traj.status != IntegrationStatus::kOk) {
      traj.termination = ToString(traj.status);
      traj.t_final_s = st.t();
      return traj;
    }
    const double tb = st.t();
    // Events inside (ta, tb], earliest first. Terminal: ground, last station.
    double t_terminal = tb;
    SampleKind terminal_kind = SampleKind::kEnd;
    std::vector<TrajectorySample<T, N>> events;
    while (next_station < plan.stations_x_m.size()) {
      const double target = plan.stations_x_m[next_station];
      if (!(ScalarPart(st.y()[0]) >= target)) break;
      const double t_root =
          ScalarPart(ya[0]) >= target ? ta : detail::LocateCrossing(st, ta, tb, 0, target);
      events.push_back(detail::EventSample<T, N>(st, t_root, 0, target, SampleKind::kStation,
                                                 static_cast<int>(next_station)));
      ++next_station;
      if (plan.stop_after_last_station && next_station == plan.stations_x_m.size() &&
          t_root < t_terminal) {
        t_terminal = t_root;
        terminal_kind = SampleKind::kStation;
      }
    }
    if (plan.stop_at_ground && ScalarPart(ya[2]) < 0.0 && ScalarPart(st.y()[2]) >= 0.0) {
      const double t_root = detail::LocateCrossing(st, ta, tb, 2, 0.0);
      if (t_root <= t_terminal) {
        t_terminal = t_root;
        terminal_kind = SampleKind::kGround;
        events.push_back(detail::EventSample<T, N>(st, t_root, 2, 0.0, SampleKind::kGround, 0));
      }
    }
    // Time samples before the terminal point, merged with events in time order.
    std::vector<TrajectorySample<T, N>> step_samples;
    while (next_time < plan.times_s.size() && plan.times_s[next_time] <= t_terminal) {
      const double t = plan.times_s[next_time];
      step_samples.push_back(
          {T(t), st.Interpolate(t), SampleKind::kTime, static_cast<int>(next_time)});
      ++next_time;
    }
    for (auto& e : events)
      if (ScalarPart(e.t_s) <= t_terminal + 1e-12) step_samples.push_back(e);
    std::stable_sort(step_samples.begin(), step_samples.end(), [](const auto& a, const auto& b) {
      return ScalarPart(a.t_s) < ScalarPart(b.t_s);
    });
    for (auto& s : step_samples) {
      if (plan.renormalise_quaternion) detail::Renormalise<T, N>(&s.x);
      traj.samples.push_back(s);
    }
    if (terminal_kind != SampleKind::kEnd || tb >= plan.t_end_s) {
      traj.t_final_s = t_terminal;
      if (terminal_kind == SampleKind::kEnd) {
        traj.termination = "end time";
        traj.samples.push_back({T(tb), st.y(), SampleKind::kEnd, 0});
        if (plan.renormalise_quaternion) detail::Renormalise<T, N>(&traj.samples.back().x);
      } else {
        traj.termination = terminal_kind == SampleKind::kGround ? "ground" : "last station";
      }
      return traj;
    }
    if (plan.renormalise_quaternion && kHasQuaternion<N>) {
      Vec y = st.y();
      detail::Renormalise<T, N>(&y);
      st.Project(y);
    }
  }
}

}  // namespace aerofit::dynamics

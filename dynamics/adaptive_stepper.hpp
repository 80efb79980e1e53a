// The bookkeeping shared by the adaptive embedded Runge-Kutta pairs (Dormand-Prince
// 5(4), DOP853, Verner 9(8)): time, state and step size, the counters, Hairer's
// starting step, the trial step clipped to the limit, acceptance and rejection. Each
// pair adds its tableau, error estimate, controller and dense output. Step-size
// decisions use value parts only (ScalarPart), so under a Jet the derivative is that
// of one fixed discrete map.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "aerofit/dynamics/rk_settings.hpp"
#include "aerofit/dynamics/scalar.hpp"

namespace aerofit::dynamics {

template <typename T, int N, typename Rhs>
class AdaptiveStepper {
 public:
  using Vec = Eigen::Matrix<T, N, 1>;

  /// Replaces the state without re-evaluating f (the change must be tiny, as a
  /// quaternion renormalisation is).
  void Project(const Vec& x) { y_ = x; }
  double t() const { return t_; }
  const Vec& y() const { return y_; }
  long evaluations() const { return evaluations_; }
  long accepted() const { return accepted_; }
  long rejected() const { return rejected_; }
  bool Derivative(double t, const Vec& x, Vec* xdot) { return Eval(t, x, xdot); }

 protected:
  AdaptiveStepper(Rhs rhs, const RungeKuttaSettings& s) : rhs_(rhs), s_(s) {}

  bool Eval(double t, const Vec& y, Vec* k) {
    ++evaluations_;
    return rhs_(t, y, k);
  }

  /// Starts at (t0, x0): f0 = f(t0, x0), and the first step (the settings' initial
  /// step, or Hairer's for a method of the given order).
  IntegrationStatus Begin(double t0, const Vec& x0, Vec* f0, int order) {
    t_ = t0;
    y_ = x0;
    if (!Eval(t_, y_, f0)) return IntegrationStatus::kRhsFailed;
    // A non-finite derivative here (a NaN coefficient) gave a NaN starting step that
    // no later test caught: the stepper ran to max_steps with t = NaN.
    for (int i = 0; i < N; ++i)
      if (!std::isfinite(ScalarPart((*f0)[i]))) return IntegrationStatus::kNonFinite;
    h_ = s_.initial_step_s > 0 ? s_.initial_step_s : InitialStep(*f0, order);
    return IntegrationStatus::kOk;
  }

  /// Hairer's starting step (Solving ODEs I, II.4) for a method of the given order,
  /// from (t_, y_) with f0 = f(t_, y_): h0 from |y| / |f|, one explicit Euler trial
  /// for the second derivative, then h1 = (0.01 / max(|f|, |f'|))^(1/order).
  double InitialStep(const Vec& f0, int order) {
    auto scale = [&](int i) {
      return s_.absolute_tolerance + s_.relative_tolerance * std::abs(ScalarPart(y_[i]));
    };
    double d0 = 0, d1 = 0;
    for (int i = 0; i < N; ++i) {
      d0 += std::pow(ScalarPart(y_[i]) / scale(i), 2);
      d1 += std::pow(ScalarPart(f0[i]) / scale(i), 2);
    }
    d0 = std::sqrt(d0 / N);
    d1 = std::sqrt(d1 / N);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = std::min(h0, s_.max_step_s);
    Vec f1;
    if (!Eval(t_ + h0, Vec(y_ + h0 * f0), &f1)) return h0 * 1e-3;
    double d2 = 0;
    for (int i = 0; i < N; ++i)
      d2 += std::pow((ScalarPart(f1[i]) - ScalarPart(f0[i])) / scale(i), 2);
    d2 = std::sqrt(d2 / N) / h0;
    const double h1 = (std::max(d1, d2) <= 1e-15) ? std::max(1e-6, h0 * 1e-3)
                                                  : std::pow(0.01 / std::max(d1, d2), 1.0 / order);
    return std::min({100 * h0, h1, s_.max_step_s});
  }

  /// The next trial step h, clipped to end at t_limit (then *last is true).
  IntegrationStatus TrialStep(double t_limit, double* h, bool* last) {
    if (steps_++ >= s_.max_steps) return IntegrationStatus::kTooManySteps;
    *h = std::min(h_, s_.max_step_s);
    *last = false;
    if (t_ + *h >= t_limit) {
      *h = t_limit - t_;
      *last = true;
    }
    // A clipped final step may legitimately be tiny; only a controller-chosen step
    // below the minimum means trouble.
    if ((*h < s_.min_step_s && !*last) || !(*h > 0.0)) return IntegrationStatus::kStepTooSmall;
    return IntegrationStatus::kOk;
  }

  /// After a non-finite error estimate: retry with a quarter of the step; false when
  /// that falls below the minimum step.
  bool RetryAfterNonFinite(double h) {
    h_ = 0.25 * h;
    return h_ >= s_.min_step_s;
  }

  /// Accepts the step of size h to y_new; the next step is `grown`, except that a
  /// final step clipped short does not shrink it.
  void Accept(double h, bool last, double t_limit, const Vec& y_new, double grown) {
    t_ = last ? t_limit : t_ + h;
    y_ = y_new;
    if (!last || grown > h_) h_ = grown;
    ++accepted_;
  }

  void Reject(double h_next) {
    h_ = h_next;
    ++rejected_;
  }

  Rhs rhs_;
  RungeKuttaSettings s_;
  double t_ = 0, h_ = 0;
  Vec y_;
  long evaluations_ = 0, accepted_ = 0, rejected_ = 0, steps_ = 0;
};

}  // namespace aerofit::dynamics

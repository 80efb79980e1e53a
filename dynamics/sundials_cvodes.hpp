// SUNDIALS CVODES as a stepper for dynamics::Propagate (double only): variable-order
// BDF (stiff; Newton with a dense direct solver and CVODES's difference-quotient
// Jacobian) or Adams-Moulton (non-stiff; fixed-point iteration, see the .cpp).
//
// One Step() is one internal CVODES step (CV_ONE_STEP) with the stop time set to
// the caller's limit, so it never passes it; Interpolate() evaluates CVODES's
// Nordsieck polynomial (CVodeGetDky) within the last step. SUNDIALS stays out of
// this header (pimpl).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "dynamics/runge_kutta.hpp"

namespace aerofit::dynamics {

enum class CvodesMethod { kBdf, kAdams };

struct CvodesSettings {
  CvodesMethod method = CvodesMethod::kBdf;
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-12;
  long max_steps = 10'000'000;                                  // accepted steps in all
  double max_step_s = std::numeric_limits<double>::infinity();  // inf: no limit
  // As RungeKuttaSettings::min_step_s. Without it a solution that runs into the
  // edge of the rhs's domain (refusals) creeps towards it in ever smaller steps,
  // below round-off of t, until max_steps.
  double min_step_s = 1e-14;
};

/// N = 13 (quaternion form) or 12 (Euler form); explicit instantiations only.
template <int N>
class CvodesStepper {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  /// dx/dt = f(t, x). Returning false is a recoverable failure: CVODES retries with
  /// a smaller step, and reports kRhsFailed only if it gives up.
  using Rhs = std::function<bool(double, const Vec&, Vec*)>;

  CvodesStepper(Rhs rhs, const CvodesSettings& settings);
  ~CvodesStepper();
  CvodesStepper(CvodesStepper&&) noexcept;
  CvodesStepper& operator=(CvodesStepper&&) noexcept;
  CvodesStepper(const CvodesStepper&) = delete;
  CvodesStepper& operator=(const CvodesStepper&) = delete;

  IntegrationStatus Start(double t0, const Vec& x0);
  /// One internal step, ending at or before t_limit.
  IntegrationStatus Step(double t_limit);
  double t() const;
  const Vec& y() const;
  /// State at t in [last_step_start(), t()] (clamped into it).
  Vec Interpolate(double t) const;
  double last_step_start() const;
  bool Derivative(double t, const Vec& x, Vec* xdot);
  /// A no-op: see the .cpp for why the state is not replaced.
  void Project(const Vec& x);
  long evaluations() const;
  long accepted() const;
  long rejected() const;
  /// The SUNDIALS message behind the last failure ("" if none).
  const std::string& last_error() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

extern template class CvodesStepper<12>;
extern template class CvodesStepper<13>;

}  // namespace aerofit::dynamics

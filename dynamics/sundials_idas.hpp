// SUNDIALS IDAS as a stepper for dynamics::Propagate (double only): variable-order
// BDF for the implicit form F(t, x, x') = 0 (the lecture's "implicit ODEs", MATLAB's
// ode15i), Newton with a dense direct solver and IDAS's difference-quotient
// Jacobian dF/dx + c dF/dx'.
//
// One Step() is one internal IDAS step (IDA_ONE_STEP) with the stop time set to the
// caller's limit; Interpolate() evaluates IDAS's interpolating polynomial
// (IDAGetDky) within the last step. SUNDIALS stays out of this header (pimpl).
//
// Initial conditions: IDAS needs a consistent x'(t0). The lecture ("Initial
// Conditions") notes it follows from the ODEs and x(t0); here the caller supplies a
// function that computes x' from x (the explicit right-hand side), used at Start()
// and by Derivative() (for the event Newton step in Propagate), so no IDACalcIC.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "dynamics/runge_kutta.hpp"

namespace aerofit::dynamics {

struct IdasSettings {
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
class IdasStepper {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  /// F(t, x, x') into *residual. Returning false is a recoverable failure.
  using Residual = std::function<bool(double, const Vec&, const Vec&, Vec*)>;
  /// x' consistent with F(t, x, x') = 0 (for the Case 2 model: the explicit rhs).
  using Slope = std::function<bool(double, const Vec&, Vec*)>;

  IdasStepper(Residual residual, Slope slope, const IdasSettings& settings);
  ~IdasStepper();
  IdasStepper(IdasStepper&&) noexcept;
  IdasStepper& operator=(IdasStepper&&) noexcept;
  IdasStepper(const IdasStepper&) = delete;
  IdasStepper& operator=(const IdasStepper&) = delete;

  IntegrationStatus Start(double t0, const Vec& x0);
  /// One internal step, ending at or before t_limit.
  IntegrationStatus Step(double t_limit);
  double t() const;
  const Vec& y() const;
  /// State at t in [last_step_start(), t()] (clamped into it).
  Vec Interpolate(double t) const;
  double last_step_start() const;
  /// x' from the slope function.
  bool Derivative(double t, const Vec& x, Vec* xdot);
  /// A no-op, as for CVODES: IDAReInit would restart IDAS at order 1 every step.
  void Project(const Vec& x);
  long evaluations() const;  // residual plus slope calls
  long accepted() const;
  long rejected() const;
  /// The SUNDIALS message behind the last failure ("" if none).
  const std::string& last_error() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

extern template class IdasStepper<12>;
extern template class IdasStepper<13>;

}  // namespace aerofit::dynamics

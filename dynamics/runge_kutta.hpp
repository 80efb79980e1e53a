// Explicit Runge-Kutta integrators templated on the scalar, for use under autodiff:
// fixed-step classical RK4 and the adaptive Dormand-Prince 5(4) pair with
// Shampine's free 4th-order dense output (Hairer, Norsett & Wanner, "Solving ODEs I",
// sec. II.5-6).
//
// Why our own and not Boost.Odeint: step-size control and event location here use
// only the value part of a ceres::Jet (ScalarPart), so the derivative that comes out
// is the exact derivative of one fixed discrete map; odeint's controllers would
// differentiate the error norm and the step size too, and its steppers allocate per
// step for dynamic vectors. The state here is a fixed-size Eigen vector, no heap use
// in the step.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "aerofit/dynamics/rk_settings.hpp"
#include "aerofit/dynamics/scalar.hpp"
#include "dynamics/adaptive_stepper.hpp"

namespace aerofit::dynamics {

/// One accepted step with its continuous extension over [t0, t0 + h].
template <typename T, int N>
struct DenseStep {
  using Vec = Eigen::Matrix<T, N, 1>;
  double t0_s = 0.0;
  double h_s = 0.0;
  // Hairer's contd5 form: y(t0 + s h) = r1 + s (r2 + (1-s)(r3 + s (r4 + (1-s) r5))).
  Vec r1, r2, r3, r4, r5;
  bool fifth_coefficient = true;  // false for the cubic Hermite of RK4

  double t1_s() const { return t0_s + h_s; }

  template <typename S>
  Vec At(const S& t) const {
    const S s = (t - S(t0_s)) / S(h_s);
    const S one_minus = S(1) - s;
    Vec inner = r4;
    if (fifth_coefficient) inner += r5 * one_minus;
    return r1 + (r2 + (r3 + inner * s) * one_minus) * s;
  }
};

/// Dormand-Prince 5(4) tableau (DOPRI5).
namespace dopri5 {
inline constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
inline constexpr double a21 = 1.0 / 5;
inline constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
inline constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
inline constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                        a54 = -212.0 / 729;
inline constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                        a64 = 49.0 / 176, a65 = -5103.0 / 18656;
inline constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192,
                        a75 = -2187.0 / 6784, a76 = 11.0 / 84;
// Error weights: 5th-order minus embedded 4th-order solution.
inline constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                        e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
// Shampine's dense output.
inline constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                        d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                        d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
}  // namespace dopri5

/// Adaptive Dormand-Prince 5(4). Rhs: bool(double t, const Vec& x, Vec* xdot).
template <typename T, int N, typename Rhs>
class DormandPrince : public AdaptiveStepper<T, N, Rhs> {
  using Base = AdaptiveStepper<T, N, Rhs>;
  using Base::Eval;
  using Base::h_, Base::s_, Base::t_, Base::y_;

 public:
  using Vec = Eigen::Matrix<T, N, 1>;

  DormandPrince(Rhs rhs, const RungeKuttaSettings& s) : Base(rhs, s) {}

  /// Starts at (t0, x0).
  IntegrationStatus Start(double t0, const Vec& x0) { return this->Begin(t0, x0, &k1_, 5); }

  /// Takes one accepted step, not beyond t_limit; its dense output is kept until the
  /// next step (Interpolate).
  IntegrationStatus Step(double t_limit) {
    using namespace dopri5;
    DenseStep<T, N>* dense = &dense_;
    for (;;) {
      double h = 0.0;
      bool last = false;
      if (const auto status = this->TrialStep(t_limit, &h, &last); status != IntegrationStatus::kOk)
        return status;
      const double th = h;  // a double step: double x Jet is cheap
      Vec y;
      y = y_ + th * (a21 * k1_);
      if (!Eval(t_ + c2 * h, y, &k2_)) return IntegrationStatus::kRhsFailed;
      y = y_ + th * (a31 * k1_ + a32 * k2_);
      if (!Eval(t_ + c3 * h, y, &k3_)) return IntegrationStatus::kRhsFailed;
      y = y_ + th * (a41 * k1_ + a42 * k2_ + a43 * k3_);
      if (!Eval(t_ + c4 * h, y, &k4_)) return IntegrationStatus::kRhsFailed;
      y = y_ + th * (a51 * k1_ + a52 * k2_ + a53 * k3_ + a54 * k4_);
      if (!Eval(t_ + c5 * h, y, &k5_)) return IntegrationStatus::kRhsFailed;
      y = y_ + th * (a61 * k1_ + a62 * k2_ + a63 * k3_ + a64 * k4_ + a65 * k5_);
      if (!Eval(t_ + h, y, &k6_)) return IntegrationStatus::kRhsFailed;
      Vec y_new = y_ + th * (a71 * k1_ + a73 * k3_ + a74 * k4_ + a75 * k5_ + a76 * k6_);
      if (!Eval(t_ + h, y_new, &k7_)) return IntegrationStatus::kRhsFailed;

      // Error norm on value parts only (see the file comment).
      double err2 = 0.0;
      for (int i = 0; i < N; ++i) {
        const double e = h * ScalarPart(T(e1 * k1_[i] + e3 * k3_[i] + e4 * k4_[i] + e5 * k5_[i] +
                                          e6 * k6_[i] + e7 * k7_[i]));
        const double sc = s_.absolute_tolerance +
                          s_.relative_tolerance *
                              std::max(std::abs(ScalarPart(y_[i])), std::abs(ScalarPart(y_new[i])));
        err2 += (e / sc) * (e / sc);
      }
      const double err = std::sqrt(err2 / N);
      if (!std::isfinite(err)) {
        if (!this->RetryAfterNonFinite(h)) return IntegrationStatus::kNonFinite;
        continue;
      }
      if (err <= 1.0) {
        if (dense) {
          dense->t0_s = t_;
          dense->h_s = h;
          dense->fifth_coefficient = true;
          dense->r1 = y_;
          dense->r2 = y_new - y_;
          dense->r3 = th * k1_ - dense->r2;
          dense->r4 = dense->r2 - th * k7_ - dense->r3;
          dense->r5 = th * (d1 * k1_ + d3 * k3_ + d4 * k4_ + d5 * k5_ + d6 * k6_ + d7 * k7_);
        }
        k1_ = k7_;  // first same as last
        const double fac = err > 0 ? 0.9 * std::pow(err, -0.2) : 5.0;
        this->Accept(h, last, t_limit, y_new, h * std::min(5.0, std::max(0.2, fac)));
        return IntegrationStatus::kOk;
      }
      this->Reject(h * std::max(0.2, 0.9 * std::pow(err, -0.2)));
    }
  }

  /// Replaces the current state (after a projection such as quaternion
  /// renormalisation), keeping the step size.
  IntegrationStatus Reset(const Vec& x) {
    y_ = x;
    if (!Eval(t_, y_, &k1_)) return IntegrationStatus::kRhsFailed;
    return IntegrationStatus::kOk;
  }
  const Vec& yprime() const { return k1_; }
  /// State at t within the last accepted step.
  template <typename S>
  Vec Interpolate(const S& t) const {
    return dense_.At(t);
  }
  double last_step_start() const { return dense_.t0_s; }

 private:
  DenseStep<T, N> dense_;
  Vec k1_, k2_, k3_, k4_, k5_, k6_, k7_;
};

/// Fixed-step classical RK4; dense output by cubic Hermite interpolation.
template <typename T, int N, typename Rhs>
class ClassicalRk4 {
 public:
  using Vec = Eigen::Matrix<T, N, 1>;

  ClassicalRk4(Rhs rhs, const RungeKuttaSettings& s) : rhs_(rhs), s_(s) {}

  IntegrationStatus Start(double t0, const Vec& x0) {
    t_ = t0;
    y_ = x0;
    ++evaluations_;
    return rhs_(t_, y_, &f_) ? IntegrationStatus::kOk : IntegrationStatus::kRhsFailed;
  }

  IntegrationStatus Step(double t_limit) {
    DenseStep<T, N>* dense = &dense_;
    if (steps_++ >= s_.max_steps) return IntegrationStatus::kTooManySteps;
    double h = s_.fixed_step_s;
    bool last = false;
    if (t_ + h >= t_limit - 1e-12 * std::abs(t_limit)) {
      h = t_limit - t_;
      last = true;
    }
    if (h <= 0) return IntegrationStatus::kStepTooSmall;
    const double th = h;  // a double step: double x Jet is cheap
    Vec k2, k3, k4, y_new, f_new;
    evaluations_ += 4;
    if (!rhs_(t_ + 0.5 * h, Vec(y_ + (0.5 * th) * f_), &k2)) return IntegrationStatus::kRhsFailed;
    if (!rhs_(t_ + 0.5 * h, Vec(y_ + (0.5 * th) * k2), &k3)) return IntegrationStatus::kRhsFailed;
    if (!rhs_(t_ + h, Vec(y_ + th * k3), &k4)) return IntegrationStatus::kRhsFailed;
    y_new = y_ + (th / 6.0) * (f_ + 2.0 * k2 + 2.0 * k3 + k4);
    if (!rhs_(t_ + h, y_new, &f_new)) return IntegrationStatus::kRhsFailed;
    for (int i = 0; i < N; ++i)
      if (!std::isfinite(ScalarPart(y_new[i]))) return IntegrationStatus::kNonFinite;
    if (dense) {
      // Cubic Hermite in the same nested form (r5 unused).
      dense->t0_s = t_;
      dense->h_s = h;
      dense->fifth_coefficient = false;
      dense->r1 = y_;
      dense->r2 = y_new - y_;
      dense->r3 = th * f_ - dense->r2;
      dense->r4 = dense->r2 - th * f_new - dense->r3;
      dense->r5.setZero();
    }
    t_ = last ? t_limit : t_ + h;
    y_ = y_new;
    f_ = f_new;
    ++accepted_;
    return IntegrationStatus::kOk;
  }

  IntegrationStatus Reset(const Vec& x) {
    y_ = x;
    ++evaluations_;
    return rhs_(t_, y_, &f_) ? IntegrationStatus::kOk : IntegrationStatus::kRhsFailed;
  }
  void Project(const Vec& x) { y_ = x; }

  double t() const { return t_; }
  const Vec& y() const { return y_; }
  const Vec& yprime() const { return f_; }
  long evaluations() const { return evaluations_; }
  long accepted() const { return accepted_; }
  long rejected() const { return 0; }
  template <typename S>
  Vec Interpolate(const S& t) const {
    return dense_.At(t);
  }
  double last_step_start() const { return dense_.t0_s; }
  bool Derivative(double t, const Vec& x, Vec* xdot) {
    ++evaluations_;
    return rhs_(t, x, xdot);
  }

 private:
  Rhs rhs_;
  RungeKuttaSettings s_;
  DenseStep<T, N> dense_;
  double t_ = 0;
  Vec y_, f_;
  long evaluations_ = 0, accepted_ = 0, steps_ = 0;
};

}  // namespace aerofit::dynamics

// Verner's "most efficient" 9(8) pair (dynamics/verner98_tableau.hpp) templated on
// the scalar, with its 8th-order interpolant (four extra stages, computed only for a
// step that is interpolated).
//
// Why it is here: on the capsule shot (26 pitch cycles to 1e-8 relative accuracy) it
// needs about a fifth fewer right-hand-side evaluations than DOP853, and its
// interpolant costs 4 evaluations per interpolated step against DOP853's 3
// (docs/performance.md). Same stepper concept as Dop853 and DormandPrince, so
// Propagate, event location and the fit drive it unchanged; as there, step-size
// control uses value parts only.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

#include "dynamics/adaptive_stepper.hpp"
#include "dynamics/rk_stages.hpp"
#include "dynamics/runge_kutta.hpp"
#include "dynamics/verner98_tableau.hpp"

namespace aerofit::dynamics {

/// Continuous extension of one step: y(t0 + theta h) = y0 + sum_k theta^(k+1) q[k],
/// q[k] = h sum_i kP[i][k] k_i.
template <typename T, int N>
struct Verner98DenseStep {
  using Vec = Eigen::Matrix<T, N, 1>;
  double t0_s = 0.0, h_s = 0.0;
  Vec y0;
  Vec q[8];
  template <typename S>
  Vec At(const S& t) const {
    const S theta = (t - S(t0_s)) / S(h_s);
    Vec acc = q[7] * theta;
    for (int k = 6; k >= 0; --k) acc = (q[k] + acc) * theta;
    return y0 + acc;
  }
};

/// Adaptive Verner 9(8). Rhs: bool(double t, const Vec& x, Vec* xdot).
template <typename T, int N, typename Rhs>
class Verner98 : public AdaptiveStepper<T, N, Rhs> {
  using Base = AdaptiveStepper<T, N, Rhs>;
  using Base::Eval;
  using Base::h_, Base::s_, Base::t_, Base::y_;

 public:
  using Vec = Eigen::Matrix<T, N, 1>;

  Verner98(Rhs rhs, const RungeKuttaSettings& s) : Base(rhs, s) {}

  IntegrationStatus Start(double t0, const Vec& x0) { return this->Begin(t0, x0, &k()[0], 9); }

  IntegrationStatus Step(double t_limit) {
    for (;;) {
      double h = 0.0;
      bool last = false;
      if (const auto status = this->TrialStep(t_limit, &h, &last); status != IntegrationStatus::kOk)
        return status;
      if (!Stages(h)) return IntegrationStatus::kRhsFailed;
      Vec y_new;
      StageSum<verner98::kA, 16>(k(), y_, h, &y_new);  // row 16 of a: the 9th-order weights
      const double err = ErrorNorm(h, y_new);
      if (!std::isfinite(err)) {
        if (!this->RetryAfterNonFinite(h)) return IntegrationStatus::kNonFinite;
        continue;
      }
      if (err <= 1.0) {
        // Stage 17, f(t + h, y_new), is both the next step's first stage and a stage
        // of this step's interpolant: the stages of this step stay in their buffer
        // for Interpolate and the next step writes the other one.
        if (!Eval(t_ + h, y_new, &k()[16])) return IntegrationStatus::kRhsFailed;
        buffer_ ^= 1;
        k()[0] = dense_stages()[16];
        dense_.t0_s = t_;
        dense_.h_s = h;
        dense_.y0 = y_;
        dense_ready_ = false;
        // err^(-1/9) by two cube roots; factor limits as in DOP853, safety factor 0.8
        // (see kSafety).
        const double fac = err > 0 ? kSafety / std::cbrt(std::cbrt(err)) : 6.0;
        this->Accept(h, last, t_limit, y_new, h * std::min(6.0, std::max(0.333, fac)));
        return IntegrationStatus::kOk;
      }
      this->Reject(h * std::max(0.2, kSafety / std::cbrt(std::cbrt(err))));
    }
  }

  /// State at t within the last accepted step (the four extra stages are computed on
  /// first use; if they fail, a linear blend of the step's ends is used instead and
  /// dense_failed() says so).
  template <typename S>
  Vec Interpolate(const S& t) const {
    if (!dense_ready_) const_cast<Verner98*>(this)->FinishDense();
    return dense_.At(t);
  }
  double last_step_start() const { return dense_.t0_s; }
  bool dense_failed() const { return dense_failed_; }

 private:
  // The step-size controller's safety factor: 0.8, not Hairer's 0.9. On the capsule
  // shot 0.9 had 28 of 339 steps rejected (15 evaluations lost each); at 0.8 one is,
  // and 1e-8 accuracy takes 5198 evaluations where it took 5601 (docs/performance.md).
  static constexpr double kSafety = 0.8;

  Vec* k() { return stages_[buffer_]; }
  // The last accepted step's stages: the other buffer.
  Vec* dense_stages() { return stages_[buffer_ ^ 1]; }

  // Stages 2-16 of a step of size h from (t_, y_), stage 1 = f(t_, y_) given.
  bool Stages(double h) {
    return [&]<int... S>(std::integer_sequence<int, S...>) {
      Vec ys;
      Vec* kk = k();
      return ((StageSum<verner98::kA, S + 1>(kk, y_, h, &ys),
               Eval(t_ + verner98::kC[S + 1] * h, ys, &kk[S + 1])) &&
              ...);
    }
    (std::make_integer_sequence<int, 15>{});
  }

  // RMS of the embedded 8th-order solution's difference, h sum_j e_j k_j, scaled by
  // atol + rtol max(|y|, |y_new|) (Hairer's norm).
  double ErrorNorm(double h, const Vec& y_new) {
    const Vec* kk = k();
    double sum = 0.0;
    for (int i = 0; i < N; ++i) {
      double e = 0.0;
      [&]<int... J>(std::integer_sequence<int, J...>) {
        ((verner98::kE[J] != 0.0 ? (void)(e += verner98::kE[J] * ScalarPart(kk[J][i])) : (void)0),
         ...);
      }
      (std::make_integer_sequence<int, 16>{});
      const double sc =
          s_.absolute_tolerance + s_.relative_tolerance * std::max(std::abs(ScalarPart(y_[i])),
                                                                   std::abs(ScalarPart(y_new[i])));
      sum += (h * e / sc) * (h * e / sc);
    }
    return std::sqrt(sum / N);
  }

  void FinishDense() {
    dense_ready_ = true;
    if (!DenseOutput()) {
      dense_failed_ = true;
      dense_.q[0] = y_ - dense_.y0;  // y_: the end of the interpolated step
      for (int r = 1; r < 8; ++r) dense_.q[r].setZero();
    }
  }

  // Stages 18-21 from the saved stages of the step, then the eight coefficient
  // vectors of the interpolant.
  bool DenseOutput() {
    const double h = dense_.h_s, t0 = dense_.t0_s;
    Vec* kk = dense_stages();
    Vec ys;
    bool ok = [&]<int... S>(std::integer_sequence<int, S...>) {
      return ((StageSum<verner98::kA, S + 17>(kk, dense_.y0, h, &ys),
               Eval(t0 + verner98::kC[S + 17] * h, ys, &kk[S + 17])) &&
              ...);
    }
    (std::make_integer_sequence<int, 4>{});
    if (!ok) return false;
    for (int r = 0; r < 8; ++r) {
      Vec acc = Vec::Zero();
      for (int j = 0; j < 21; ++j)
        if (verner98::kP[j][r] != 0.0) acc += verner98::kP[j][r] * kk[j];
      dense_.q[r] = h * acc;
    }
    return true;
  }

  Verner98DenseStep<T, N> dense_;
  // Two sets of the 21 stages: the step being taken, and the last accepted one (kept
  // for its interpolant).
  Vec stages_[2][21];
  int buffer_ = 0;
  bool dense_ready_ = true, dense_failed_ = false;
};

}  // namespace aerofit::dynamics

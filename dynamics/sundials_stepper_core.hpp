// What the CVODES and IDAS steppers share (sundials_cvodes.cpp, sundials_idas.cpp):
// the bookkeeping of the integration, the guard of their C callbacks, the error
// handler, the first part of a failure's classification, a step's prologue and
// epilogue, the interpolation within the last step and the count of rejected steps.
// Each wrapper keeps what is its solver's: the solver memory and its set-up, the
// flags a failure maps from, the calls that take a step. Private to those two files,
// as sundials_raii.hpp.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdlib>
#include <optional>
#include <string>
#include <type_traits>

#include "aerofit/dynamics/rk_settings.hpp"
#include "dynamics/sundials_raii.hpp"

namespace aerofit::dynamics::sundials {

static_assert(std::is_same_v<sunrealtype, double>, "SUNDIALS must be built in double precision");

/// The state of an integration over N states, the base of a wrapper's Impl.
template <int N>
struct StepperCore {
  using Vec = Eigen::Matrix<double, N, 1>;

  double t = 0.0, t_start = 0.0;
  Vec y = Vec::Zero();
  long evaluations = 0, accepted = 0;
  bool refused = false;     // the rhs (residual) refused during the step being taken
  bool non_finite = false;  // it returned a non-finite value during it
  std::string error;

  /// A C callback's evaluation: `evaluate(Vec*)` into `out`. A refusal or a non-finite
  /// value is recoverable (1: the solver retries with a smaller step), recorded for
  /// the failure's classification; an exception is unrecoverable (-1), `thrown` its
  /// message.
  template <typename Evaluate>
  int Guarded(const char* thrown, N_Vector out, Evaluate&& evaluate) {
    ++evaluations;
    Vec value;
    bool ok = false;
    try {
      ok = evaluate(&value);
    } catch (...) {  // never let an exception unwind through C
      error = thrown;
      return -1;
    }
    if (!ok) {
      refused = true;
      return 1;
    }
    if (!value.allFinite()) {
      non_finite = true;
      return 1;
    }
    Eigen::Map<Vec>(N_VGetArrayPointer(out)) = value;
    return 0;
  }

  // Keeps the message instead of printing it; warnings (code > 0) are dropped.
  // Registered with the StepperCore as its data.
  static void ErrorHandler(int code, const char*, const char* function, char* msg, void* data) {
    if (code < 0) static_cast<StepperCore*>(data)->error = std::string(function) + ": " + msg;
  }

  /// The first part of a failure: "SOLVER FLAG_NAME (message)" into `error` (`name`
  /// from SUNDIALS' *GetReturnFlagName, freed here), and the status where the rhs's
  /// own refusal or non-finite value explains it; empty where the flag must.
  std::optional<IntegrationStatus> RecordFailure(const char* solver, char* name) {
    error = std::string(solver) + " " + name + (error.empty() ? "" : " (" + error + ")");
    std::free(name);  // allocated by SUNDIALS with malloc
    if (refused) return IntegrationStatus::kRhsFailed;
    if (non_finite) return IntegrationStatus::kNonFinite;
    return std::nullopt;
  }

  /// Start's bookkeeping: at (t0, x0), no step taken, no failure.
  void Restart(double t0, const Vec& x0) {
    t = t_start = t0;
    y = x0;
    error.clear();
    refused = non_finite = false;
  }

  /// Step's prologue: kOk where a step towards t_limit may be taken.
  IntegrationStatus BeginStep(double t_limit, long max_steps) {
    if (!(t < t_limit)) return IntegrationStatus::kStepTooSmall;
    if (accepted >= max_steps) return IntegrationStatus::kTooManySteps;
    refused = non_finite = false;
    return IntegrationStatus::kOk;
  }

  /// Step's epilogue: the step accepted, ending at t_ret (never past t_limit) with
  /// the state in `y_nv`.
  IntegrationStatus EndStep(sunrealtype t_ret, double t_limit, N_Vector y_nv) {
    t_start = t;
    t = std::min<double>(t_ret, t_limit);
    y = Eigen::Map<const Vec>(N_VGetArrayPointer(y_nv));
    ++accepted;
    return IntegrationStatus::kOk;
  }

  /// The state at t_at within the last step (clamped into it) from the solver's
  /// interpolating polynomial, by `get_dky` (CVodeGetDky, IDAGetDky) into `dky`; y
  /// where no step has been taken or the solver refuses.
  using GetDky = int (*)(void*, sunrealtype, int, N_Vector);
  Vec Interpolate(double t_at, void* mem, N_Vector dky, GetDky get_dky) const {
    if (!mem || !(t > t_start)) return y;  // no step yet
    const double tc = std::clamp(t_at, t_start, t);
    if (get_dky(mem, tc, 0, dky) != 0) return y;  // CV_SUCCESS, IDA_SUCCESS
    return Eigen::Map<const Vec>(N_VGetArrayPointer(dky));
  }
};

/// The rejected steps: error-test failures plus nonlinear-solver convergence failures,
/// from the solver's two counters (0 before the solver exists).
using GetCount = int (*)(void*, long*);
inline long Rejected(void* mem, GetCount get_error_test_fails, GetCount get_convergence_fails) {
  if (!mem) return 0;
  long error_fails = 0, convergence_fails = 0;
  get_error_test_fails(mem, &error_fails);
  get_convergence_fails(mem, &convergence_fails);
  return error_fails + convergence_fails;
}

}  // namespace aerofit::dynamics::sundials

// IdasStepper: IDAS (SUNDIALS 6) behind the stepper concept of propagate.hpp.
//
// Newton with a dense direct solver and IDAS's difference-quotient iteration
// matrix: N <= 13, so a dense LU is cheap and nothing hand-written can disagree
// with the residual. Project() is a no-op for the reason given in
// sundials_cvodes.cpp (a reinit would restart IDAS at order 1 after every step).
// A residual that refuses (returns false) gets return value 1, IDAS's
// "recoverable": it retries with a smaller step; only if IDAS gives up is that
// reported, as kRhsFailed.
#include "dynamics/sundials_idas.hpp"

#include <idas/idas.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <type_traits>

#include "dynamics/sundials_raii.hpp"

namespace aerofit::dynamics {
namespace {

static_assert(std::is_same_v<sunrealtype, double>, "SUNDIALS must be built in double precision");

struct IdaMemDeleter {
  void operator()(void* mem) const { IDAFree(&mem); }
};
using IdaMem = std::unique_ptr<void, IdaMemDeleter>;

}  // namespace

template <int N>
struct IdasStepper<N>::Impl {
  Residual residual;
  Slope slope;
  IdasSettings settings;
  // Members are destroyed in reverse order: solver memory first, context last.
  sundials::Context ctx;
  sundials::Vector y_nv, yp_nv, dky_nv;
  sundials::Matrix a;
  sundials::LinearSolver ls;
  IdaMem mem;

  double t = 0.0, t_start = 0.0;
  Vec y = Vec::Zero();
  long evaluations = 0, accepted = 0;
  bool refused = false;     // the residual refused during the step being taken
  bool non_finite = false;  // it returned a non-finite residual during it
  std::string error;

  static int ResidualCallback(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr, void* data) {
    auto* self = static_cast<Impl*>(data);
    ++self->evaluations;
    const Vec x = Eigen::Map<const Vec>(N_VGetArrayPointer(yy));
    const Vec xdot = Eigen::Map<const Vec>(N_VGetArrayPointer(yp));
    Vec r;
    bool ok = false;
    try {
      ok = self->residual(t, x, xdot, &r);
    } catch (...) {  // never let an exception unwind through C
      self->error = "the residual threw an exception";
      return -1;
    }
    if (!ok) {
      self->refused = true;
      return 1;
    }
    if (!r.allFinite()) {
      self->non_finite = true;
      return 1;
    }
    Eigen::Map<Vec>(N_VGetArrayPointer(rr)) = r;
    return 0;
  }

  // Keeps the message instead of printing it; warnings (code > 0) are dropped.
  static void ErrorHandler(int code, const char*, const char* function, char* msg, void* data) {
    if (code < 0) static_cast<Impl*>(data)->error = std::string(function) + ": " + msg;
  }

  IntegrationStatus Fail(int flag) {
    char* name = IDAGetReturnFlagName(flag);
    error = std::string("IDAS ") + name + (error.empty() ? "" : " (" + error + ")");
    std::free(name);  // allocated by SUNDIALS with malloc
    if (refused) return IntegrationStatus::kRhsFailed;
    if (non_finite) return IntegrationStatus::kNonFinite;
    switch (flag) {
      case IDA_TOO_MUCH_WORK:
        return IntegrationStatus::kTooManySteps;
      case IDA_RES_FAIL:
      case IDA_REP_RES_ERR:
      case IDA_FIRST_RES_FAIL:
        return IntegrationStatus::kRhsFailed;
      default:
        return IntegrationStatus::kStepTooSmall;  // error/convergence test at hmin
    }
  }

  IntegrationStatus Create(double t0, const Vec& xdot0) {
    ctx = sundials::MakeContext();
    if (!ctx) return Fail(IDA_CONTEXT_ERR);
    y_nv.reset(N_VNew_Serial(N, ctx.get()));
    yp_nv.reset(N_VNew_Serial(N, ctx.get()));
    dky_nv.reset(N_VNew_Serial(N, ctx.get()));
    Eigen::Map<Vec>(N_VGetArrayPointer(y_nv.get())) = y;
    Eigen::Map<Vec>(N_VGetArrayPointer(yp_nv.get())) = xdot0;
    mem.reset(IDACreate(ctx.get()));
    if (!mem) return Fail(IDA_MEM_FAIL);
    void* m = mem.get();
    IDASetErrHandlerFn(m, &ErrorHandler, this);
    int flag = IDAInit(m, &ResidualCallback, t0, y_nv.get(), yp_nv.get());
    if (flag == IDA_SUCCESS) flag = IDASetUserData(m, this);
    if (flag == IDA_SUCCESS)
      flag = IDASStolerances(m, settings.relative_tolerance, settings.absolute_tolerance);
    if (flag == IDA_SUCCESS && std::isfinite(settings.max_step_s))
      flag = IDASetMaxStep(m, settings.max_step_s);
    if (flag == IDA_SUCCESS && settings.min_step_s > 0)
      flag = IDASetMinStep(m, settings.min_step_s);
    if (flag == IDA_SUCCESS) {
      a.reset(SUNDenseMatrix(N, N, ctx.get()));
      ls.reset(SUNLinSol_Dense(y_nv.get(), a.get(), ctx.get()));
      flag = IDASetLinearSolver(m, ls.get(), a.get());
    }
    return flag == IDA_SUCCESS ? IntegrationStatus::kOk : Fail(flag);
  }
};

template <int N>
IdasStepper<N>::IdasStepper(Residual residual, Slope slope, const IdasSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  impl_->residual = std::move(residual);
  impl_->slope = std::move(slope);
  impl_->settings = settings;
}
template <int N>
IdasStepper<N>::~IdasStepper() = default;
template <int N>
IdasStepper<N>::IdasStepper(IdasStepper&&) noexcept = default;
template <int N>
IdasStepper<N>& IdasStepper<N>::operator=(IdasStepper&&) noexcept = default;

template <int N>
IntegrationStatus IdasStepper<N>::Start(double t0, const Vec& x0) {
  Impl& s = *impl_;
  s.t = s.t_start = t0;
  s.y = x0;
  s.error.clear();
  s.refused = s.non_finite = false;
  Vec xdot0;
  if (!Derivative(t0, x0, &xdot0)) return IntegrationStatus::kRhsFailed;
  if (!s.mem) return s.Create(t0, xdot0);
  Eigen::Map<Vec>(N_VGetArrayPointer(s.y_nv.get())) = x0;
  Eigen::Map<Vec>(N_VGetArrayPointer(s.yp_nv.get())) = xdot0;
  const int flag = IDAReInit(s.mem.get(), t0, s.y_nv.get(), s.yp_nv.get());
  return flag == IDA_SUCCESS ? IntegrationStatus::kOk : s.Fail(flag);
}

template <int N>
IntegrationStatus IdasStepper<N>::Step(double t_limit) {
  Impl& s = *impl_;
  if (!(s.t < t_limit)) return IntegrationStatus::kStepTooSmall;
  if (s.accepted >= s.settings.max_steps) return IntegrationStatus::kTooManySteps;
  s.refused = s.non_finite = false;
  // Set before every step: the limit may change, and SUNDIALS releases the stop
  // time once reached in some 6.x versions.
  int flag = IDASetStopTime(s.mem.get(), t_limit);
  sunrealtype t_ret = s.t;
  if (flag == IDA_SUCCESS)
    flag = IDASolve(s.mem.get(), t_limit, &t_ret, s.y_nv.get(), s.yp_nv.get(), IDA_ONE_STEP);
  if (flag < 0) return s.Fail(flag);
  s.t_start = s.t;
  s.t = std::min<double>(t_ret, t_limit);
  s.y = Eigen::Map<const Vec>(N_VGetArrayPointer(s.y_nv.get()));
  ++s.accepted;
  return IntegrationStatus::kOk;
}

template <int N>
double IdasStepper<N>::t() const {
  return impl_->t;
}
template <int N>
const typename IdasStepper<N>::Vec& IdasStepper<N>::y() const {
  return impl_->y;
}
template <int N>
double IdasStepper<N>::last_step_start() const {
  return impl_->t_start;
}

template <int N>
typename IdasStepper<N>::Vec IdasStepper<N>::Interpolate(double t) const {
  Impl& s = *impl_;
  if (!s.mem || !(s.t > s.t_start)) return s.y;  // no step yet
  const double tc = std::clamp(t, s.t_start, s.t);
  if (IDAGetDky(s.mem.get(), tc, 0, s.dky_nv.get()) != IDA_SUCCESS) return s.y;
  return Eigen::Map<const Vec>(N_VGetArrayPointer(s.dky_nv.get()));
}

template <int N>
bool IdasStepper<N>::Derivative(double t, const Vec& x, Vec* xdot) {
  ++impl_->evaluations;
  return impl_->slope(t, x, xdot);
}

template <int N>
void IdasStepper<N>::Project(const Vec&) {}  // deliberately a no-op, see the file comment

template <int N>
long IdasStepper<N>::evaluations() const {
  return impl_->evaluations;
}
template <int N>
long IdasStepper<N>::accepted() const {
  return impl_->accepted;
}
template <int N>
long IdasStepper<N>::rejected() const {
  if (!impl_->mem) return 0;
  long error_fails = 0, convergence_fails = 0;
  IDAGetNumErrTestFails(impl_->mem.get(), &error_fails);
  IDAGetNumNonlinSolvConvFails(impl_->mem.get(), &convergence_fails);
  return error_fails + convergence_fails;
}
template <int N>
const std::string& IdasStepper<N>::last_error() const {
  return impl_->error;
}

template class IdasStepper<12>;
template class IdasStepper<13>;

}  // namespace aerofit::dynamics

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

#include <cmath>

#include "dynamics/sundials_stepper_core.hpp"

namespace aerofit::dynamics {
namespace {

struct IdaMemDeleter {
  void operator()(void* mem) const { IDAFree(&mem); }
};
using IdaMem = std::unique_ptr<void, IdaMemDeleter>;

}  // namespace

// IDAS's objects and set-up; the bookkeeping, the callback's guard and the
// failure's first part are StepperCore's (sundials_stepper_core.hpp).
template <int N>
struct IdasStepper<N>::Impl : sundials::StepperCore<N> {
  using Core = sundials::StepperCore<N>;
  Residual residual;
  Slope slope;
  IdasSettings settings;
  // Members are destroyed in reverse order: solver memory first, context last.
  sundials::Context ctx;
  sundials::Vector y_nv, yp_nv, dky_nv;
  sundials::Matrix a;
  sundials::LinearSolver ls;
  IdaMem mem;

  static int ResidualCallback(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr, void* data) {
    auto* self = static_cast<Impl*>(data);
    const Vec x = Eigen::Map<const Vec>(N_VGetArrayPointer(yy));
    const Vec xdot = Eigen::Map<const Vec>(N_VGetArrayPointer(yp));
    return self->Guarded("the residual threw an exception", rr,
                         [&](Vec* r) { return self->residual(t, x, xdot, r); });
  }

  IntegrationStatus Fail(int flag) {
    if (const auto status = this->RecordFailure("IDAS", IDAGetReturnFlagName(flag))) return *status;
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
    Eigen::Map<Vec>(N_VGetArrayPointer(y_nv.get())) = this->y;
    Eigen::Map<Vec>(N_VGetArrayPointer(yp_nv.get())) = xdot0;
    mem.reset(IDACreate(ctx.get()));
    if (!mem) return Fail(IDA_MEM_FAIL);
    void* m = mem.get();
    IDASetErrHandlerFn(m, &Core::ErrorHandler, static_cast<Core*>(this));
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
  s.Restart(t0, x0);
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
  if (const IntegrationStatus status = s.BeginStep(t_limit, s.settings.max_steps);
      status != IntegrationStatus::kOk)
    return status;
  // Set before every step: the limit may change, and SUNDIALS releases the stop
  // time once reached in some 6.x versions.
  int flag = IDASetStopTime(s.mem.get(), t_limit);
  sunrealtype t_ret = s.t;
  if (flag == IDA_SUCCESS)
    flag = IDASolve(s.mem.get(), t_limit, &t_ret, s.y_nv.get(), s.yp_nv.get(), IDA_ONE_STEP);
  if (flag < 0) return s.Fail(flag);
  return s.EndStep(t_ret, t_limit, s.y_nv.get());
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
  const Impl& s = *impl_;
  return s.Interpolate(t, s.mem.get(), s.dky_nv.get(), &IDAGetDky);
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
  return sundials::Rejected(impl_->mem.get(), &IDAGetNumErrTestFails,
                            &IDAGetNumNonlinSolvConvFails);
}
template <int N>
const std::string& IdasStepper<N>::last_error() const {
  return impl_->error;
}

template class IdasStepper<12>;
template class IdasStepper<13>;

}  // namespace aerofit::dynamics

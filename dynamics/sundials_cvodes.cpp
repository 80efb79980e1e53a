// CvodesStepper: CVODES (SUNDIALS 6) behind the stepper concept of propagate.hpp.
//
// Choices, and why:
//  - BDF uses Newton iteration with a dense direct linear solver and CVODES's own
//    difference-quotient Jacobian: N <= 13, so a dense LU is trivially cheap and no
//    hand-written Jacobian can fall out of step with the model.
//  - Adams uses fixed-point (functional) iteration, no Jacobian. Adams is the
//    non-stiff choice; on the non-stiff flights it is meant for (the fastest mode is
//    the pitch oscillation, |lambda| h << 1 at accuracy-limited steps) fixed-point
//    iteration converges in one or two sweeps and saves the N extra right-hand-side
//    calls of every difference-quotient Jacobian. A stiff problem belongs to BDF.
//  - Project() is a no-op. CVodeReInit would discard the Nordsieck history and
//    restart at order 1 with a tiny step, and Propagate projects after every step:
//    CVODES would never leave order 1. Eqs (24)-(27) conserve the quaternion norm
//    exactly, so its drift is of the order of the local error tolerance, and
//    Propagate renormalises (eqs 37-39) every sample it hands out anyway.
//  - A right-hand side that refuses (returns false) gets return value 1, CVODES's
//    "recoverable": it retries with a smaller step. Only when CVODES gives up is
//    that reported, as kRhsFailed.
#include "dynamics/sundials_cvodes.hpp"

#include <cvodes/cvodes.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>

#include "dynamics/sundials_stepper_core.hpp"

namespace aerofit::dynamics {
namespace {

struct CvodeMemDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
using CvodeMem = std::unique_ptr<void, CvodeMemDeleter>;

}  // namespace

// CVODES's objects and set-up; the bookkeeping, the callback's guard and the
// failure's first part are StepperCore's (sundials_stepper_core.hpp).
template <int N>
struct CvodesStepper<N>::Impl : sundials::StepperCore<N> {
  using Core = sundials::StepperCore<N>;
  Rhs rhs;
  CvodesSettings settings;
  // Members are destroyed in reverse order: solver memory first, context last.
  sundials::Context ctx;
  sundials::Vector y_nv, dky_nv;
  sundials::Matrix a;
  sundials::LinearSolver ls;
  sundials::NonlinearSolver nls;
  CvodeMem mem;

  static int RhsCallback(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    const Vec x = Eigen::Map<const Vec>(N_VGetArrayPointer(y));
    return self->Guarded("the right-hand side threw an exception", ydot,
                         [&](Vec* xdot) { return self->rhs(t, x, xdot); });
  }

  IntegrationStatus Fail(int flag) {
    if (const auto status = this->RecordFailure("CVODES", CVodeGetReturnFlagName(flag)))
      return *status;
    switch (flag) {
      case CV_TOO_MUCH_WORK:
        return IntegrationStatus::kTooManySteps;
      case CV_RHSFUNC_FAIL:
      case CV_FIRST_RHSFUNC_ERR:
      case CV_REPTD_RHSFUNC_ERR:
      case CV_UNREC_RHSFUNC_ERR:
        return IntegrationStatus::kRhsFailed;
      default:
        return IntegrationStatus::kStepTooSmall;  // error/convergence test at hmin
    }
  }

  IntegrationStatus Create(double t0) {
    ctx = sundials::MakeContext();
    if (!ctx) return Fail(CV_CONTEXT_ERR);
    y_nv.reset(N_VNew_Serial(N, ctx.get()));
    dky_nv.reset(N_VNew_Serial(N, ctx.get()));
    Eigen::Map<Vec>(N_VGetArrayPointer(y_nv.get())) = this->y;
    const bool bdf = settings.method == CvodesMethod::kBdf;
    mem.reset(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx.get()));
    if (!mem) return Fail(CV_MEM_FAIL);
    void* m = mem.get();
    CVodeSetErrHandlerFn(m, &Core::ErrorHandler, static_cast<Core*>(this));
    int flag = CVodeInit(m, &RhsCallback, t0, y_nv.get());
    if (flag == CV_SUCCESS) flag = CVodeSetUserData(m, this);
    if (flag == CV_SUCCESS)
      flag = CVodeSStolerances(m, settings.relative_tolerance, settings.absolute_tolerance);
    if (flag == CV_SUCCESS && std::isfinite(settings.max_step_s))
      flag = CVodeSetMaxStep(m, settings.max_step_s);
    if (flag == CV_SUCCESS && settings.min_step_s > 0)
      flag = CVodeSetMinStep(m, settings.min_step_s);
    if (flag == CV_SUCCESS && bdf) {
      a.reset(SUNDenseMatrix(N, N, ctx.get()));
      ls.reset(SUNLinSol_Dense(y_nv.get(), a.get(), ctx.get()));
      flag = CVodeSetLinearSolver(m, ls.get(), a.get());
    } else if (flag == CV_SUCCESS) {
      nls.reset(SUNNonlinSol_FixedPoint(y_nv.get(), 0, ctx.get()));
      flag = CVodeSetNonlinearSolver(m, nls.get());
    }
    return flag == CV_SUCCESS ? IntegrationStatus::kOk : Fail(flag);
  }
};

template <int N>
CvodesStepper<N>::CvodesStepper(Rhs rhs, const CvodesSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  impl_->rhs = std::move(rhs);
  impl_->settings = settings;
}
template <int N>
CvodesStepper<N>::~CvodesStepper() = default;
template <int N>
CvodesStepper<N>::CvodesStepper(CvodesStepper&&) noexcept = default;
template <int N>
CvodesStepper<N>& CvodesStepper<N>::operator=(CvodesStepper&&) noexcept = default;

template <int N>
IntegrationStatus CvodesStepper<N>::Start(double t0, const Vec& x0) {
  Impl& s = *impl_;
  s.Restart(t0, x0);
  // Check the first evaluation here: CVODES would call a refusal at t0 unrecoverable
  // anyway, and this keeps the message the same as the Runge-Kutta steppers'.
  Vec xdot;
  if (!Derivative(t0, x0, &xdot)) return IntegrationStatus::kRhsFailed;
  if (!s.mem) return s.Create(t0);
  Eigen::Map<Vec>(N_VGetArrayPointer(s.y_nv.get())) = x0;
  const int flag = CVodeReInit(s.mem.get(), t0, s.y_nv.get());
  return flag == CV_SUCCESS ? IntegrationStatus::kOk : s.Fail(flag);
}

template <int N>
IntegrationStatus CvodesStepper<N>::Step(double t_limit) {
  Impl& s = *impl_;
  if (const IntegrationStatus status = s.BeginStep(t_limit, s.settings.max_steps);
      status != IntegrationStatus::kOk)
    return status;
  // Set before every step: the limit may change, and SUNDIALS releases the stop
  // time once reached in some 6.x versions.
  int flag = CVodeSetStopTime(s.mem.get(), t_limit);
  sunrealtype t_ret = s.t;
  if (flag == CV_SUCCESS) flag = CVode(s.mem.get(), t_limit, s.y_nv.get(), &t_ret, CV_ONE_STEP);
  if (flag < 0) return s.Fail(flag);
  return s.EndStep(t_ret, t_limit, s.y_nv.get());
}

template <int N>
double CvodesStepper<N>::t() const {
  return impl_->t;
}
template <int N>
const typename CvodesStepper<N>::Vec& CvodesStepper<N>::y() const {
  return impl_->y;
}
template <int N>
double CvodesStepper<N>::last_step_start() const {
  return impl_->t_start;
}

template <int N>
typename CvodesStepper<N>::Vec CvodesStepper<N>::Interpolate(double t) const {
  const Impl& s = *impl_;
  return s.Interpolate(t, s.mem.get(), s.dky_nv.get(), &CVodeGetDky);
}

template <int N>
bool CvodesStepper<N>::Derivative(double t, const Vec& x, Vec* xdot) {
  ++impl_->evaluations;
  return impl_->rhs(t, x, xdot);
}

template <int N>
void CvodesStepper<N>::Project(const Vec&) {}  // deliberately a no-op, see the file comment

template <int N>
long CvodesStepper<N>::evaluations() const {
  return impl_->evaluations;
}
template <int N>
long CvodesStepper<N>::accepted() const {
  return impl_->accepted;
}
template <int N>
long CvodesStepper<N>::rejected() const {
  return sundials::Rejected(impl_->mem.get(), &CVodeGetNumErrTestFails,
                            &CVodeGetNumNonlinSolvConvFails);
}
template <int N>
const std::string& CvodesStepper<N>::last_error() const {
  return impl_->error;
}

template class CvodesStepper<12>;
template class CvodesStepper<13>;

}  // namespace aerofit::dynamics

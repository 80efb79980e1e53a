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

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <type_traits>

#include "dynamics/sundials_raii.hpp"

namespace aerofit::dynamics {
namespace {

static_assert(std::is_same_v<sunrealtype, double>, "SUNDIALS must be built in double precision");

struct CvodeMemDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
using CvodeMem = std::unique_ptr<void, CvodeMemDeleter>;

}  // namespace

template <int N>
struct CvodesStepper<N>::Impl {
  Rhs rhs;
  CvodesSettings settings;
  // Members are destroyed in reverse order: solver memory first, context last.
  sundials::Context ctx;
  sundials::Vector y_nv, dky_nv;
  sundials::Matrix a;
  sundials::LinearSolver ls;
  sundials::NonlinearSolver nls;
  CvodeMem mem;

  double t = 0.0, t_start = 0.0;
  Vec y = Vec::Zero();
  long evaluations = 0, accepted = 0;
  bool refused = false;     // the rhs refused during the step being taken
  bool non_finite = false;  // the rhs returned a non-finite derivative during it
  std::string error;

  static int RhsCallback(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    ++self->evaluations;
    const Vec x = Eigen::Map<const Vec>(N_VGetArrayPointer(y));
    Vec xdot;
    bool ok = false;
    try {
      ok = self->rhs(t, x, &xdot);
    } catch (...) {  // never let an exception unwind through C
      self->error = "the right-hand side threw an exception";
      return -1;
    }
    if (!ok) {
      self->refused = true;
      return 1;
    }
    if (!xdot.allFinite()) {
      self->non_finite = true;
      return 1;
    }
    Eigen::Map<Vec>(N_VGetArrayPointer(ydot)) = xdot;
    return 0;
  }

  // Keeps the message instead of printing it; warnings (code > 0) are dropped.
  static void ErrorHandler(int code, const char*, const char* function, char* msg, void* data) {
    if (code < 0) static_cast<Impl*>(data)->error = std::string(function) + ": " + msg;
  }

  IntegrationStatus Fail(int flag) {
    char* name = CVodeGetReturnFlagName(flag);
    error = std::string("CVODES ") + name + (error.empty() ? "" : " (" + error + ")");
    std::free(name);  // allocated by SUNDIALS with malloc
    if (refused) return IntegrationStatus::kRhsFailed;
    if (non_finite) return IntegrationStatus::kNonFinite;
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
    Eigen::Map<Vec>(N_VGetArrayPointer(y_nv.get())) = y;
    const bool bdf = settings.method == CvodesMethod::kBdf;
    mem.reset(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx.get()));
    if (!mem) return Fail(CV_MEM_FAIL);
    void* m = mem.get();
    CVodeSetErrHandlerFn(m, &ErrorHandler, this);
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
  s.t = s.t_start = t0;
  s.y = x0;
  s.error.clear();
  s.refused = s.non_finite = false;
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
  if (!(s.t < t_limit)) return IntegrationStatus::kStepTooSmall;
  if (s.accepted >= s.settings.max_steps) return IntegrationStatus::kTooManySteps;
  s.refused = s.non_finite = false;
  // Set before every step: the limit may change, and SUNDIALS releases the stop
  // time once reached in some 6.x versions.
  int flag = CVodeSetStopTime(s.mem.get(), t_limit);
  sunrealtype t_ret = s.t;
  if (flag == CV_SUCCESS) flag = CVode(s.mem.get(), t_limit, s.y_nv.get(), &t_ret, CV_ONE_STEP);
  if (flag < 0) return s.Fail(flag);
  s.t_start = s.t;
  s.t = std::min<double>(t_ret, t_limit);
  s.y = Eigen::Map<const Vec>(N_VGetArrayPointer(s.y_nv.get()));
  ++s.accepted;
  return IntegrationStatus::kOk;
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
  Impl& s = *impl_;
  if (!s.mem || !(s.t > s.t_start)) return s.y;  // no step yet
  const double tc = std::clamp(t, s.t_start, s.t);
  if (CVodeGetDky(s.mem.get(), tc, 0, s.dky_nv.get()) != CV_SUCCESS) return s.y;
  return Eigen::Map<const Vec>(N_VGetArrayPointer(s.dky_nv.get()));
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
  if (!impl_->mem) return 0;
  long error_fails = 0, convergence_fails = 0;
  CVodeGetNumErrTestFails(impl_->mem.get(), &error_fails);
  CVodeGetNumNonlinSolvConvFails(impl_->mem.get(), &convergence_fails);
  return error_fails + convergence_fails;
}
template <int N>
const std::string& CvodesStepper<N>::last_error() const {
  return impl_->error;
}

template class CvodesStepper<12>;
template class CvodesStepper<13>;

}  // namespace aerofit::dynamics

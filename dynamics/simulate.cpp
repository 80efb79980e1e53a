// Simulate(): the runtime choice of attitude form, formulation and integrator, each
// combination driven by the same Propagate (propagate.hpp).
#include "aerofit/dynamics/simulate.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "dynamics/aerodynamics.hpp"
#include "dynamics/derived.hpp"
#include "dynamics/dop853.hpp"
#include "dynamics/equations_of_motion.hpp"
#include "dynamics/propagate.hpp"
#include "dynamics/pseudo_explicit.hpp"
#include "dynamics/runge_kutta.hpp"
#include "dynamics/sundials_cvodes.hpp"
#include "dynamics/sundials_idas.hpp"
#include "dynamics/verner98.hpp"

namespace aerofit::dynamics {
namespace {

/// Watches the Euler-form chart. ToEulerState gives theta in [-90, 90] deg, so
/// cos theta >= 0 on it. A trial state with cos theta below kEulerSingularCosTheta,
/// negative included, has reached or jumped across theta = +-90 deg, where eqs (19)
/// and (21) divide by zero: it is refused. A step across the singularity would
/// otherwise go unnoticed (the band |cos theta| < 1e-8 that EvaluateRhs refuses is
/// far narrower than a step) and come out with garbage psi and phi.
struct SingularityWatch {
  bool hit = false;
  double t_s = 0.0;        // last refused evaluation
  double cos_theta = 0.0;  // its cos theta

  template <int N>
  bool Refuses(double t, const Eigen::Matrix<double, N, 1>& x) {
    if constexpr (N == kEulerStateSize) {
      const double c = std::cos(x[kAttitudeIndex + 1]);
      if (c < kEulerSingularCosTheta) {
        hit = true;
        t_s = t;
        cos_theta = c;
        return true;
      }
    }
    return false;
  }

  /// Crossing time: linear in cos theta between the last accepted state and the
  /// last refused one (the refused one lies beyond, or at, the singularity).
  double CrossingTime(double t_a, double cos_a) const {
    if (!(t_s > t_a) || !(cos_a > cos_theta)) return t_a;
    return t_a + (t_s - t_a) * cos_a / (cos_a - cos_theta);
  }
};

template <int N, typename Stepper>
SimulationResult Finish(const VehicleModel<double>& model, const Trajectory<double, N>& traj,
                        const Stepper& st, const SingularityWatch& watch) {
  SimulationResult r;
  r.samples.reserve(traj.samples.size());
  for (const auto& s : traj.samples) {
    if constexpr (N == kQuaternionStateSize) {
      r.samples.push_back(s);
    } else {
      r.samples.push_back(
          {s.t_s, ToQuaternionState<double>(s.x), s.kind, s.index});  // eqs (23), (32)-(36)
    }
  }
  r.status = traj.status;
  r.termination = traj.termination;
  r.t_final_s = traj.t_final_s;
  r.rhs_evaluations = st.evaluations();
  r.steps = st.accepted();
  if (r.ok()) return r;
  if (N == kEulerStateSize && watch.hit) {  // only the Euler form has a chart to leave
    // However the integrator gave up (a refused stage, a step that shrank to
    // nothing), the cause is the chart: report that.
    r.status = IntegrationStatus::kRhsFailed;
    const double t_x = watch.CrossingTime(st.t(), std::cos(st.y()[kAttitudeIndex + 1]));
    char text[200];
    std::snprintf(text, sizeof text,
                  "Euler-angle singularity (theta = +-90 deg) at t = %.9g s; the quaternion "
                  "form has none",
                  t_x);
    r.termination = text;
  } else {
    if constexpr (requires { st.last_error(); }) {
      if (!st.last_error().empty()) r.termination += " [" + st.last_error() + "]";
    }
    QuaternionState<double> x;
    if constexpr (N == kQuaternionStateSize) {
      x = st.y();
    } else {
      x = ToQuaternionState<double>(st.y());
    }
    r.termination += DescribeFailedState(model, st.t(), x);
  }
  return r;
}

template <int N>
SimulationResult Run(const VehicleModel<double>& model, double t0_s,
                     const Eigen::Matrix<double, N, 1>& x0, const OutputPlan& plan,
                     const SimulationSettings& s) {
  using Vec = Eigen::Matrix<double, N, 1>;
  SingularityWatch watch;
  const auto run = [&](auto& stepper) {
    return Finish<N>(model, Propagate<double, N>(stepper, t0_s, x0, plan), stepper, watch);
  };
  // Case 2, exact: u', v', w' first, then eqs (74)-(75), then the moments. The
  // Runge-Kutta steppers take the lambda itself (a direct call the compiler sees
  // through); SUNDIALS' wrappers take it as a std::function.
  const auto exact_rhs = [&](double t, const Vec& x, Vec* xdot) {
    return !watch.Refuses<N>(t, x) && EvaluateRhsAt<double, N>(model, t, x, xdot);
  };
  std::function<bool(double, const Vec&, Vec*)> rhs = exact_rhs;

  RungeKuttaSettings rk;
  rk.relative_tolerance = s.relative_tolerance;
  rk.absolute_tolerance = s.absolute_tolerance;
  rk.max_step_s = s.max_step_s;
  rk.max_steps = s.max_steps;
  rk.fixed_step_s = s.fixed_step_s;

  if (s.formulation == Formulation::kPseudoExplicit) {
    const auto rate_rhs = [&](double t, const Vec& x, const double& alpha_dot,
                              const double& beta_dot, Vec* xdot) {
      return !watch.Refuses<N>(t, x) &&
             EvaluateRhsAt<double, N>(model, t, x, xdot, nullptr, AngleRateSource::kGiven, nullptr,
                                      alpha_dot, beta_dot);
    };
    PseudoExplicitRk4<double, N, decltype(rate_rhs)> st(
        rate_rhs, rk, [&](const Vec& x) { return AirVelocityBody<double, N>(model, x); });
    return run(st);
  }
  if (s.formulation == Formulation::kImplicit || s.integrator == IntegratorKind::kIdas) {
    typename IdasStepper<N>::Residual residual;
    if (s.formulation == Formulation::kImplicit) {
      residual = [&](double t, const Vec& x, const Vec& xdot, Vec* res) {
        return !watch.Refuses<N>(t, x) && ImplicitResidual<double, N>(model, x, xdot, res, t);
      };
    } else {  // the exact explicit form written as F = x' - f(x)
      residual = [&](double t, const Vec& x, const Vec& xdot, Vec* res) {
        Vec f;
        if (!rhs(t, x, &f)) return false;
        *res = xdot - f;
        return true;
      };
    }
    IdasSettings is;
    is.relative_tolerance = s.relative_tolerance;
    is.absolute_tolerance = s.absolute_tolerance;
    is.max_steps = s.max_steps;
    is.max_step_s = s.max_step_s;
    IdasStepper<N> st(residual, rhs, is);  // x'(t0) from the explicit rhs
    return run(st);
  }
  switch (s.integrator) {
    case IntegratorKind::kRk4: {
      ClassicalRk4<double, N, decltype(exact_rhs)> st(exact_rhs, rk);
      return run(st);
    }
    case IntegratorKind::kCvodesBdf:
    case IntegratorKind::kCvodesAdams: {
      CvodesSettings cs;
      cs.method =
          s.integrator == IntegratorKind::kCvodesBdf ? CvodesMethod::kBdf : CvodesMethod::kAdams;
      cs.relative_tolerance = s.relative_tolerance;
      cs.absolute_tolerance = s.absolute_tolerance;
      cs.max_steps = s.max_steps;
      cs.max_step_s = s.max_step_s;
      CvodesStepper<N> st(rhs, cs);
      return run(st);
    }
    case IntegratorKind::kDop853: {
      Dop853<double, N, decltype(exact_rhs)> st(exact_rhs, rk);
      return run(st);
    }
    case IntegratorKind::kVerner98: {
      Verner98<double, N, decltype(exact_rhs)> st(exact_rhs, rk);
      return run(st);
    }
    default: {
      DormandPrince<double, N, decltype(exact_rhs)> st(exact_rhs, rk);
      return run(st);
    }
  }
}

}  // namespace

std::string DescribeFailedState(const VehicleModel<double>& model, double t_s,
                                const QuaternionState<double>& x) {
  constexpr double kDeg = 180.0 / M_PI;
  const auto g = [](double v, int digits = 4) {
    char b[40];
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    return std::string(b);
  };
  std::string text = " at the last accepted state (t = " + g(t_s, 9) + " s";
  if (!x.allFinite()) return text + "); likely cause: that state is itself non-finite";
  const FlightQuantities<double> f = ComputeFlightQuantities(model, x, t_s);
  const double alpha_t_deg = f.alpha_total_rad * kDeg;
  text += ": h = " + g(f.altitude_m / 1000.0, 6) + " km, V = " + g(f.airspeed_m_s) + " m/s, Mach " +
          g(f.mach) + ", alpha_T = " + g(alpha_t_deg) + " deg, rho = " + g(f.density_kg_m3) +
          " kg/m^3)";
  std::vector<std::string> causes;
  const Atmosphere& air = model.atmosphere;
  double low_m = 0.0, high_m = 0.0;
  const bool ranged = air.DefinedRange(&low_m, &high_m);
  if (!std::isfinite(f.density_kg_m3) || f.density_kg_m3 < 0.0 || f.density_kg_m3 > 1000.0) {
    causes.push_back("the density of the " + std::string(air.Name()) + " atmosphere, " +
                     g(f.density_kg_m3) + " kg/m^3 at h = " + g(f.altitude_m / 1000.0, 6) +
                     " km, is out of range (no air is denser than 1000 kg/m^3)");
  } else if (ranged && !(f.altitude_m >= low_m && f.altitude_m <= high_m)) {
    causes.push_back("h = " + g(f.altitude_m / 1000.0, 6) + " km is outside the " +
                     std::string(air.Name()) + " atmosphere's defined range (" +
                     g(low_m / 1000.0, 6) + " to " + g(high_m / 1000.0, 6) +
                     " km), where it holds its end values");
  }
  const StaticCoefficients<double>& c = f.coefficients;
  const std::pair<const char*, double> coefficients[] = {{"C_A", c.c_a},       {"C_Y", c.c_y},
                                                         {"C_N", c.c_n_force}, {"C_l", c.c_l},
                                                         {"C_m", c.c_m},       {"C_n", c.c_n}};
  std::string bad;
  for (const auto& [name, value] : coefficients)
    if (!std::isfinite(value)) bad += (bad.empty() ? "" : ", ") + std::string(name);
  if (!bad.empty()) {
    causes.push_back("non-finite static coefficient " + bad + " at Mach " + g(f.mach) +
                     ", alpha_T = " + g(alpha_t_deg) + " deg (see the aero database's curves)");
  } else if (!f.force_aero_body_n.allFinite() || !f.moment_aero_body_n_m.allFinite()) {
    causes.push_back(
        "non-finite aerodynamic force or moment (a damping or Magnus coefficient, or the "
        "angle rates)");
  }
  if (alpha_t_deg > 150.0) {
    const AeroDatabase<double>& db = model.aero;
    if (db.static_model == StaticModel::kBodyAxes) {
      causes.push_back("alpha_T = " + g(alpha_t_deg) +
                       " deg is near 180 deg, where alpha = atan2(w, u) wraps from +180 to "
                       "-180 deg and body-axis curves of alpha that differ at its two ends "
                       "jump");
    } else {
      const CurvePoint<double> at_180{M_PI, 0.0, M_PI, f.mach};
      causes.push_back(
          "alpha_T = " + g(alpha_t_deg) +
          " deg is near 180 deg, where the cross-flow direction phi_alphaT turns over and "
          "the body-axis force and moment jump unless the curves vanish there (C_N_T = " +
          g(db.c_n_t.Evaluate(at_180)) + ", C_m0_T = " + g(db.c_m0_t.Evaluate(at_180)) +
          " at alpha_T = 180 deg, Mach " + g(f.mach) + ")");
    }
  }
  if (causes.empty())
    return text +
           "; no cause found in the atmosphere or the aero database (the tolerances, "
           "max_step_s or max_steps may be too tight)";
  text += "; likely cause: " + causes.front();
  for (std::size_t i = 1; i < causes.size(); ++i) text += "; also " + causes[i];
  return text;
}

SimulationResult Simulate(const VehicleModel<double>& model, double t0_s,
                          const QuaternionState<double>& x0, const OutputPlan& plan,
                          const SimulationSettings& settings) {
  std::string error;
  if (!settings.IsValid(&error)) {
    // No status means "bad input"; kRhsFailed with the reason is the nearest.
    SimulationResult r;
    r.status = IntegrationStatus::kRhsFailed;
    r.termination = "invalid simulation settings: " + error;
    r.t_final_s = t0_s;
    return r;
  }
  if (settings.attitude == AttitudeForm::kEuler)
    return Run<kEulerStateSize>(model, t0_s, ToEulerState<double>(x0), plan,
                                settings);  // eqs (29)-(31)
  return Run<kQuaternionStateSize>(model, t0_s, x0, plan, settings);
}

}  // namespace aerofit::dynamics

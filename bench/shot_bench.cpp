// Cost of one default-case capsule shot: 1000 m/s, alpha_T = 10 deg, from X_P = 0
// to the last range station at 200 m (stations every 5 m, stop at the last one,
// t_end 0.35 s as a backstop), integrated with dynamics::Verner98, Dop853 and
// DormandPrince + dynamics::Propagate, in double and under ceres::Jet<double, 19>
// (13 states + 6 aero coefficients, the derivatives a fit needs), and with CVODES
// (BDF and Adams) through dynamics::Simulate. The launch here rolls and cones harder
// than the case file's (p, q, r = 30, 5, -8 rad/s against 5.2, 0, 0); the
// Shot/CaseFile rows integrate cases/capsule/capsule.yaml itself as `aerofit
// simulate` reads it.
//
// Each integrator runs at the tolerance that gives 1e-8 relative accuracy at the
// stations, found before the timings by Calibrate() against a reference run at
// rtol 1e-13; the chosen tolerance, the measured accuracy and the number of pitch
// cycles flown are printed first.
//
// Run by hand: build/bench/shot_bench  (not a unit test).
#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "aerofit/data/case_file.hpp"
#include "aerofit/dynamics/simulate.hpp"
#include "dynamics/dop853.hpp"
#include "dynamics/propagate.hpp"
#include "dynamics/runge_kutta.hpp"
#include "dynamics/verner98.hpp"
#include "tests/test_models.hpp"

namespace aerofit {
namespace {

using dynamics::OutputPlan;
using dynamics::QuaternionState;
using dynamics::VehicleModel;

constexpr double kDeg = M_PI / 180.0;
constexpr double kTargetAccuracy = 1e-8;
static double kAtolOverRtol = 1e-3;

// Launch at 1000 m/s with alpha_T = 10 deg (phi_aT = 30 deg), rolling and coning,
// from X_P = 0 at 1.5 m above the range floor, flying level down-range: with
// psi = 0, theta = alpha_T, phi = phi_aT the first row of eq (23) is the body-axis
// direction of the velocity (eqs 68-69), so T_BP V = (V, 0, 0).
QuaternionState<double> Launch() {
  const double v = 1000.0, at = 10 * kDeg, phi = 30 * kDeg;
  QuaternionState<double> x =
      testing::InitialState(v * std::cos(at), v * std::sin(at) * std::sin(phi),
                            v * std::sin(at) * std::cos(phi), 30.0, 5.0, -8.0, 0.0, at, phi);
  x[2] = -1.5;
  return x;
}

OutputPlan Plan() {
  OutputPlan plan;
  plan.t_end_s = 0.35;
  for (int i = 0; i <= 40; ++i) plan.stations_x_m.push_back(5.0 * i);
  plan.stop_after_last_station = true;
  return plan;
}

// Station samples: arrival time and state at each station.
struct Shot {
  std::vector<double> t_s;
  std::vector<QuaternionState<double>> x;
  long rhs_evaluations = 0;
  long steps = 0;
  bool ok = false;
};

template <typename T>
double Value(const T& x) {
  return dynamics::ScalarPart(x);
}

enum class Rk { kDormandPrince, kDop853, kVerner98 };

// Runge-Kutta + Propagate in scalar T; atol = rtol * 1e-3 (absolute scale of 1e-3 in
// every component, below the size of the Euler parameters and rates).
template <typename T, typename Stepper>
Shot RunStepper(Stepper& st, const Eigen::Matrix<T, 13, 1>& x0, const OutputPlan& plan) {
  const auto traj = dynamics::Propagate<T, 13>(st, 0.0, x0, plan);
  Shot shot;
  shot.ok = traj.status == dynamics::IntegrationStatus::kOk && traj.termination == "last station";
  for (const auto& smp : traj.samples) {
    if (smp.kind != dynamics::SampleKind::kStation) continue;
    shot.t_s.push_back(Value(smp.t_s));
    QuaternionState<double> x;
    for (int i = 0; i < 13; ++i) x[i] = Value(smp.x[i]);
    shot.x.push_back(x);
  }
  shot.rhs_evaluations = st.evaluations();
  shot.steps = st.accepted() + st.rejected();
  return shot;
}

template <typename T>
Shot RunRk(const VehicleModel<T>& model, const Eigen::Matrix<T, 13, 1>& x0, double rtol,
           Rk which = Rk::kDormandPrince, const OutputPlan& plan = Plan()) {
  dynamics::RungeKuttaSettings s;
  s.relative_tolerance = rtol;
  s.absolute_tolerance = kAtolOverRtol * rtol;
  testing::RhsOf<T, 13> rhs{&model};
  if (which == Rk::kDop853) {
    dynamics::Dop853<T, 13, testing::RhsOf<T, 13>> st(rhs, s);
    return RunStepper<T>(st, x0, plan);
  }
  if (which == Rk::kVerner98) {
    dynamics::Verner98<T, 13, testing::RhsOf<T, 13>> st(rhs, s);
    return RunStepper<T>(st, x0, plan);
  }
  dynamics::DormandPrince<T, 13, testing::RhsOf<T, 13>> st(rhs, s);
  return RunStepper<T>(st, x0, plan);
}

template <typename T>
Shot RunDormandPrince(const VehicleModel<T>& model, const Eigen::Matrix<T, 13, 1>& x0,
                      double rtol) {
  return RunRk<T>(model, x0, rtol, Rk::kDormandPrince);
}

Shot RunSimulate(dynamics::IntegratorKind kind, double rtol) {
  dynamics::SimulationSettings s;
  s.integrator = kind;
  s.relative_tolerance = rtol;
  s.absolute_tolerance = 1e-3 * rtol;
  const auto r = dynamics::Simulate(testing::CapsuleModel(), 0.0, Launch(), Plan(), s);
  Shot shot;
  shot.ok = r.ok() && r.termination == "last station";
  for (const auto& smp : r.samples) {
    if (smp.kind != dynamics::SampleKind::kStation) continue;
    shot.t_s.push_back(smp.t_s);
    shot.x.push_back(smp.x);
  }
  shot.rhs_evaluations = r.rhs_evaluations;
  shot.steps = r.steps;
  return shot;
}

// Relative accuracy of a shot against the reference: the largest difference over
// all stations, each quantity scaled by its own size: arrival time by the flight
// time, position by the 200 m flown, velocity by the launch speed, body rates by
// the largest rate of the reference, Euler parameters (unit norm) by 1. Infinite
// if the shot failed or missed stations.
double Accuracy(const Shot& a, const Shot& ref) {
  if (!a.ok || a.x.size() != ref.x.size()) return INFINITY;
  double rate_scale = 0;
  for (const auto& x : ref.x)
    rate_scale = std::max(rate_scale, x.segment<3>(6).cwiseAbs().maxCoeff());
  const double scale[5] = {ref.t_s.back(), 200.0, 1000.0, rate_scale, 1.0};
  double worst = 0;
  for (std::size_t k = 0; k < ref.x.size(); ++k) {
    worst = std::max(worst, std::abs(a.t_s[k] - ref.t_s[k]) / scale[0]);
    const QuaternionState<double> d = a.x[k] - ref.x[k];
    worst = std::max(worst, d.segment<3>(0).cwiseAbs().maxCoeff() / scale[1]);
    worst = std::max(worst, d.segment<3>(3).cwiseAbs().maxCoeff() / scale[2]);
    worst = std::max(worst, d.segment<3>(6).cwiseAbs().maxCoeff() / scale[3]);
    worst = std::max(worst, d.segment<4>(9).cwiseAbs().maxCoeff() / scale[4]);
  }
  return worst;
}

// Pitch cycles flown to the last station: zero crossings of q / 2, counted on a
// dense time grid (1e-5 s, ~800 points per cycle at omega ~ 800 rad/s) of a run at
// the reference tolerance. Also the sign changes of alpha, for comparison (alpha
// oscillates about the ~2 deg trim, so it may cross zero less often).
void CountCycles(double t_last, int* q_crossings, int* alpha_crossings) {
  const VehicleModel<double> model = testing::CapsuleModel();
  dynamics::RungeKuttaSettings s;
  s.relative_tolerance = 1e-12;
  s.absolute_tolerance = 1e-15;
  testing::RhsOf<double, 13> rhs{&model};
  dynamics::DormandPrince<double, 13, testing::RhsOf<double, 13>> dp(rhs, s);
  OutputPlan plan;
  plan.t_end_s = t_last;
  for (double t = 0; t < t_last; t += 1e-5) plan.times_s.push_back(t);
  const auto traj = dynamics::Propagate<double, 13>(dp, 0.0, Launch(), plan);
  *q_crossings = *alpha_crossings = 0;
  for (std::size_t k = 1; k < traj.samples.size(); ++k) {
    const auto& a = traj.samples[k - 1].x;
    const auto& b = traj.samples[k].x;
    if ((a[7] > 0) != (b[7] > 0)) ++*q_crossings;
    if ((std::atan2(a[5], a[3]) > 0) != (std::atan2(b[5], b[3]) > 0)) ++*alpha_crossings;
  }
}

struct Calibration {
  double dp_rtol = 0, dop853_rtol = 0, vern9_rtol = 0, bdf_rtol = 0, adams_rtol = 0;
};

// The loosest rtol, on a ladder of eighth-decades (factors of 1.33) from 1e-5 to
// 1e-12, at which `run(rtol)` is within kTargetAccuracy of the reference; prints the
// ladder. (A half-decade ladder overshot the target by up to 3x in accuracy and 10 %
// in work.)
double Calibrate(const char* name, const std::function<Shot(double)>& run, const Shot& ref) {
  double chosen = 0;
  for (int k = 0; k <= 56; ++k) {
    const double rtol = 1e-5 * std::pow(10.0, -0.125 * k);
    const Shot s = run(rtol);
    const double acc = Accuracy(s, ref);
    std::printf("  %-22s rtol %.2e: accuracy %.2e, %ld steps, %ld rhs evaluations\n", name, rtol,
                acc, s.steps, s.rhs_evaluations);
    if (acc <= kTargetAccuracy) {
      chosen = rtol;
      break;
    }
  }
  return chosen;
}

Calibration g_calibration;

double RtolOf(Rk which) {
  switch (which) {
    case Rk::kDop853:
      return g_calibration.dop853_rtol;
    case Rk::kVerner98:
      return g_calibration.vern9_rtol;
    case Rk::kDormandPrince:
      break;
  }
  return g_calibration.dp_rtol;
}

// The default case exactly as `aerofit simulate` reads it (cases/capsule/capsule.yaml:
// its model, launch state and 40 stations), integrated by the same steppers, at the
// tolerance Calibrate finds for it.
struct CaseShot {
  VehicleModel<double> model;
  QuaternionState<double> x0;
  OutputPlan plan;
  double vern9_rtol = 0, dop853_rtol = 0;
};
CaseShot g_case;

void BM_ShotCaseFile(benchmark::State& state, Rk which) {
  const double rtol = which == Rk::kVerner98 ? g_case.vern9_rtol : g_case.dop853_rtol;
  if (rtol == 0) {
    state.SkipWithError("no tolerance on the ladder reached the target accuracy");
    return;
  }
  Shot shot;
  for (auto _ : state) {
    shot = RunRk<double>(g_case.model, g_case.x0, rtol, which, g_case.plan);
    benchmark::DoNotOptimize(shot.x.back());
  }
  state.counters["rhs_evals"] = static_cast<double>(shot.rhs_evaluations);
  state.counters["steps"] = static_cast<double>(shot.steps);
}

void BM_ShotRk(benchmark::State& state, Rk which) {
  const VehicleModel<double> model = testing::CapsuleModel();
  const QuaternionState<double> x0 = Launch();
  const double rtol = RtolOf(which);
  Shot shot;
  for (auto _ : state) {
    shot = RunRk<double>(model, x0, rtol, which);
    benchmark::DoNotOptimize(shot.x.back());
  }
  state.counters["rhs_evals"] = static_cast<double>(shot.rhs_evaluations);
  state.counters["steps"] = static_cast<double>(shot.steps);
}

// 13 states + 6 aero coefficients: C_AT0, C_NT1, C_m0T1, C_m0T3, C_m(q+ad)0, C_m(q+ad)2.
void BM_ShotRkJet19(benchmark::State& state, Rk which) {
  using J = ceres::Jet<double, 19>;
  VehicleModel<J> model = testing::CapsuleModel().cast<J>();
  auto& a = model.aero;
  J* params[6] = {&a.c_a_t.coefficients[0],
                  &a.c_n_t.coefficients[1],
                  &a.c_m0_t.coefficients[1],
                  &a.c_m0_t.coefficients[3],
                  &a.c_m_q_plus_alpha_dot.coefficients[0],
                  &a.c_m_q_plus_alpha_dot.coefficients[2]};
  for (int k = 0; k < 6; ++k) params[k]->v[13 + k] = 1.0;
  const QuaternionState<double> x0d = Launch();
  Eigen::Matrix<J, 13, 1> x0;
  for (int i = 0; i < 13; ++i) x0[i] = J(x0d[i], i);
  Shot shot;
  for (auto _ : state) {
    shot = RunRk<J>(model, x0, RtolOf(which), which);
    benchmark::DoNotOptimize(shot.x.back());
  }
  state.counters["rhs_evals"] = static_cast<double>(shot.rhs_evaluations);
  state.counters["steps"] = static_cast<double>(shot.steps);
}

void BM_ShotCvodes(benchmark::State& state, dynamics::IntegratorKind kind) {
  const double rtol = kind == dynamics::IntegratorKind::kCvodesBdf ? g_calibration.bdf_rtol
                                                                   : g_calibration.adams_rtol;
  if (rtol == 0) {
    state.SkipWithError("no tolerance on the ladder reached the target accuracy");
    return;
  }
  Shot shot;
  for (auto _ : state) {
    shot = RunSimulate(kind, rtol);
    benchmark::DoNotOptimize(shot.x.back());
  }
  state.counters["rhs_evals"] = static_cast<double>(shot.rhs_evaluations);
  state.counters["steps"] = static_cast<double>(shot.steps);
}

// The stepper's own cost (stage sums, error norm, step-size update) on a
// right-hand side of 13 multiply-adds, at the capsule shot's mean step (0.245 s in
// 571 steps for DOP853, 339 for Vern9) with a tolerance loose enough that every step
// is accepted.
struct TrivialRhs {
  bool operator()(double, const QuaternionState<double>& x, QuaternionState<double>* xd) const {
    for (int i = 0; i < 13; ++i) (*xd)[i] = -900.0 * x[(i + 1) % 13] + 1e-3 * x[i];
    return true;
  }
};

template <template <typename, int, typename> class Stepper>
void BM_StepperOnly(benchmark::State& state, int steps) {
  dynamics::RungeKuttaSettings s;
  s.relative_tolerance = s.absolute_tolerance = 1e-2;
  s.max_step_s = s.initial_step_s = 0.245 / steps;
  long evaluations = 0;
  for (auto _ : state) {
    Stepper<double, 13, TrivialRhs> st(TrivialRhs{}, s);
    st.Start(0.0, QuaternionState<double>::Constant(1.0));
    while (st.t() < 0.245 - 1e-12) st.Step(0.245);
    benchmark::DoNotOptimize(st.y());
    evaluations = st.evaluations();
  }
  state.counters["rhs_evals"] = static_cast<double>(evaluations);
}

}  // namespace
}  // namespace aerofit

int main(int argc, char** argv) {
  using namespace aerofit;
  benchmark::Initialize(&argc, argv);
  if (const char* e = std::getenv("AEROFIT_ATOL_OVER_RTOL")) kAtolOverRtol = std::atof(e);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  const VehicleModel<double> model = testing::CapsuleModel();
  const Shot ref = RunDormandPrince<double>(model, Launch(), 1e-13);
  if (!ref.ok) {
    std::fprintf(stderr, "reference run failed\n");
    return 1;
  }
  int q_crossings = 0, alpha_crossings = 0;
  CountCycles(ref.t_s.back(), &q_crossings, &alpha_crossings);
  std::printf(
      "Capsule shot to 200 m: %.5f s, %zu stations; %d zero crossings of q (%.1f pitch "
      "cycles), %d sign changes of alpha\n",
      ref.t_s.back(), ref.x.size(), q_crossings, 0.5 * q_crossings, alpha_crossings);
  std::printf("Reference: Dormand-Prince rtol 1e-13, %ld steps, %ld rhs evaluations\n", ref.steps,
              ref.rhs_evaluations);
  std::printf("Tolerance for %.0e relative accuracy (atol = 1e-3 rtol):\n", kTargetAccuracy);
  g_calibration.dp_rtol = Calibrate(
      "dormand-prince", [&](double r) { return RunDormandPrince<double>(model, Launch(), r); },
      ref);
  g_calibration.dop853_rtol = Calibrate(
      "dop853", [&](double r) { return RunRk<double>(model, Launch(), r, Rk::kDop853); }, ref);
  g_calibration.vern9_rtol = Calibrate(
      "vern9", [&](double r) { return RunRk<double>(model, Launch(), r, Rk::kVerner98); }, ref);
  g_calibration.bdf_rtol = Calibrate(
      "cvodes-bdf", [](double r) { return RunSimulate(dynamics::IntegratorKind::kCvodesBdf, r); },
      ref);
  g_calibration.adams_rtol = Calibrate(
      "cvodes-adams",
      [](double r) { return RunSimulate(dynamics::IntegratorKind::kCvodesAdams, r); }, ref);
  // The default case file itself.
  const data::CaseFile c = data::ReadCase(AEROFIT_SOURCE_DIR "/cases/capsule/capsule.yaml");
  g_case.model = c.model;
  g_case.x0 = c.initial_state;
  g_case.plan = c.plan;
  const Shot case_ref =
      RunRk<double>(g_case.model, g_case.x0, 1e-13, Rk::kDormandPrince, g_case.plan);
  std::printf("Default case file (cases/capsule/capsule.yaml): %zu stations to %.5f s\n",
              case_ref.x.size(), case_ref.t_s.back());
  g_case.vern9_rtol = Calibrate(
      "case file, vern9",
      [&](double r) {
        return RunRk<double>(g_case.model, g_case.x0, r, Rk::kVerner98, g_case.plan);
      },
      case_ref);
  g_case.dop853_rtol = Calibrate(
      "case file, dop853",
      [&](double r) { return RunRk<double>(g_case.model, g_case.x0, r, Rk::kDop853, g_case.plan); },
      case_ref);
  std::printf(
      "Chosen rtol: dormand-prince %.2e, dop853 %.2e, vern9 %.2e, cvodes-bdf %.2e, cvodes-adams "
      "%.2e\n\n",
      g_calibration.dp_rtol, g_calibration.dop853_rtol, g_calibration.vern9_rtol,
      g_calibration.bdf_rtol, g_calibration.adams_rtol);
  if (g_calibration.dp_rtol == 0) {
    std::fprintf(stderr, "Dormand-Prince never reached the target accuracy\n");
    return 1;
  }

  benchmark::RegisterBenchmark("Shot/Dop853/double", BM_ShotRk, Rk::kDop853)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Shot/Dop853/Jet19", BM_ShotRkJet19, Rk::kDop853)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Shot/CaseFile/Vern9/double", BM_ShotCaseFile, Rk::kVerner98)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Shot/CaseFile/Dop853/double", BM_ShotCaseFile, Rk::kDop853)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Shot/Vern9/double", BM_ShotRk, Rk::kVerner98)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Shot/Vern9/Jet19", BM_ShotRkJet19, Rk::kVerner98)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Stepper/Dop853/trivial_rhs", BM_StepperOnly<dynamics::Dop853>, 571)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Stepper/Vern9/trivial_rhs", BM_StepperOnly<dynamics::Verner98>, 339)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Shot/DormandPrince/double", BM_ShotRk, Rk::kDormandPrince)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Shot/DormandPrince/Jet19", BM_ShotRkJet19, Rk::kDormandPrince)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Shot/CvodesBdf/double", BM_ShotCvodes,
                               dynamics::IntegratorKind::kCvodesBdf)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Shot/CvodesAdams/double", BM_ShotCvodes,
                               dynamics::IntegratorKind::kCvodesAdams)
      ->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

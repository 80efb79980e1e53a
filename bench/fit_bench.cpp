// The full 5-shot capsule multiple fit, timed (a timed command, not a unit test):
// wall time, iterations, time per iteration and per Jacobian evaluation, the split
// between simulation (residual and Jacobian evaluation) and linear algebra, and the
// same fit with a central finite-difference Jacobian beside it.
//
// Shots: the synthetic capsule of cases/capsule (tests/test_models.hpp), launched at
// alpha_T 6-14 deg, stations every 2 m to 200 m, noise 0.5 mm and 0.1 deg (roll
// 0.2 deg); free: C_A_T[0], C_N_T[1], C_m0_T[1], C_m_q_plus_alpha_dot[0,2] (yaw tied),
// started 40 % off. Run: build/bench/fit_bench [--numeric] [--jacobian-rtol R]
// (--jacobian-rtol 0: the Jacobian's Jet integration at the residuals' tolerance).
// Then the default case, cases/capsule_range, through the jobs library as `aerofit
// fit` runs it (jobs::FitCaseAt: reading the case and its data, the fit, each shot
// flown from its fit), with its wall time from the call to the result.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "aerofit/estimation/range/range_fit.hpp"
#include "aerofit/jobs/fit_job.hpp"
#include "tests/range_shots.hpp"

namespace {

void PrintFit(const char* label, const aerofit::estimation::FitResult& r) {
  std::printf("%s: %s\n", label, r.termination.c_str());
  std::printf(
      "  wall %.3f s, %d iterations (%.1f ms each), %d Jacobian evaluations (%.1f ms each)\n",
      r.wall_time_s, r.iterations, 1e3 * r.wall_time_s / std::max(1, r.iterations),
      r.jacobian_evaluations, 1e3 * r.jacobian_time_s / std::max(1, r.jacobian_evaluations));
  std::printf(
      "  simulation: residuals %.3f s (%d evaluations), Jacobians %.3f s; linear algebra %.3f "
      "s\n",
      r.residual_time_s, r.residual_evaluations, r.jacobian_time_s, r.linear_solver_time_s);
  std::printf("  reduced chi-square %.3f (dof %d)\n", r.reduced_chi_square, r.dof);
  for (const auto& a : r.aero)
    std::printf("  %-26s %12.6g +- %.3g\n", a.name.c_str(), a.value, a.sigma);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace aerofit;
  bool with_numeric = false;
  double jacobian_rtol = estimation::FitOptions{}.jacobian_relative_tolerance;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--numeric") == 0) {
      with_numeric = true;
    } else if (std::strcmp(argv[i], "--jacobian-rtol") == 0 && i + 1 < argc) {
      jacobian_rtol = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: fit_bench [--numeric] [--jacobian-rtol R]\n");
      return 2;
    }
  }
  const auto truth = testing::CapsuleModel();
  std::mt19937 rng(2026);
  std::vector<estimation::ShotMeasurements> shots;
  const double at[5] = {6, 8, 10, 12, 14}, phi[5] = {0, 60, 120, 200, 300},
               p[5] = {0, 5, 10, -5, 20};
  for (int s = 0; s < 5; ++s) {
    testing::ShotSpec spec;
    spec.alpha_t_deg = at[s];
    spec.phi_alpha_t_deg = phi[s];
    spec.p_rad_s = p[s];
    testing::Noise noise{0.5e-3, 0.1 * M_PI / 180, true};
    shots.push_back(testing::MakeShot(std::to_string(s + 1), truth, spec, noise, &rng));
  }
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<estimation::FreeCoefficient> free;
  auto add = [&](estimation::CurveId id, std::vector<int> terms) {
    estimation::FreeCoefficient f{id, terms, {}, {}, {}};
    for (int t : terms) {
      f.initial.push_back(estimation::CurveOf(truth.aero, id).coefficients[t] * 1.4);
      f.lower.push_back(-inf);
      f.upper.push_back(inf);
    }
    free.push_back(f);
  };
  add(estimation::CurveId::kCAT, {0});
  add(estimation::CurveId::kCNT, {1});
  add(estimation::CurveId::kCm0T, {1});
  add(estimation::CurveId::kCmqPlusAlphaDot, {0, 2});

  for (int pass = 0; pass < (with_numeric ? 2 : 1); ++pass) {
    estimation::FitOptions o;
    o.tie_yaw_to_pitch = true;
    o.numeric_jacobian = pass == 1;
    o.jacobian_relative_tolerance = jacobian_rtol;
    o.progress = std::getenv("AEROFIT_PROGRESS") != nullptr;
    const auto r = estimation::FitRange(shots, truth.aero, free, o);
    char label[120];
    std::snprintf(label, sizeof label,
                  "synthetic 5-shot fit, %s Jacobian (Jet integration rtol %.1e)",
                  pass ? "finite-difference" : "autodiff",
                  std::max(jacobian_rtol, o.integration.relative_tolerance));
    PrintFit(label, r);
  }

  const std::string case_path = AEROFIT_SOURCE_DIR "/cases/capsule_range/capsule_range.yaml";
  const auto start = std::chrono::steady_clock::now();
  const jobs::FitRun run = jobs::FitCaseAt(case_path);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  PrintFit("default case (cases/capsule_range) through jobs::FitCaseAt", run.result);
  std::printf("  whole job (read, fit, fly every shot): %.3f s\n", wall_s);
  return 0;
}

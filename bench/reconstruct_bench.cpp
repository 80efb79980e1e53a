// Flight reconstruction, timed (a timed command, not a unit test): the synthetic
// entry capsule of tests/flight_data.hpp flown for 20, 40 and 60 s (or up to
// MAX_SECONDS in steps of 20 s), IMU at RATE Hz (gyros and accelerometers with
// biases and noise) and 1 Hz position fixes; estimated: C_A_T and C_m(q+alpha_dot)
// at every Mach node (8 + 8, regularised), gyro and accelerometer biases, the
// segment states (one segment per SEGMENT_S seconds, 3 as cases/capsule_descent:
// with 10 s segments the 60 s flight ends at its iteration limit). Prints the wall
// time and its split (Jacobians, residuals, linear solver, covariance) and how it
// grows with the flight's length. A flight that did not converge prints why, and
// no time.
//
// Run: build/bench/reconstruct_bench [MAX_SECONDS [THREADS [RATE [SEGMENT_S [FIRST
//        [ALT_M [GAMMA_DEG [STABLE_CMQ]]]]]]]]
//      (defaults 60, 0 = every core, 100, 3, 20: the flights FIRST, FIRST + 20, ... s;
//      the entry from ALT_M at GAMMA_DEG, 35 km at -25 deg; STABLE_CMQ: the
//      drogue-stabilised variant), e.g. `reconstruct_bench 300 2 200 3 300 35000 -25
//      -0.2`: 5 minutes at 200 Hz alone (docs/reconstruct.md, "Performance").
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "aerofit/estimation/flight/flight_fit.hpp"
#include "tests/flight_data.hpp"

int main(int argc, char** argv) {
  using namespace aerofit;
  const double max_s = argc > 1 ? std::atof(argv[1]) : 60.0;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 0;
  const double rate_hz = argc > 3 ? std::atof(argv[3]) : 100.0;
  const double segment_s = argc > 4 ? std::atof(argv[4]) : 3.0;
  const double first_s = argc > 5 ? std::atof(argv[5]) : 20.0;
  // The entry's start: 35 km at -25 deg by default (lofted starts fly longer, but the
  // capsule tumbles below Mach 0.8 before 300 s: see STABLE_CMQ).
  const double altitude_m = argc > 6 ? std::atof(argv[6]) : 35000.0;
  const double flight_path_deg = argc > 7 ? std::atof(argv[7]) : -25.0;
  // A drogue-stabilised variant (STABLE_CMQ, e.g. -0.2): C_m(q+alpha_dot) at every Mach
  // node below 2 set to it. The capsule's own damping is destabilising below Mach 1.6,
  // and a long flight tumbles there (alpha_T past 100 deg) before it lands.
  const bool stable = argc > 8;
  const double stable_cmq = stable ? std::atof(argv[8]) : 0.0;
  auto truth = testing::EntryCapsule();
  if (stable) {
    auto& cmq = truth.aero.c_m_q_plus_alpha_dot;
    for (std::size_t k = 0; k < cmq.values.size(); ++k)
      if (cmq.nodes[k] < 2.0) cmq.values[k] = stable_cmq;
    truth.aero.c_n_r_minus_beta_dot = cmq;
  }
  std::printf("threads %d (0: every core), IMU %.0f Hz, segments of %.0f s\n", threads, rate_hz,
              segment_s);
  for (double duration = first_s; duration <= max_s + 1e-9; duration += 20.0) {
    std::mt19937 rng(42);
    testing::FlightSpec spec;
    spec.duration_s = duration;
    spec.imu_rate_hz = rate_hz;
    spec.altitude_m = altitude_m;
    spec.flight_path_deg = flight_path_deg;
    const auto flight = testing::MakeFlight(truth, spec, &rng);
    std::vector<estimation::FreeCoefficient> free;
    for (auto id : {estimation::CurveId::kCAT, estimation::CurveId::kCmqPlusAlphaDot}) {
      estimation::FreeCoefficient f{id, {0, 1, 2, 3, 4, 5, 6, 7}, {}, {}, {}};
      for (int k = 0; k < 8; ++k) {
        f.initial.push_back(estimation::CurveOf(truth.aero, id).values[k] * 1.2);
        f.lower.push_back(-INFINITY);
        f.upper.push_back(INFINITY);
      }
      free.push_back(f);
    }
    estimation::ReconstructOptions o;
    o.segments = std::max(1, static_cast<int>(duration / segment_s + 0.5));
    o.threads = threads;
    o.gyro_bias = o.accel_bias = true;
    o.tie_yaw_to_pitch = true;
    o.regularisation_weight = 1.0;
    o.progress = std::getenv("AEROFIT_PROGRESS") != nullptr;
    const auto r = estimation::Reconstruct({flight}, truth.aero, free, o);
    const auto& tr = r.trajectories[0];
    std::printf(
        "%4.0f s flight (Mach %.2f to %.2f), %zu samples, %d measured values, %d segments: %s\n",
        duration, tr.front().mach, tr.back().mach, flight.samples.size(), r.measurements,
        o.segments, r.converged ? "converged" : r.termination.c_str());
    if (!r.converged) {
      // A time to a point that is not the optimum is no result (issue 13, item 6).
      std::printf(
          "  not converged after %d iterations (reduced chi-square %.3f): no time reported\n",
          r.iterations, r.reduced_chi_square);
      continue;
    }
    std::printf(
        "  wall %.2f s: Jacobians %.2f s (%d, %.0f ms each), residuals %.2f s (%d), linear solver "
        "%.2f s, covariance %.2f s; %d iterations; reduced chi-square %.3f\n",
        r.wall_time_s, r.jacobian_time_s, r.jacobian_evaluations,
        1e3 * r.jacobian_time_s / std::max(1, r.jacobian_evaluations), r.residual_time_s,
        r.residual_evaluations, r.linear_solver_time_s, r.covariance_time_s, r.iterations,
        r.reduced_chi_square);
  }
  return 0;
}

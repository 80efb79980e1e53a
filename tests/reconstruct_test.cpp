// Flight reconstruction (estimation::Reconstruct) on synthetic flights of an entry
// capsule (tests/flight_data.hpp: a separate integrator, accelerometer from finite
// differences of the velocity): truth recovery within 3 sigma, multiple shooting
// against single shooting from the same far-off start, and Mach-table nodes the
// flight never reaches reported as undetermined, or as held by the regularisation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "estimation/flight_fit.hpp"
#include "tests/flight_data.hpp"

namespace aerofit {
namespace {

using estimation::CurveId;
using estimation::FreeCoefficient;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Free: C_A_T and C_m(q+alpha_dot) at the Mach nodes `nodes` (indices into the
// table), started `factor` times the truth.
std::vector<FreeCoefficient> Free(const dynamics::AeroDatabase<double>& truth,
                                  const std::vector<int>& nodes, double factor) {
  std::vector<FreeCoefficient> free;
  for (CurveId id : {CurveId::kCAT, CurveId::kCmqPlusAlphaDot}) {
    FreeCoefficient f{id, nodes, {}, {}, {}};
    for (int k : nodes) {
      f.initial.push_back(estimation::CurveOf(truth, id).values[k] * factor);
      f.lower.push_back(-kInf);
      f.upper.push_back(kInf);
    }
    free.push_back(f);
  }
  return free;
}

estimation::ReconstructOptions Options() {
  estimation::ReconstructOptions o;
  o.segments = 4;
  o.gyro_bias = o.accel_bias = true;
  o.tie_yaw_to_pitch = true;
  o.progress = std::getenv("AEROFIT_PROGRESS") != nullptr;
  return o;
}

TEST(Reconstruct, RecoversCoefficientsBiasesWithinThreeSigma) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(1);
  testing::FlightSpec spec;
  const auto flight = testing::MakeFlight(truth, spec, &rng);
  // The flight spans Mach 3.24 to 1.86: nodes 4 (2.4) .. 7 (3.6) are well inside.
  const auto free = Free(truth.aero, {4, 5, 6, 7}, 1.3);
  const auto r = estimation::Reconstruct({flight}, truth.aero, free, Options());
  ASSERT_TRUE(r.converged) << r.termination;
  EXPECT_NEAR(r.reduced_chi_square, 1.0, 0.1);
  for (std::size_t f = 0, p = 0; f < free.size(); ++f)
    for (std::size_t k = 0; k < free[f].terms.size(); ++k, ++p) {
      const double t = estimation::CurveOf(truth.aero, free[f].curve).values[free[f].terms[k]];
      const auto& e = r.aero[p];
      if (!e.determined) continue;  // a node beyond the flight (checked below)
      EXPECT_LT(std::abs(e.value - t), 3 * e.sigma)
          << e.name << " " << e.value << " +- " << e.sigma;
    }
  // The best-estimate trajectory with its 1-sigma: the truth's altitude and speed
  // within 3 sigma at (nearly) every sample. (The errors are correlated along the
  // flight, so this is one realisation, not a coverage rate; 90 % allows for it.)
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;
  for (const auto& pt : r.trajectories[0]) plan.times_s.push_back(pt.t_s);
  plan.t_end_s = plan.times_s.back();
  dynamics::SimulationSettings ss;
  ss.integrator = dynamics::IntegratorKind::kDormandPrince;
  ss.relative_tolerance = 1e-12;
  ss.absolute_tolerance = 1e-12;
  ss.max_steps = 10000000;
  const auto true_traj = dynamics::Simulate(truth, 0.0, testing::EntryState(), plan, ss);
  int inside_h = 0, inside_v = 0, n = 0;
  std::size_t k = 0;
  for (const auto& smp : true_traj.samples) {
    if (smp.kind != dynamics::SampleKind::kTime) continue;
    const auto& pt = r.trajectories[0][k++];
    ASSERT_TRUE(std::isfinite(pt.altitude_sigma_m) && pt.altitude_sigma_m > 0);
    ASSERT_TRUE(std::isfinite(pt.speed_sigma_m_s) && pt.speed_sigma_m_s > 0);
    inside_h += std::abs(pt.altitude_m + smp.x[2]) < 3 * pt.altitude_sigma_m;
    inside_v +=
        std::abs(pt.x.segment<3>(3).norm() - smp.x.segment<3>(3).norm()) < 3 * pt.speed_sigma_m_s;
    ++n;
  }
  std::printf(
      "truth within 3 sigma: altitude %d of %d, speed %d of %d (sigma at the end %.2f m, %.3f "
      "m/s)\n",
      inside_h, n, inside_v, n, r.trajectories[0].back().altitude_sigma_m,
      r.trajectories[0].back().speed_sigma_m_s);
  EXPECT_GE(inside_h, 0.9 * n);
  EXPECT_GE(inside_v, 0.9 * n);

  const auto& fe = r.flights[0];
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(std::abs(fe.gyro_bias_rad_s[a] - spec.gyro_bias_rad_s[a]), 3 * fe.gyro_bias_sigma[a]);
    EXPECT_LT(std::abs(fe.accel_bias_m_s2[a] - spec.accel_bias_m_s2[a]),
              3 * fe.accel_bias_sigma[a]);
  }
}

// The best-estimate trajectory is flown segment by segment on every thread: joined in
// time order, it is the one-thread trajectory (to the rounding by which Ceres' sums of
// the segments' costs differ with the threads: 1e-9 relative, far below a sigma).
TEST(Reconstruct, TrajectoryIsTheSameOnOneAndTwoThreads) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(3);
  testing::FlightSpec spec;
  const auto flight = testing::MakeFlight(truth, spec, &rng);
  const auto free = Free(truth.aero, {4, 5, 6, 7}, 1.2);
  estimation::ReconstructOptions o = Options();
  o.threads = 1;
  const auto one = estimation::Reconstruct({flight}, truth.aero, free, o);
  o.threads = 2;
  const auto two = estimation::Reconstruct({flight}, truth.aero, free, o);
  ASSERT_TRUE(one.converged && two.converged);
  ASSERT_EQ(one.trajectories[0].size(), flight.samples.size());
  ASSERT_EQ(two.trajectories[0].size(), one.trajectories[0].size());
  auto close = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::abs(a) + 1e-12; };
  for (std::size_t i = 0; i < one.trajectories[0].size(); ++i) {
    const auto& a = one.trajectories[0][i];
    const auto& b = two.trajectories[0][i];
    ASSERT_EQ(a.t_s, flight.samples[i].t_s);
    ASSERT_EQ(b.t_s, a.t_s);
    EXPECT_TRUE(close(a.altitude_m, b.altitude_m)) << i;
    EXPECT_TRUE(close(a.airspeed_m_s, b.airspeed_m_s)) << i;
    EXPECT_TRUE(close(a.altitude_sigma_m, b.altitude_sigma_m)) << i;
    EXPECT_TRUE(close(a.alpha_total_sigma_rad, b.alpha_total_sigma_rad)) << i;
  }
}

// The measurement model (estimation/flight_outputs.hpp) against the independent
// synthetic data: started at the truth (state and database), every channel's
// normalised residual RMS is 1 within its sampling spread (sqrt(1/(2n)) <= 0.02 for
// the IMU's 1000 samples, 0.13 for the 21 position fixes; bounds at ~4 spreads).
TEST(Reconstruct, MeasurementModelMatchesIndependentDataAtTruth) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(1);
  testing::FlightSpec spec;
  const auto flight = testing::MakeFlight(truth, spec, &rng);
  auto o = Options();
  o.has_initial_guess = true;
  o.initial_guess = testing::EntryState();
  o.segment_states_from_data = false;  // segments on the truth trajectory
  o.max_iterations = 1;
  const auto r = estimation::Reconstruct({flight}, truth.aero, Free(truth.aero, {4, 5}, 1.0), o);
  for (int c = 0; c < estimation::kFlightChannels; ++c) {
    const auto& st = r.statistics[0][c];
    if (st.count == 0) continue;
    const double bound = c < 3 ? 0.5 : 0.1;
    EXPECT_NEAR(st.rms_normalized, 1.0, bound) << estimation::kFlightChannelSiNames[c];
  }
}

// The same data and the same far-off start (attitude 25 deg off, velocity 8 % off,
// rates off, coefficients 30 % off): single shooting integrates 50 pitch cycles
// from the wrong state and locks onto a wrong phase; multiple shooting restarts
// each segment from the data (position fixes, integrated gyros) and converges.
TEST(Reconstruct, MultipleShootingConvergesWhereSingleShootingFails) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(2);
  testing::FlightSpec spec;
  const auto flight = testing::MakeFlight(truth, spec, &rng);
  const auto free = Free(truth.aero, {4, 5, 6, 7}, 1.3);
  auto start = testing::EntryState();
  start.segment<3>(3) *= 1.08;
  start[7] += 0.05;
  start[8] -= 0.05;
  const Eigen::Vector4d e = start.segment<4>(9);
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(25 * M_PI / 180, Eigen::Vector3d(0, 1, 0)).toRotationMatrix();
  start.segment<4>(9) = dynamics::QuaternionFromBodyToPlanet<double>(
      Eigen::Matrix3d(dynamics::BodyToPlanetFromQuaternion<double>(e) * tilt));
  auto o = Options();
  o.has_initial_guess = true;
  o.initial_guess = start;
  const auto multiple = estimation::Reconstruct({flight}, truth.aero, free, o);
  o.segments = 1;
  const auto single = estimation::Reconstruct({flight}, truth.aero, free, o);
  std::printf("multiple: %s, reduced chi-square %.3f; single: %s, reduced chi-square %.3g\n",
              multiple.termination.c_str(), multiple.reduced_chi_square, single.termination.c_str(),
              single.reduced_chi_square);
  EXPECT_TRUE(multiple.converged);
  EXPECT_LT(multiple.reduced_chi_square, 1.2);
  EXPECT_FALSE(single.converged && single.reduced_chi_square < 2.0);
}

// C_A_T and C_m(q+alpha_dot) free at every Mach node, the flight covering only
// Mach 3.24 to 1.86: the node at Mach 0.8 influences nothing the data see (C1
// Hermite: a node moves the curve between its neighbours, and through their slope
// estimates one interval further, so the 1.2 node still reaches 1.6-2.0) and is
// named undetermined; with the smoothness regularisation it is held by it, and said so.
TEST(Reconstruct, MachNodesBeyondTheFlightAreUndeterminedOrHeldByRegularisation) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(3);
  testing::FlightSpec spec;
  const auto flight = testing::MakeFlight(truth, spec, &rng);
  const auto free = Free(truth.aero, {0, 1, 2, 3, 4, 5, 6, 7}, 1.2);
  auto o = Options();
  const auto plain = estimation::Reconstruct({flight}, truth.aero, free, o);
  ASSERT_TRUE(plain.converged) << plain.termination;
  std::printf("Mach %.3f to %.3f; undetermined:", plain.trajectories[0].front().mach,
              plain.trajectories[0].back().mach);
  for (const auto& n : plain.undetermined) std::printf(" %s", n.c_str());
  std::printf("\n");
  auto named = [](const std::vector<std::string>& v, const std::string& n) {
    return std::find(v.begin(), v.end(), n) != v.end();
  };
  for (const char* c : {"C_A_T", "C_m_q_plus_alpha_dot"})
    for (int k : {0}) {
      const std::string n = std::string(c) + "[" + std::to_string(k) + "]";
      EXPECT_TRUE(named(plain.undetermined, n)) << n;
    }
  for (const char* n : {"C_A_T[1]", "C_A_T[5]", "C_A_T[6]"})
    EXPECT_FALSE(named(plain.undetermined, n)) << n;
  o.regularisation_weight = 1.0;
  const auto smooth = estimation::Reconstruct({flight}, truth.aero, free, o);
  ASSERT_TRUE(smooth.converged) << smooth.termination;
  for (const char* n : {"C_A_T[0]", "C_m_q_plus_alpha_dot[0]"}) {
    EXPECT_FALSE(named(smooth.undetermined, n)) << n;
    EXPECT_TRUE(named(smooth.held_by_regularisation, n)) << n;
  }
}

// The static port's position error K from a synthetic flight. The pressure samples
// are made by a separate path: US 1976's closed-form pressure (Us1976State) at the
// true trajectory's altitude, the Mach of the true airspeed over US 1976's speed of
// sound, and the impact pressure by the general Rayleigh pitot formula written out
// here (not the estimator's reduced constant), K = 0.02 and 3 Pa white noise at
// 10 Hz. The 1 Hz position fixes after the first are GNSS fixes 0.15 s late: the
// true position at t - 0.15 s from a second integration (not the estimator's
// first-order x - L v, whose error L^2 |dV/dt| / 2 is 0.2 m beside 5 m of noise).
// The reconstruction, K and the latency free from 0 (the aero held at the truth,
// the biases free), recovers both within 3 sigma, each sigma below a tenth of its
// truth (at Mach 3 and 30 km, q_c = 13 p: K q_c is 150 Pa against 3 Pa of noise; a
// latency moves a fix by 1000 m/s x 0.15 s = 150 m against 5 m).
TEST(Reconstruct, RecoversStaticSourceKAndGnssLatencyWithinThreeSigma) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(5);
  testing::FlightSpec spec;
  spec.duration_s = 10.0;
  auto flight = testing::MakeFlight(truth, spec, &rng);
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;
  for (const auto& s : flight.samples) plan.times_s.push_back(s.t_s);
  plan.t_end_s = plan.times_s.back();
  dynamics::SimulationSettings ss;
  ss.integrator = dynamics::IntegratorKind::kDormandPrince;
  ss.relative_tolerance = 1e-12;
  ss.absolute_tolerance = 1e-12;
  ss.max_steps = 10000000;
  const auto traj = dynamics::Simulate(truth, 0.0, testing::EntryState(), plan, ss);
  const double k_true = 0.02, noise_pa = 3.0, gamma = 1.4;
  std::normal_distribution<double> n01(0.0, 1.0);
  std::size_t i = 0;
  for (const auto& smp : traj.samples) {
    if (smp.kind != dynamics::SampleKind::kTime) continue;
    const std::size_t k = i++;
    if (k % 5 != 0) continue;  // 10 Hz of the 50 Hz IMU
    double p = 0, temperature = 0;
    truth.atmosphere.Us1976State(-smp.x[2], &p, &temperature);
    const double mach =
        smp.x.segment<3>(3).norm() / truth.atmosphere.Evaluate(-smp.x[2]).speed_of_sound_m_s;
    const double m2 = mach * mach;
    const double pitot =
        mach <= 1.0 ? std::pow(1 + (gamma - 1) / 2 * m2, gamma / (gamma - 1))
                    : std::pow((gamma + 1) * (gamma + 1) * m2 / (4 * gamma * m2 - 2 * (gamma - 1)),
                               gamma / (gamma - 1)) *
                          (1 - gamma + 2 * gamma * m2) / (gamma + 1);
    auto& m = flight.samples[k];
    using enum dynamics::FlightChannel;
    m.present[kFlightStaticPressure] = true;
    m.sigma[kFlightStaticPressure] = noise_pa;
    m.value[kFlightStaticPressure] = p + k_true * p * (pitot - 1) + noise_pa * n01(rng);
  }
  ASSERT_EQ(i, flight.samples.size());
  const double latency_true = 0.15;
  dynamics::OutputPlan late;
  late.stop_at_ground = false;
  std::vector<std::size_t> fix_samples;
  for (std::size_t k = 1; k < flight.samples.size(); ++k)
    if (flight.samples[k].present[dynamics::kFlightX]) {
      late.times_s.push_back(flight.samples[k].t_s - latency_true);
      fix_samples.push_back(k);
    }
  late.t_end_s = late.times_s.back();
  const auto late_traj = dynamics::Simulate(truth, 0.0, testing::EntryState(), late, ss);
  std::size_t j = 0;
  for (const auto& smp : late_traj.samples) {
    if (smp.kind != dynamics::SampleKind::kTime) continue;
    auto& m = flight.samples[fix_samples.at(j++)];
    for (int a = 0; a < 3; ++a) {
      m.present[dynamics::kFlightX + a] = false;
      m.present[dynamics::kFlightGnssNorth + a] = true;
      m.sigma[dynamics::kFlightGnssNorth + a] = spec.position_noise_m;
      m.value[dynamics::kFlightGnssNorth + a] = smp.x[a] + spec.position_noise_m * n01(rng);
    }
  }
  ASSERT_EQ(j, fix_samples.size());
  ASSERT_GE(j, 9u);
  auto o = Options();
  o.static_k_free = true;
  o.static_k_initial = {0.0};
  o.gnss_latency_free = true;
  const auto r = estimation::Reconstruct({flight}, truth.aero, {}, o);
  ASSERT_TRUE(r.converged) << r.termination;
  const auto& fe = r.flights[0];
  ASSERT_EQ(fe.static_k.size(), 1u);
  std::printf("K = %.6f +- %.2g (truth %.3f), reduced chi-square %.3f\n", fe.static_k[0],
              fe.static_k_sigma[0], k_true, r.reduced_chi_square);
  ASSERT_TRUE(std::isfinite(fe.static_k_sigma[0]) && fe.static_k_sigma[0] > 0);
  EXPECT_LT(std::abs(fe.static_k[0] - k_true), 3 * fe.static_k_sigma[0]);
  EXPECT_LT(fe.static_k_sigma[0], 0.1 * k_true);
  std::printf("GNSS latency = %.5f +- %.2g s (truth %.2f)\n", fe.gnss_latency_s,
              fe.gnss_latency_sigma_s, latency_true);
  ASSERT_TRUE(std::isfinite(fe.gnss_latency_sigma_s) && fe.gnss_latency_sigma_s > 0);
  EXPECT_LT(std::abs(fe.gnss_latency_s - latency_true), 3 * fe.gnss_latency_sigma_s);
  EXPECT_LT(fe.gnss_latency_sigma_s, 0.1 * latency_true);
  EXPECT_NEAR(r.reduced_chi_square, 1.0, 0.15);
  const auto& st = r.statistics[0][dynamics::kFlightStaticPressure];
  EXPECT_EQ(st.count, static_cast<int>((flight.samples.size() + 4) / 5));
}

}  // namespace
}  // namespace aerofit

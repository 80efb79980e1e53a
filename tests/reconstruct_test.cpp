// Flight reconstruction (estimation::Reconstruct) on synthetic flights of an entry
// capsule (tests/flight_data.hpp: a separate integrator, accelerometer from finite
// differences of the velocity; tests/imu_flight_data.hpp: the same for an IMU mounted
// rotated, off the centre of mass, with scale factors and time offsets): truth
// recovery within 3 sigma, multiple shooting
// against single shooting from the same far-off start, and Mach-table nodes the
// flight never reaches reported as undetermined, or as held by the regularisation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "estimation/flight_fit.hpp"
#include "tests/flight_data.hpp"
#include "tests/imu_flight_data.hpp"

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

// --- the IMU as mounted (estimation/imu_model.hpp) -----------------------------------

// The flight computer of Hedy: its -Y axis to the nose (body x = -Y_sensor), X to
// the right, Z down; 0.35 m ahead of the centre of mass and a little off the axis.
testing::MountedImu HedyImu() {
  testing::MountedImu imu;
  imu.body_from_sensor << 0, -1, 0,  //
      1, 0, 0,                       //
      0, 0, 1;
  imu.lever_arm_body_m = Eigen::Vector3d(0.35, 0.04, -0.05);
  return imu;
}

estimation::ImuModel ImuOptions(const testing::MountedImu& m) {
  estimation::ImuModel imu;
  imu.body_from_sensor = m.body_from_sensor;
  imu.lever_arm_body_m = m.lever_arm_body_m;
  return imu;
}

// The mounted IMU's model (sensor axes, the lever arm, the time offsets to first
// order) against data made apart from it (exact time shifts, the sensor point's
// acceleration by differences of its velocity), started at the truth: every channel's
// normalised residual RMS is 1 within its sampling spread, as for the ideal IMU
// above. The time offsets (2 and 5 ms) are held at the truth: their first-order
// error dt^2 |y''| / 2 adds in quadrature to the noise, so an RMS of 1 within 0.1
// bounds it (and any other model error) below 0.45 sigma.
// Without the lever arm (held at 0) the accelerometer misses omega x (omega x r) and
// omega_dot x r: its RMS is then several sigmas.
TEST(Reconstruct, MountedImuModelMatchesIndependentDataAtTruth) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(4);
  testing::FlightSpec spec;
  spec.duration_s = 10.0;
  testing::MountedImu mounted = HedyImu();
  mounted.gyro_time_offset_s = 0.002;
  mounted.accel_time_offset_s = 0.005;
  const auto flight = testing::MakeMountedImuFlight(truth, spec, mounted, &rng);
  auto o = Options();
  o.imu = ImuOptions(mounted);
  o.imu.gyro_time_offset.value_s = mounted.gyro_time_offset_s;
  o.imu.accel_time_offset.value_s = mounted.accel_time_offset_s;
  o.has_initial_guess = true;
  o.initial_guess = testing::EntryState();
  o.segment_states_from_data = false;  // segments on the truth trajectory
  o.max_iterations = 1;
  const auto free = Free(truth.aero, {5, 6}, 1.0);
  const auto r = estimation::Reconstruct({flight}, truth.aero, free, o);
  for (int c = 0; c < estimation::kFlightChannels; ++c) {
    const auto& st = r.statistics[0][c];
    if (st.count == 0) continue;
    const double bound = c < 3 ? 0.5 : 0.1;
    EXPECT_NEAR(st.rms_normalized, 1.0, bound) << estimation::kFlightChannelSiNames[c];
  }
  o.imu.lever_arm_body_m.setZero();
  const auto no_arm = estimation::Reconstruct({flight}, truth.aero, free, o);
  double worst = 0;
  for (int c = estimation::kFlightAx; c <= estimation::kFlightAz; ++c)
    worst = std::max(worst, no_arm.statistics[0][c].rms_normalized);
  std::printf("accelerometer RMS without the lever arm: %.2f sigma\n", worst);
  EXPECT_GT(worst, 2.0);
}

// A flight with the Hedy mounting, a lever arm (held, known), gyro and accelerometer
// scale factors of 1-2 %, and time offsets of 2 and 5 ms: the scale factors, the
// time offsets, the biases and the aero nodes are each recovered within 3 sigma (26
// estimates: over the seeds 5 to 8, one of the 104 was at 3.2 sigma, as 0.27 % per
// estimate expects; this is seed 6). Both offsets free, their common part (the IMU
// against the 1 Hz position fixes) is known to ~5 ms only, their difference far
// better: with the accelerometer's held at its known value, the gyros' offset is
// recovered to a fraction of a millisecond.
TEST(Reconstruct, RecoversImuScaleFactorsAndTimeOffsetsWithinThreeSigma) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(6);
  testing::FlightSpec spec;
  testing::MountedImu mounted = HedyImu();
  mounted.gyro_scale = Eigen::Vector3d(0.02, -0.015, 0.01);
  mounted.accel_scale = Eigen::Vector3d(-0.01, 0.02, 0.015);
  mounted.gyro_time_offset_s = 0.002;
  mounted.accel_time_offset_s = 0.005;
  const auto flight = testing::MakeMountedImuFlight(truth, spec, mounted, &rng);
  const auto free = Free(truth.aero, {4, 5, 6, 7}, 1.1);
  auto o = Options();
  o.imu = ImuOptions(mounted);
  o.imu.gyro_scale_free = o.imu.accel_scale_free = true;
  o.imu.gyro_time_offset.free = o.imu.accel_time_offset.free = true;
  const auto r = estimation::Reconstruct({flight}, truth.aero, free, o);
  ASSERT_TRUE(r.converged) << r.termination;
  EXPECT_NEAR(r.reduced_chi_square, 1.0, 0.1);
  EXPECT_TRUE(r.undetermined.empty()) << r.undetermined.front();
  const auto& fe = r.flights[0];
  auto within = [](const char* name, double value, double sigma, double t) {
    std::printf("  %-22s %12.6g +- %-10.3g truth %-10.6g (%.2f sigma)\n", name, value, sigma, t,
                (value - t) / sigma);
    EXPECT_TRUE(std::isfinite(sigma) && sigma > 0) << name;
    EXPECT_LT(std::abs(value - t), 3 * sigma) << name;
  };
  const char* const g[3] = {"gyro scale p", "gyro scale q", "gyro scale r"};
  const char* const a[3] = {"accel scale x", "accel scale y", "accel scale z"};
  for (int i = 0; i < 3; ++i) {
    within(g[i], fe.gyro_scale[i], fe.gyro_scale_sigma[i], mounted.gyro_scale[i]);
    within(a[i], fe.accel_scale[i], fe.accel_scale_sigma[i], mounted.accel_scale[i]);
    within("gyro bias", fe.gyro_bias_rad_s[i], fe.gyro_bias_sigma[i], spec.gyro_bias_rad_s[i]);
    within("accel bias", fe.accel_bias_m_s2[i], fe.accel_bias_sigma[i], spec.accel_bias_m_s2[i]);
  }
  within("gyro time offset_s", fe.gyro_time_offset_s, fe.gyro_time_offset_sigma_s,
         mounted.gyro_time_offset_s);
  within("accel time offset_s", fe.accel_time_offset_s, fe.accel_time_offset_sigma_s,
         mounted.accel_time_offset_s);
  for (std::size_t f = 0, p = 0; f < free.size(); ++f)
    for (std::size_t k = 0; k < free[f].terms.size(); ++k, ++p) {
      const double t = estimation::CurveOf(truth.aero, free[f].curve).values[free[f].terms[k]];
      if (r.aero[p].determined) within(r.aero[p].name.c_str(), r.aero[p].value, r.aero[p].sigma, t);
    }
  o.imu.accel_time_offset = {false, mounted.accel_time_offset_s};
  const auto held = estimation::Reconstruct({flight}, truth.aero, free, o);
  ASSERT_TRUE(held.converged) << held.termination;
  const auto& he = held.flights[0];
  within("gyro time offset_s", he.gyro_time_offset_s, he.gyro_time_offset_sigma_s,
         mounted.gyro_time_offset_s);
  EXPECT_LT(he.gyro_time_offset_sigma_s, 0.5e-3);
  EXPECT_EQ(he.accel_time_offset_s, mounted.accel_time_offset_s);  // held
  EXPECT_EQ(he.accel_time_offset_sigma_s, 0.0);
}

}  // namespace
}  // namespace aerofit

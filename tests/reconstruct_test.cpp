// Flight reconstruction (estimation::Reconstruct) on synthetic flights of an entry
// capsule (tests/flight_data.hpp: a separate integrator, accelerometer from finite
// differences of the velocity; tests/imu_flight_data.hpp: the same for an IMU mounted
// rotated, off the centre of mass, with scale factors and time offsets): truth
// recovery within 3 sigma, multiple shooting
// against single shooting from the same far-off start, and Mach-table nodes the
// flight never reaches reported as undetermined, or as held by the regularisation;
// and the strapdown start's pieces (aerofit/estimation/flight/strapdown.hpp: the roll from the rest
// specific force, biases from rest samples, the rail phase, the integration's order
// on noise-free data) and its use: a rail launch's coast reconstructed from it on 20
// noise seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "aerofit/estimation/flight/flight_fit.hpp"
#include "aerofit/estimation/flight/strapdown.hpp"
#include "aerofit/jobs/reconstruct_job.hpp"
#include "estimation/flight/coloured_residuals.hpp"
#include "tests/flight_data.hpp"
#include "tests/imu_flight_data.hpp"

namespace aerofit {
namespace reconstruct_test {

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

// The measurement model (estimation/flight/flight_outputs.hpp) against the independent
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
  // Flown Mach 1.86-3.24: the nodes at 0.8, 1.2, 1.6 and 3.6 are outside it, whatever
  // the interpolation lets the data say about them, and are reported so; 2.0-3.2 not.
  auto outside = [&](const estimation::ReconstructResult& r, const std::string& n) {
    return !estimation::OutsideFlownRangeReason(r, n).empty();
  };
  for (const char* c : {"C_A_T", "C_m_q_plus_alpha_dot"}) {
    for (int k : {0, 1, 2, 7})
      EXPECT_TRUE(outside(plain, std::string(c) + "[" + std::to_string(k) + "]")) << c << k;
    for (int k : {3, 4, 5, 6})
      EXPECT_FALSE(outside(plain, std::string(c) + "[" + std::to_string(k) + "]")) << c << k;
  }
  EXPECT_NE(estimation::OutsideFlownRangeReason(plain, "C_A_T[0]").find("outside the flown range"),
            std::string::npos);
  o.regularisation_weight = 1.0;
  const auto smooth = estimation::Reconstruct({flight}, truth.aero, free, o);
  ASSERT_TRUE(smooth.converged) << smooth.termination;
  for (const char* n : {"C_A_T[0]", "C_m_q_plus_alpha_dot[0]"}) {
    EXPECT_FALSE(named(smooth.undetermined, n)) << n;
    EXPECT_TRUE(named(smooth.held_by_regularisation, n)) << n;
  }
}

// --- priors and holds (docs/reconstruct.md, "Priors and holds") ---------------------

namespace prior_tests {

// A 10 s flight, biases and states only (the truth's aero held): every case below is
// a few seconds. The stated sigmas are used as they are (sigmas_nominal false), so
// that a posterior 1-sigma compares with the prior's without the reduced chi-square.
estimation::ReconstructOptions BiasOptions() {
  estimation::ReconstructOptions o = Options();
  o.segments = 2;
  o.sigmas_nominal = false;
  return o;
}

estimation::FlightMeasurements TenSecondFlight(unsigned seed) {
  std::mt19937 rng(seed);
  testing::FlightSpec spec;
  spec.duration_s = 10.0;
  return testing::MakeFlight(testing::EntryCapsule(), spec, &rng);
}

const estimation::PriorOutcome* Outcome(const estimation::ReconstructResult& r,
                                        const std::string& name) {
  for (const auto& po : r.priors)
    if (po.name == name) return &po;
  return nullptr;
}

bool Lists(const std::vector<std::string>& list, const std::string& name) {
  return std::find(list.begin(), list.end(), name) != list.end();
}

}  // namespace prior_tests

// A prior 100 times wider than what the data give barely moves the estimate: the
// shift is (s_data/s_prior)^2 ~ 1e-4 of the prior's offset from the data's estimate
// (here ~1 data sigma), so 1e-2 data sigmas is a wide margin for the nonlinearity;
// the posterior sigma is the data's (ratio ~ 0.01) and labelled "data".
TEST(ReconstructPriors, WidePriorOnAWellDeterminedBiasBarelyMovesIt) {
  using namespace prior_tests;
  const auto truth = testing::EntryCapsule();
  const auto flight = TenSecondFlight(11);
  const auto base = estimation::Reconstruct({flight}, truth.aero, {}, BiasOptions());
  ASSERT_TRUE(base.converged) << base.termination;
  const double b_d = base.flights[0].gyro_bias_rad_s[1], s_d = base.flights[0].gyro_bias_sigma[1];
  auto o = BiasOptions();
  const double s_p = 100 * s_d;
  o.priors.push_back({"flight gyro bias q_rad_s", false, -1.5e-4, s_p});
  const auto r = estimation::Reconstruct({flight}, truth.aero, {}, o);
  ASSERT_TRUE(r.converged) << r.termination;
  const auto* po = Outcome(r, "flight gyro bias q_rad_s");
  ASSERT_NE(po, nullptr);
  std::printf("gyro q: data %.4g +- %.3g, with the prior %.4g +- %.3g (ratio %.4f, %s)\n", b_d, s_d,
              po->value, po->sigma, po->sigma_ratio, po->determined_by.c_str());
  EXPECT_NEAR(po->value, b_d, 1e-2 * s_d);
  EXPECT_EQ(po->value, r.flights[0].gyro_bias_rad_s[1]);
  EXPECT_NEAR(po->sigma, s_d, 1e-3 * s_d);  // 1/sqrt(1 + 1e-4): 5e-5 relative
  EXPECT_LT(po->sigma_ratio, 0.02);
  EXPECT_EQ(po->determined_by, "data");
  EXPECT_FALSE(Lists(r.held_by_prior, po->name));
  EXPECT_EQ(r.parameters, base.parameters);  // a prior is no parameter...
  EXPECT_EQ(r.dof, base.dof);                // ...and no data degree of freedom
}

// Linear-Gaussian: the data alone give an accelerometer bias b_d +- s_d; a prior
// b_p +- s_p on it combines as two Gaussians, 1/s^2 = 1/s_d^2 + 1/s_p^2 and
// b = s^2 (b_d/s_d^2 + b_p/s_p^2). With b_p = b_d + 2 s_d and s_p = s_d: b = b_d + s_d,
// s = s_d/sqrt(2). The bias enters the accelerometer residuals linearly and the
// trajectory only through the states' small shift (a 2-sigma move of one bias), so
// the combination holds to a few per cent of s_d.
TEST(ReconstructPriors, PosteriorIsTheGaussianCombinationOfDataAndPrior) {
  using namespace prior_tests;
  const auto truth = testing::EntryCapsule();
  const auto flight = TenSecondFlight(12);
  const auto base = estimation::Reconstruct({flight}, truth.aero, {}, BiasOptions());
  ASSERT_TRUE(base.converged) << base.termination;
  const double b_d = base.flights[0].accel_bias_m_s2[0], s_d = base.flights[0].accel_bias_sigma[0];
  const double b_p = b_d + 2 * s_d, s_p = s_d;
  auto o = BiasOptions();
  o.priors.push_back({"flight accel bias x_m_s2", false, b_p, s_p});
  const auto r = estimation::Reconstruct({flight}, truth.aero, {}, o);
  ASSERT_TRUE(r.converged) << r.termination;
  const auto* po = Outcome(r, "flight accel bias x_m_s2");
  ASSERT_NE(po, nullptr);
  const double s = 1 / std::sqrt(1 / (s_d * s_d) + 1 / (s_p * s_p));
  const double b = s * s * (b_d / (s_d * s_d) + b_p / (s_p * s_p));
  std::printf(
      "accel x: data %.6g +- %.3g, prior %.6g +- %.3g, posterior %.6g +- %.3g "
      "(analytic %.6g +- %.3g)\n",
      b_d, s_d, b_p, s_p, po->value, po->sigma, b, s);
  EXPECT_NEAR(po->value, b, 0.05 * s_d);
  EXPECT_NEAR(po->sigma, s, 0.02 * s);
  EXPECT_NEAR(po->sigma_ratio, 1 / std::sqrt(2.0), 0.02);
  EXPECT_EQ(po->determined_by, "data and prior");
}

// Without gyro channels the gyro biases enter no residual: the data alone cannot see
// them, so each is "held by its prior", at its prior's value with its prior's sigma
// (exactly: no data row depends on it). A held accelerometer bias and a held initial
// position stay at their values to the bit and leave the parameter count; a wide
// prior on the initial pitch angle (an Euler angle, no component of the state) is
// determined by the data.
TEST(ReconstructPriors, PriorsHoldWhatTheDataCannotSeeAndHoldsStayExactly) {
  using namespace prior_tests;
  const auto truth = testing::EntryCapsule();
  auto flight = TenSecondFlight(13);
  for (auto& smp : flight.samples)
    for (int c : {estimation::kFlightP, estimation::kFlightQ, estimation::kFlightR})
      smp.present[c] = false;
  auto o = BiasOptions();
  const double held_ax = 0.0123, held_x = 3.25;
  const char* const gyro[3] = {"flight gyro bias p_rad_s", "flight gyro bias q_rad_s",
                               "flight gyro bias r_rad_s"};
  for (int a = 0; a < 3; ++a) o.priors.push_back({gyro[a], false, 1e-3 * (a + 1), 2e-3});
  o.priors.push_back({"flight accel bias x_m_s2", true, held_ax, 0.0});
  o.priors.push_back({"flight initial x_m", true, held_x, 0.0});
  const double theta0 = (-25.0 + 4.0 * std::sqrt(0.75)) * M_PI / 180;  // EntryState's pitch
  o.priors.push_back({"flight initial theta_rad", false, theta0, 10 * M_PI / 180});
  const auto r = estimation::Reconstruct({flight}, truth.aero, {}, o);
  ASSERT_TRUE(r.converged) << r.termination;
  ASSERT_TRUE(r.usable) << r.covariance_not_computed;
  for (int a = 0; a < 3; ++a) {
    const auto* po = Outcome(r, gyro[a]);
    ASSERT_NE(po, nullptr);
    EXPECT_NEAR(po->value, 1e-3 * (a + 1), 1e-12);
    EXPECT_NEAR(po->sigma, 2e-3, 1e-6 * 2e-3);
    EXPECT_NEAR(po->sigma_ratio, 1.0, 1e-6);
    EXPECT_EQ(po->determined_by, "prior");
    EXPECT_TRUE(Lists(r.held_by_prior, gyro[a]));
    EXPECT_FALSE(Lists(r.undetermined, gyro[a]));
    EXPECT_NEAR(r.flights[0].gyro_bias_sigma[a], 2e-3, 1e-6 * 2e-3);
  }
  EXPECT_EQ(r.flights[0].accel_bias_m_s2[0], held_ax);
  EXPECT_EQ(r.flights[0].accel_bias_sigma[0], 0.0);
  EXPECT_EQ(r.flights[0].segment_states[0][0], held_x);
  EXPECT_TRUE(Lists(r.held, "flight accel bias x_m_s2"));
  EXPECT_TRUE(Lists(r.held, "flight initial x_m"));
  EXPECT_FALSE(Lists(r.undetermined, "flight accel bias x_m_s2"));
  // 12 initial-state + 3 gyro + 3 accelerometer parameters, less the 2 held.
  EXPECT_EQ(r.parameters, 12 + 3 + 3 - 2);
  const auto* theta = Outcome(r, "flight initial theta_rad");
  ASSERT_NE(theta, nullptr);
  std::printf("theta0: %.5f +- %.3g deg (prior %.5f +- 10), ratio %.4f\n",
              theta->value * 180 / M_PI, theta->sigma * 180 / M_PI, theta0 * 180 / M_PI,
              theta->sigma_ratio);
  EXPECT_EQ(theta->determined_by, "data");
  EXPECT_LT(theta->sigma_ratio, 0.1);
}

// A held free term (one component of its coefficient's block, on a SubsetManifold)
// stays at its value to the bit, is listed as held, not undetermined, and leaves the
// parameter count; its neighbour in the same block is still fitted, within 3 sigma
// of the truth.
TEST(ReconstructPriors, HeldTableNodeStaysWhileItsNeighbourIsFitted) {
  using namespace prior_tests;
  const auto truth = testing::EntryCapsule();
  const auto flight = TenSecondFlight(14);
  const auto free = Free(truth.aero, {6, 7}, 1.1);  // Mach 2.8 and 3.2: inside the flight
  auto o = BiasOptions();
  const double held = estimation::CurveOf(truth.aero, CurveId::kCAT).values[7] * 1.01;
  o.priors.push_back({free[0].Name(1), true, held, 0.0});
  const auto r = estimation::Reconstruct({flight}, truth.aero, free, o);
  ASSERT_TRUE(r.converged) << r.termination;
  EXPECT_EQ(r.aero[1].name, free[0].Name(1));
  EXPECT_EQ(r.aero[1].value, held);
  EXPECT_TRUE(Lists(r.held, free[0].Name(1)));
  EXPECT_FALSE(Lists(r.undetermined, free[0].Name(1)));
  const double t6 = estimation::CurveOf(truth.aero, CurveId::kCAT).values[6];
  EXPECT_NE(r.aero[0].value, free[0].initial[0]);
  EXPECT_LT(std::abs(r.aero[0].value - t6), 3 * r.aero[0].sigma + 0.01 * t6)
      << r.aero[0].value << " +- " << r.aero[0].sigma;  // + the held node's 1 % offset
  EXPECT_EQ(r.parameters, 4 + 12 + 3 + 3 - 1);
}

// ---- The strapdown start (aerofit/estimation/flight/strapdown.hpp) ----

// Attitude error angle between two Euler-parameter sets (rad).
double AngleBetween(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  const double c = std::min(1.0, std::abs(a.dot(b)));
  return 2.0 * std::acos(c);
}

// The roll from the rest specific force against hand-computed readings: at rest
// f_B = (g sin(theta), -g cos(theta) sin(phi), -g cos(theta) cos(phi)).
TEST(Strapdown, RollFromRestSpecificForceAgainstHandValues) {
  const double g = 9.80665, d = M_PI / 180;
  // theta 60 deg, phi 90 deg (right wing down): f_y = -g/2, f_z = 0.
  EXPECT_NEAR(estimation::RollFromRestSpecificForce(-g / 2, 0.0), 90 * d, 1e-15);
  // Wings level: all lateral gravity on -z.
  EXPECT_NEAR(estimation::RollFromRestSpecificForce(0.0, -g * 0.5), 0.0, 1e-15);
  // Upside down.
  EXPECT_NEAR(std::abs(estimation::RollFromRestSpecificForce(0.0, g * 0.5)), M_PI, 1e-15);
  // Hedy's rail (84 deg) rolled -30 deg: f_y = +g cos84 sin30 = 0.51254, f_z = -g cos84
  // cos30 = -0.88774 (hand values).
  EXPECT_NEAR(estimation::RollFromRestSpecificForce(0.512536, -0.887739), -30 * d, 1e-5);
  // And against the attitude itself: -g (third row of [T_BP]) of a rail attitude.
  estimation::StrapdownRail rail{84 * d, 184 * d, 11.0};
  const Eigen::Vector4d eps = estimation::RailAttitude(rail, 37 * d);
  const Eigen::Vector3d f_body =
      -dynamics::BodyToPlanetFromQuaternion<double>(eps).transpose() * Eigen::Vector3d(0, 0, g);
  EXPECT_NEAR(f_body[0], g * std::sin(84 * d), 1e-12);  // body x along the rail
  EXPECT_NEAR(estimation::RollFromRestSpecificForce(f_body[1], f_body[2]), 37 * d, 1e-12);
}

// Rest readings of a rail attitude with known biases and noise.
std::vector<estimation::FlightSample> RestSamples(const estimation::StrapdownRail& rail,
                                                  double roll_rad, const Eigen::Vector3d& bg,
                                                  const Eigen::Vector3d& ba, double gyro_noise,
                                                  double accel_noise, int n, double dt,
                                                  std::mt19937* rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double g = 9.80665;
  const Eigen::Vector3d f =
      -dynamics::BodyToPlanetFromQuaternion<double>(estimation::RailAttitude(rail, roll_rad))
           .transpose() *
      Eigen::Vector3d(0, 0, g);
  std::vector<estimation::FlightSample> out;
  for (int i = 0; i < n; ++i) {
    estimation::FlightSample s;
    s.t_s = -n * dt + i * dt;
    for (int a = 0; a < 3; ++a) {
      s.present[estimation::kFlightP + a] = s.present[estimation::kFlightAx + a] = true;
      s.value[estimation::kFlightP + a] = bg[a] + gyro_noise * n01(*rng);
      s.value[estimation::kFlightAx + a] = f[a] + ba[a] + accel_noise * n01(*rng);
      s.sigma[estimation::kFlightP + a] = gyro_noise;
      s.sigma[estimation::kFlightAx + a] = accel_noise;
    }
    out.push_back(s);
  }
  return out;
}

// Biases and roll from rest samples (1 s and 0.1 s at 100 Hz): each within 3.5
// of its own 1-sigma (the scatter over sqrt(n)); the accelerometer's lateral bias
// across the rest reading is not determined (its sigma NaN) and shifts the roll by
// exactly atan(b_t / (g cos(elevation))).
TEST(Strapdown, BiasesAndRollFromRestSamples) {
  const double d = M_PI / 180, g = 9.80665;
  const estimation::StrapdownRail rail{84 * d, 184 * d, 11.0};
  const double roll = 30 * d;
  const Eigen::Vector3d bg(0.022, -0.019, -0.006);  // Hedy's ~1 deg/s
  // Axial 0.15; laterally along the rest reading, -(sin(phi), cos(phi)) per unit.
  const double radial = 0.04;
  const Eigen::Vector3d ba(0.15, -radial * std::sin(roll), -radial * std::cos(roll));
  for (int n : {100, 10}) {
    std::mt19937 rng(7 + n);
    const auto rest = RestSamples(rail, roll, bg, ba, 0.003, 0.05, n, 0.01, &rng);
    estimation::StrapdownOptions o;
    o.rail = rail;
    const auto r = estimation::StrapdownFromRail(rest, g, o);
    ASSERT_EQ(r.rest_samples, n);  // no lift-off detected: all at rest
    for (int a = 0; a < 3; ++a)
      EXPECT_LT(std::abs(r.gyro_bias_rad_s[a] - bg[a]), 3.5 * r.gyro_bias_sigma_rad_s[a]) << n;
    EXPECT_LT(std::abs(r.accel_bias_m_s2[0] - ba[0]), 3.5 * r.accel_bias_sigma_m_s2[0]) << n;
    EXPECT_TRUE(std::isnan(r.accel_bias_sigma_m_s2[1]) && std::isnan(r.accel_bias_sigma_m_s2[2]));
    // The roll's 1-sigma: the lateral noise over sqrt(n), over g cos(elevation).
    const double roll_sigma = 0.05 / std::sqrt(n) / (g * std::cos(84 * d));
    ASSERT_TRUE(r.roll_determined);
    EXPECT_LT(std::abs(r.roll_rad - roll), 3.5 * roll_sigma) << n;
    // The radial bias: along the reading, to the same noise.
    const double est_radial = -(r.accel_bias_m_s2[1] * std::sin(r.roll_rad) +
                                r.accel_bias_m_s2[2] * std::cos(r.roll_rad));
    EXPECT_LT(std::abs(est_radial - radial), 3.5 * 0.05 / std::sqrt(n)) << n;
  }
  // A tangential bias b_t (across the reading) is the roll's: noise-free, the roll
  // moves by atan(b_t / (g cos(elevation))) and nothing shows it.
  std::mt19937 rng(1);
  const double b_t = 0.05;
  const Eigen::Vector3d tangential(0.0, b_t * std::cos(roll), -b_t * std::sin(roll));
  const auto rest = RestSamples(rail, roll, bg, tangential, 0.0, 0.0, 20, 0.01, &rng);
  estimation::StrapdownOptions o;
  o.rail = rail;
  const auto r = estimation::StrapdownFromRail(rest, g, o);
  const double lateral_g = g * std::cos(84 * d);
  EXPECT_NEAR(r.roll_rad, roll - std::atan(b_t / lateral_g), 1e-12);
  // What remains is the reading's magnitude excess, taken as a radial bias.
  EXPECT_NEAR(r.accel_bias_m_s2.norm(), std::hypot(lateral_g, b_t) - lateral_g, 1e-12);
}

// The rail phase: rest, then a constant thrust acceleration A along an L-long rail
// from t = 0 (lift-off detected): the vehicle leaves at t = sqrt(2 L / A) with
// sqrt(2 A L), moving along the rail, on the rail's attitude. Bounds: one step's
// velocity increment A dt (the trapezoid spreads the thrust's onset over the step
// before it, and the exit is seen at the first sample past the rail's end) and its
// time dt.
TEST(Strapdown, RailPhaseLeavesAtTheRailsEndAlongTheRail) {
  const double d = M_PI / 180, g = 9.80665, dt = 0.01, A = 60.0, L = 11.0;
  const estimation::StrapdownRail rail{84 * d, 184 * d, L};
  std::mt19937 rng(2);
  auto s = RestSamples(rail, 10 * d, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0, 0, 50, dt,
                       &rng);
  const auto rest = s.back();
  for (int i = 0; i < 150; ++i) {
    auto m = rest;
    m.t_s = i * dt;
    m.value[estimation::kFlightAx] += A;  // the lateral reading stays: the rail holds it
    s.push_back(m);
  }
  estimation::StrapdownOptions o;
  o.rail = rail;
  const auto r = estimation::StrapdownFromRail(s, g, o);
  EXPECT_EQ(r.rest_samples, 45);  // up to 0.05 s before the first thrust sample
  EXPECT_NEAR(r.rail_exit_s, std::sqrt(2 * L / A), dt);
  const auto x = r.StateAt(r.rail_exit_s);
  EXPECT_NEAR(x[3], std::sqrt(2 * A * L), A * dt);  // u: all along body x
  EXPECT_NEAR(std::hypot(x[4], x[5]), 0.0, 1e-9);
  // Along the rail, as far as the thrust took it by then (1/2 A t^2; the onset's
  // A dt / 2 over t, and A dt^2 / 4 of its own step).
  const Eigen::Vector3d u = rail.DirectionPlanet();
  const double t = r.rail_exit_s;
  EXPECT_NEAR((x.segment<3>(0) - x.segment<3>(0).dot(u) * u).norm(), 0.0, 1e-9);
  EXPECT_NEAR(x.segment<3>(0).dot(u), 0.5 * A * t * t, A * dt * t / 2 + A * dt * dt / 4 + 1e-9);
  EXPECT_LT(AngleBetween(x.segment<4>(9), estimation::RailAttitude(rail, 10 * d)), 1e-12);
}

// Noise-free synthetic IMU data (tests/flight_data.hpp: a separate integrator, the
// specific force from central differences) integrated from the true state at t = 0
// reproduce the simulated attitude, velocity and position. The scheme is second
// order (rates and specific force linear between the samples), so the errors fall
// 4-fold when the rate doubles (asserted 3 to 5) and stay under the trapezoid's
// bound T dt^2 / 12 max|y''| (y the rates for the attitude, the planet acceleration
// for the velocity; their second derivatives from the samples), with a factor 2 for
// the coupling of attitude error into velocity, and the velocity bound times T for
// the position.
TEST(Strapdown, NoiseFreeImuReproducesTheSimulatedFlight) {
  const auto truth = testing::EntryCapsule();
  std::array<double, 3> e_att{}, e_vel{}, e_pos{};
  const double duration = 10.0;
  int run = 0;
  for (double rate : {50.0, 100.0, 200.0}) {
    testing::FlightSpec spec;
    spec.duration_s = duration;
    spec.imu_rate_hz = rate;
    spec.position_rate_hz = rate;
    for (int a = 0; a < 3; ++a) spec.gyro_bias_rad_s[a] = spec.accel_bias_m_s2[a] = 0;
    spec.gyro_noise_rad_s = spec.accel_noise_m_s2 = spec.position_noise_m = 0;
    spec.accel_at_start = true;
    std::mt19937 rng(1);
    const auto flight = testing::MakeFlight(truth, spec, &rng);
    // The truth at the sample times.
    dynamics::OutputPlan plan;
    plan.stop_at_ground = false;
    for (const auto& s : flight.samples) plan.times_s.push_back(s.t_s);
    plan.t_end_s = plan.times_s.back();
    dynamics::SimulationSettings ss;
    ss.integrator = dynamics::IntegratorKind::kDormandPrince;
    ss.relative_tolerance = ss.absolute_tolerance = 1e-12;
    ss.max_steps = 10000000;
    const auto sim = dynamics::Simulate(truth, 0.0, testing::EntryState(), plan, ss);
    std::vector<dynamics::QuaternionState<double>> x;
    for (const auto& smp : sim.samples)
      if (smp.kind == dynamics::SampleKind::kTime) x.push_back(smp.x);
    ASSERT_EQ(x.size(), flight.samples.size());
    auto v_planet = [](const dynamics::QuaternionState<double>& s) {
      return Eigen::Vector3d(dynamics::BodyToPlanet<double, 13>(s) * s.segment<3>(3));
    };
    estimation::StrapdownPoint start;
    start.r_planet_m = x[0].segment<3>(0);
    start.v_planet_m_s = v_planet(x[0]);
    start.omega_body_rad_s = x[0].segment<3>(6);
    start.eps = x[0].segment<4>(9);
    const auto pts = estimation::IntegrateStrapdown(estimation::ImuReadings(flight.samples), 0,
                                                    start, Eigen::Vector3d::Zero(),
                                                    Eigen::Vector3d::Zero(), truth.gravity.g_m_s2);
    ASSERT_EQ(pts.size(), x.size());
    double max_w2 = 0, max_a2 = 0, max_f = 0;
    const double dt = 1.0 / rate;
    for (std::size_t i = 0; i < x.size(); ++i) {
      e_att[run] = std::max(e_att[run], AngleBetween(pts[i].eps, x[i].segment<4>(9)));
      e_vel[run] = std::max(e_vel[run], (pts[i].v_planet_m_s - v_planet(x[i])).norm());
      e_pos[run] = std::max(e_pos[run], (pts[i].r_planet_m - x[i].segment<3>(0)).norm());
      max_f = std::max(max_f, estimation::ImuReadings({flight.samples[i]})[0].f_body_m_s2.norm());
      if (i == 0 || i + 1 == x.size()) continue;
      max_w2 = std::max(
          max_w2,
          (x[i + 1].segment<3>(6) - 2 * x[i].segment<3>(6) + x[i - 1].segment<3>(6)).norm() /
              (dt * dt));
      if (i >= 2)  // a'' = d3V/dt3 by the third difference
        max_a2 = std::max(max_a2, (v_planet(x[i + 1]) - 3 * v_planet(x[i]) +
                                   3 * v_planet(x[i - 1]) - v_planet(x[i - 2]))
                                          .norm() /
                                      (dt * dt * dt));
    }
    const double b_att = duration * dt * dt / 12 * max_w2;
    const double b_vel = 2 * (duration * dt * dt / 12 * max_a2 + duration * max_f * b_att);
    std::printf(
        "%.0f Hz: attitude %.3g rad (bound %.3g), velocity %.3g m/s (bound %.3g), "
        "position %.3g m (bound %.3g)\n",
        rate, e_att[run], b_att, e_vel[run], b_vel, e_pos[run], duration * b_vel);
    EXPECT_LT(e_att[run], b_att);
    EXPECT_LT(e_vel[run], b_vel);
    EXPECT_LT(e_pos[run], duration * b_vel);
    ++run;
  }
  for (int k = 0; k + 1 < run; ++k) {
    EXPECT_GT(e_att[k] / e_att[k + 1], 3.0);
    EXPECT_LT(e_att[k] / e_att[k + 1], 5.0);
    EXPECT_GT(e_vel[k] / e_vel[k + 1], 3.0);
    EXPECT_LT(e_vel[k] / e_vel[k + 1], 5.0);
  }
}

// Hedy's log (../shared/reference/hedy-euroc-2025, or $AEROFIT_REFERENCE_DIR; skipped
// without it): the lift-off is found at the thrust's onset (the axial specific force
// 14.1 m/s^2 at -0.116 s, 57 at -0.106 s), not at the shock on the pad 0.6 s earlier
// (one sample of 18.8 m/s^2 among ones of 7 and 10), and the rail exit comes when the on-board
// filter's height (flightInfo.csv, a separate estimate) reaches L sin(elevation) =
// 10.94 m, at 0.594 s: within 0.05 s (that filter's own lag and the rail's 1-D
// model; a 30 m/s exit speed makes 0.05 s 1.5 m of rail).
TEST(Strapdown, HedyLiftOffAndRailExit) {
  const char* env = std::getenv("AEROFIT_REFERENCE_DIR");
  const std::string dir =
      (env ? std::string(env) : std::string(AEROFIT_SOURCE_DIR) + "/../shared/reference") +
      "/hedy-euroc-2025/imu.csv";
  std::ifstream in(dir);
  if (!in) GTEST_SKIP() << "no " << dir;
  std::string line;
  std::getline(in, line);  // ts,id,Ax,Ay,Az,Gx,Gy,Gz
  std::vector<estimation::FlightSample> samples;
  const double d = M_PI / 180;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    for (int k = 0; std::getline(ss, cell, ','); ++k)
      if (k != 1) v.push_back(std::stod(cell));
    estimation::FlightSample s;
    s.t_s = v[0];
    // The log's -Y points to the nose (its README): body (x, y, z) = (-Y, X, Z).
    const double f[3] = {-v[2], v[1], v[3]}, w[3] = {-v[5] * d, v[4] * d, v[6] * d};
    for (int a = 0; a < 3; ++a) {
      s.present[estimation::kFlightP + a] = s.present[estimation::kFlightAx + a] = true;
      s.value[estimation::kFlightP + a] = w[a];
      s.value[estimation::kFlightAx + a] = f[a];
    }
    samples.push_back(s);
    if (s.t_s > 2.0) break;
  }
  estimation::StrapdownOptions o;
  o.rail = {84 * d, 184 * d, 11.0};
  const auto r = estimation::StrapdownFromRail(samples, 9.80665, o);
  std::printf(
      "Hedy: %d rest samples to %.3f s, moving from %.3f s, rail exit %.3f s, roll %.1f "
      "deg\n",
      r.rest_samples, r.rest_end_s, r.liftoff_s, r.rail_exit_s, r.roll_rad / d);
  EXPECT_NEAR(r.rest_end_s, -0.116 - o.liftoff_margin_s, 0.0105);  // a sample either side
  EXPECT_NEAR(r.rail_exit_s, 0.594, 0.05);
}

// ---- The strapdown start in a reconstruction: a synthetic rail launch ----
// A reconstruction of the coast, started from the strapdown of the IMU from the
// rail on (rest, rail, coast up to the window), converges with the truth within
// 3 sigma on 20 noise seeds (about 8 s of CPU: 20 short reconstructions).

using estimation::FlightSample;
constexpr double kDeg = M_PI / 180;

/// A 20 kg, 133 mm sounding rocket (Hedy's size): C_A_T a table in Mach, C_N_T
/// 10/rad, a static margin of 1.5 calibres, pitch damping.
dynamics::VehicleModel<double> RailRocket() {
  using dynamics::Curve;
  using dynamics::CurveArgument;
  dynamics::VehicleModel<double> m;
  dynamics::MassProperties p;
  p.mass_kg = 20.0;
  p.ixx_kg_m2 = 0.05;
  p.iyy_kg_m2 = p.izz_kg_m2 = 15.0;
  m.body = dynamics::RigidBody(p);
  m.r_cm_m = Eigen::Vector3d::Zero();
  m.gravity = dynamics::Gravity::Earth();
  m.atmosphere = dynamics::Atmosphere::Us1976();
  auto& a = m.aero;
  a.reference_length_m = a.roll_length_m = a.pitch_length_m = a.yaw_length_m = 0.133;
  a.reference_area_m2 = M_PI / 4.0 * 0.133 * 0.133;
  a.static_model = dynamics::StaticModel::kAxisymmetric;
  a.c_a_t =
      Curve<double>::Table(CurveArgument::kMach, {0.2, 0.4, 0.6, 0.8}, {0.45, 0.45, 0.48, 0.55});
  a.c_n_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.0, 10.0});
  a.c_m0_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.0, -15.0});
  a.c_lp = Curve<double>::Constant(-0.01);
  a.c_m_q_plus_alpha_dot = Curve<double>::Constant(-80.0);
  a.c_n_r_minus_beta_dot = a.c_m_q_plus_alpha_dot;
  return m;
}

struct RailLaunch {
  estimation::StrapdownRail rail{84 * kDeg, 184 * kDeg, 40.0};
  double roll_rad = 20 * kDeg;
  double thrust_m_s2 = 500.0;  // along the rail: leaves at 0.4 s with 200 m/s
  double rest_s = 0.5, rate_hz = 100.0, fix_rate_hz = 10.0, coast_s = 4.2;
  Eigen::Vector3d tip_off_rad_s{0.0, 0.2, -0.1};  // the rates on leaving the rail
  double t_exit_s() const { return std::sqrt(2 * rail.length_m / thrust_m_s2); }
};

/// Rest, rail (constant thrust, the lateral reading held by the rail) and coast
/// (tests/flight_data.hpp from the rail's end, no thrust): gyros, accelerometers,
/// position fixes x, y and the altitude h (a barometer) at fix_rate_hz.
std::vector<FlightSample> MakeRailLaunch(const dynamics::VehicleModel<double>& truth,
                                         const RailLaunch& l, const testing::FlightSpec& noise,
                                         std::mt19937* rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double dt = 1.0 / l.rate_hz, g = truth.gravity.g_m_s2, t_exit = l.t_exit_s();
  const Eigen::Vector4d eps = estimation::RailAttitude(l.rail, l.roll_rad);
  const Eigen::Vector3d f_rest =
      -dynamics::BodyToPlanetFromQuaternion<double>(eps).transpose() * Eigen::Vector3d(0, 0, g);
  const Eigen::Vector3d u = l.rail.DirectionPlanet();
  const int every = static_cast<int>(std::round(l.rate_hz / l.fix_rate_hz));
  std::vector<FlightSample> out;
  const int first = -static_cast<int>(std::round(l.rest_s * l.rate_hz));
  const int exit_index = static_cast<int>(std::round(t_exit * l.rate_hz));
  for (int i = first; i < exit_index; ++i) {
    FlightSample s;
    s.t_s = i * dt;
    const double t = std::max(0.0, s.t_s);
    Eigen::Vector3d f = f_rest;
    if (s.t_s >= 0) f[0] += l.thrust_m_s2;
    const Eigen::Vector3d r = 0.5 * l.thrust_m_s2 * t * t * u;
    for (int a = 0; a < 3; ++a) {
      s.present[estimation::kFlightP + a] = s.present[estimation::kFlightAx + a] = true;
      s.value[estimation::kFlightP + a] =
          noise.gyro_bias_rad_s[a] + noise.gyro_noise_rad_s * n01(*rng);
      s.value[estimation::kFlightAx + a] =
          f[a] + noise.accel_bias_m_s2[a] + noise.accel_noise_m_s2 * n01(*rng);
      s.sigma[estimation::kFlightP + a] = noise.gyro_noise_rad_s;
      s.sigma[estimation::kFlightAx + a] = noise.accel_noise_m_s2;
    }
    if ((i - first) % every == 0)
      for (int a = 0; a < 3; ++a) {
        s.present[estimation::kFlightX + a] = true;
        s.value[estimation::kFlightX + a] = r[a] + noise.position_noise_m * n01(*rng);
        s.sigma[estimation::kFlightX + a] = noise.position_noise_m;
      }
    out.push_back(s);
  }
  testing::FlightSpec spec = noise;
  spec.duration_s = l.coast_s;
  spec.imu_rate_hz = l.rate_hz;
  spec.position_rate_hz = l.fix_rate_hz;
  spec.t0_s = exit_index * dt;
  spec.accel_at_start = true;
  dynamics::QuaternionState<double> x;
  x.setZero();
  x.segment<3>(0) = l.rail.length_m * u;
  x[3] = l.thrust_m_s2 * t_exit;
  x.segment<3>(6) = l.tip_off_rad_s;
  x.segment<4>(9) = eps;
  spec.start = x;
  const auto coast = testing::MakeFlight(truth, spec, rng);
  out.insert(out.end(), coast.samples.begin(), coast.samples.end());
  // The vertical fix is a barometer's altitude (10 Hz); x and y a GNSS's, at 1 Hz.
  int fix = 0;
  for (FlightSample& s : out)
    if (s.present[estimation::kFlightZ]) {
      s.present[estimation::kFlightX] = s.present[estimation::kFlightY] = fix++ % 10 == 0;
      s.present[estimation::kFlightZ] = false;
      s.present[estimation::kFlightAltitude] = true;
      s.value[estimation::kFlightAltitude] = -s.value[estimation::kFlightZ];
      s.sigma[estimation::kFlightAltitude] = s.sigma[estimation::kFlightZ];
    }
  return out;
}

TEST(StrapdownStart, ReconstructionOfTheCoastConvergesOnTwentyNoiseSeeds) {
  const auto truth = RailRocket();
  const RailLaunch launch;
  testing::FlightSpec noise;
  noise.gyro_bias_rad_s[0] = 2e-3;  // 0.1 deg/s
  noise.gyro_bias_rad_s[1] = -1.5e-3;
  noise.gyro_bias_rad_s[2] = 1e-3;
  noise.accel_bias_m_s2[0] = 0.05;
  noise.accel_bias_m_s2[1] = -0.03;
  noise.accel_bias_m_s2[2] = 0.04;
  noise.gyro_noise_rad_s = 2e-3;
  noise.accel_noise_m_s2 = 0.05;
  noise.position_noise_m = 2.0;
  const double window_s = 0.6;  // fit the coast from here (0.2 s after the rail)
  // Free: C_A_T at the flown Mach nodes (0.4, 0.6) and the static moment's slope,
  // started 20 % off.
  std::vector<FreeCoefficient> free;
  FreeCoefficient ca{CurveId::kCAT, {1, 2}, {0.45 * 1.2, 0.48 * 1.2}, {-kInf, -kInf}, {kInf, kInf}};
  FreeCoefficient cm{CurveId::kCm0T, {1}, {-15.0 * 1.2}, {-kInf}, {kInf}};
  free = {ca, cm};
  const std::vector<double> truth_terms = {0.45, 0.48, -15.0};

  estimation::ReconstructOptions o;
  o.segments = 2;
  o.gyro_bias = o.accel_bias = true;
  o.tie_yaw_to_pitch = true;
  o.progress = std::getenv("AEROFIT_PROGRESS") != nullptr;
  estimation::StrapdownOptions sd;
  sd.rail = launch.rail;
  o.strapdown = sd;

  const int seeds = 20;
  int converged = 0, outside = 0, checks = 0, plain_converged = 0, plain_runs = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937 rng(100 + seed);
    estimation::FlightMeasurements f;
    f.id = "rail";
    f.file = "synthetic";
    f.model = truth;
    f.start_samples = MakeRailLaunch(truth, launch, noise, &rng);
    for (const FlightSample& s : f.start_samples)
      if (s.t_s >= window_s) f.samples.push_back(s);
    const auto r = estimation::Reconstruct({f}, truth.aero, free, o);
    converged += r.converged;
    EXPECT_TRUE(r.converged) << seed << ": " << r.termination;
    EXPECT_NEAR(r.reduced_chi_square, 1.0, 0.15) << seed;
    if (!r.converged) continue;
    auto count = [&](double value, double sigma, double t, const char* what) {
      ++checks;
      const bool out = !(std::abs(value - t) < 3 * sigma);
      outside += out;
      if (out) std::printf("seed %d: %s %.6g +- %.3g, truth %.6g\n", seed, what, value, sigma, t);
    };
    for (std::size_t k = 0; k < r.aero.size(); ++k)
      count(r.aero[k].value, r.aero[k].sigma, truth_terms[k], r.aero[k].name.c_str());
    const auto& fe = r.flights[0];
    for (int a = 0; a < 3; ++a) {
      count(fe.gyro_bias_rad_s[a], fe.gyro_bias_sigma[a], noise.gyro_bias_rad_s[a], "gyro bias");
      count(fe.accel_bias_m_s2[a], fe.accel_bias_sigma[a], noise.accel_bias_m_s2[a],
            "accelerometer bias");
    }
    if (seed < 3) {
      // The same data from the data-only guesses (no rail, zero roll), for the record.
      estimation::ReconstructOptions plain = o;
      plain.strapdown.reset();
      const auto p = estimation::Reconstruct({f}, truth.aero, free, plain);
      ++plain_runs;
      plain_converged += p.converged && std::abs(p.reduced_chi_square - 1.0) < 0.15;
      std::printf(
          "seed %d: strapdown start %s in %d iterations (chi2/dof %.3f); data guesses %s "
          "in %d (chi2/dof %.3g)\n",
          seed, r.termination.c_str(), r.iterations, r.reduced_chi_square, p.termination.c_str(),
          p.iterations, p.reduced_chi_square);
    }
  }
  std::printf(
      "strapdown start: %d of %d converged; truth outside 3 sigma in %d of %d checks; "
      "data guesses: %d of %d\n",
      converged, seeds, outside, checks, plain_converged, plain_runs);
  EXPECT_EQ(converged, seeds);
  // 9 checks a seed at 3 sigma: 0.0027 x 180 = 0.49 expected outside by chance;
  // three or more has a probability of 1.3 % (Poisson).
  EXPECT_LE(outside, 2);
}

// ---------------------------------------------------------------------------
// The verdict per channel (docs/reconstruct.md, "Verdict per channel").

// AR(1) noise of coefficient rho and unit marginal variance, v_i = rho v_{i-1} +
// sqrt(1 - rho^2) e_i, started in its stationary distribution.
std::vector<double> Ar1(int n, double rho, std::mt19937* rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<double> v(n);
  v[0] = n01(*rng);
  for (int i = 1; i < n; ++i) v[i] = rho * v[i - 1] + std::sqrt(1 - rho * rho) * n01(*rng);
  return v;
}

// Morelli and Klein's correction against theory on the simplest regression, the mean
// of N samples (J a column of ones, P = 1/N): with AR(1) residuals the variance of
// the mean is (1/N)(1 + rho)/(1 - rho) for large N (the sum of the autocorrelations,
// 1 + 2 sum rho^k), with white ones 1/N, the white-noise value.
TEST(ColouredResiduals, VarianceOfAMeanInflatesAsTheoryForAr1) {
  const int n = 20000;
  ceres::CRSMatrix j;
  j.num_rows = n;
  j.num_cols = 1;
  for (int i = 0; i <= n; ++i) j.rows.push_back(i);
  j.cols.assign(n, 0);
  j.values.assign(n, 1.0);
  const Eigen::MatrixXd p = Eigen::MatrixXd::Constant(1, 1, 1.0 / n);
  std::mt19937 rng(11);
  for (double rho : {0.0, 0.6, 0.9}) {
    const std::vector<double> v = Ar1(n, rho, &rng);
    estimation::ResidualSeries series;
    for (int i = 0; i < n; ++i) series.rows.push_back(i);
    series.colour = estimation::AnalyseSeriesColour(v);
    // The sample lag-1 autocorrelation: sd sqrt((1 - rho^2)/N) <= 1/sqrt(N); 3 of them.
    EXPECT_NEAR(series.colour.lag1_autocorrelation, rho, 3.0 / std::sqrt(n)) << rho;
    const auto cv = estimation::ColouredResidualVariances(j, p, {0}, {series}, 1.0, 1);
    const double white = series.colour.autocovariance[0] / n;  // R(0) / N
    const double ratio = cv.variance[0] / white, theory = (1 + rho) / (1 - rho);
    std::printf("rho %.1f: lags %d, variance ratio %.3f, theory %.3f\n", rho, series.colour.lags,
                ratio, theory);
    // The estimate of 1 + 2 sum r(k) over the L lags summed has a relative sd of about
    // sqrt(2 (2L + 1) / N) (Bartlett): 4 % at rho 0.6 (L ~ 8), 10 % at 0.9 (L ~ 40);
    // truncation at the white band removes a tail of under 2 % at rho 0.9. 3 sd.
    const double sd = std::sqrt(2.0 * (2 * series.colour.lags + 1) / n);
    EXPECT_NEAR(ratio / theory, 1.0, 3 * sd + 0.02) << rho;
    // The series' own factor 1 + 2 sum r(k) is the same sum without the finite
    // sample's weights 1 - k/N (2 sum k r(k) / N ~ 2 rho / ((1 - rho)^2 N) < 1 %).
    EXPECT_NEAR(series.colour.mean_variance_factor, ratio, 0.01 * ratio) << rho;
  }
}

// The truth's flight with white noise: no warning, every fitted channel "ok", its
// lag-1 autocorrelation within 3/sqrt(N) of 0 (the sampling distribution of a white
// series' r(1) is ~N(0, 1/N)), the coloured-residual 1-sigma of every determined
// reported parameter close to the white-noise one.
TEST(ReconstructVerdict, TruthWithWhiteNoiseGivesNoWarning) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(21);
  testing::FlightSpec spec;
  const auto flight = testing::MakeFlight(truth, spec, &rng);
  const auto free = Free(truth.aero, {4, 5, 6}, 1.1);
  const auto r = estimation::Reconstruct({flight}, truth.aero, free, Options());
  ASSERT_TRUE(r.converged) << r.termination;
  EXPECT_FALSE(r.suspect);
  for (const auto& w : r.warnings) ADD_FAILURE() << "warning: " << w;
  int fitted = 0;
  for (int c = 0; c < estimation::kFlightChannels; ++c) {
    const auto& st = r.statistics[0][c];
    if (st.count == 0) continue;
    ++fitted;
    const auto& v = r.channel_verdicts[0][c];
    EXPECT_EQ(v.verdict, "ok") << estimation::kFlightChannelSiNames[c];
    EXPECT_NEAR(v.lag1_autocorrelation, 0.0, 3.0 / std::sqrt(st.count))
        << estimation::kFlightChannelSiNames[c];
  }
  EXPECT_EQ(fitted, 9);  // gyros, accelerometers, position
  int compared = 0;
  double lowest = kInf, highest = 0.0;
  for (const auto& cs : r.coloured_sigmas) {
    if (!std::isfinite(cs.white)) continue;
    ++compared;
    // White residuals: only lags outside the white band (a 5 % chance per series)
    // enter, and then with |r(k)| ~ 2/sqrt(N); the per-channel R(0) differs from the
    // overall reduced chi-square by its own sampling (~ sqrt(2/N)) - within 30 %.
    EXPECT_NEAR(cs.coloured / cs.white, 1.0, 0.3) << cs.name;
    lowest = std::min(lowest, cs.coloured / cs.white);
    highest = std::max(highest, cs.coloured / cs.white);
  }
  std::printf("coloured / white 1-sigma of %d parameters: %.3f to %.3f\n", compared, lowest,
              highest);
  EXPECT_GE(compared, 6 + 6);  // the free terms and the six biases
}

// A wrong model held: C_A_T 10 % above the truth at every node, not free (only the
// damping is fitted). The accelerometers cannot be matched: the result converges
// (or not) but is never a clean success, and the warning names the axial channel.
TEST(ReconstructVerdict, HeldAxialForceTenPercentOffWarnsAndNamesTheChannel) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(22);
  testing::FlightSpec spec;
  const auto flight = testing::MakeFlight(truth, spec, &rng);
  auto wrong = truth.aero;
  for (double& v : wrong.c_a_t.values) v *= 1.1;
  std::vector<FreeCoefficient> free = {Free(truth.aero, {4, 5, 6}, 1.1)[1]};  // C_m(q+a_dot)
  const auto r = estimation::Reconstruct({flight}, wrong, free, Options());
  std::printf("converged %d, reduced chi-square %.4g, ax RMS/sigma %.3g\n", r.converged,
              r.reduced_chi_square, r.statistics[0][estimation::kFlightAx].rms_normalized);
  for (const auto& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
  EXPECT_TRUE(r.suspect || !r.converged);
  EXPECT_EQ(r.channel_verdicts[0][estimation::kFlightAx].verdict, "misfit");
  // Suspect: a second start from the free terms 20 % up and down; the better kept
  // (the model error is in both: the costs close, neither clean).
  if (r.converged) {
    ASSERT_TRUE(r.restart.tried);
    std::printf("first chi-square %.6g, second %.6g (converged %d), kept the %s\n",
                r.restart.first_chi_square, r.restart.second_chi_square, r.restart.second_converged,
                r.restart.kept_second ? "second" : "first");
    EXPECT_EQ(r.chi_square,
              r.restart.kept_second ? r.restart.second_chi_square : r.restart.first_chi_square);
    if (r.restart.second_converged) {
      EXPECT_EQ(r.chi_square, std::min(r.restart.first_chi_square, r.restart.second_chi_square));
    }
    EXPECT_TRUE(r.suspect);
  }
  bool named = false;
  for (const auto& w : r.warnings) named = named || w.find("flight ax_m_s2") != std::string::npos;
  EXPECT_TRUE(named);
}

// Coloured noise: the axial accelerometer's noise AR(1) of coefficient 0.9 (and its
// stated sigma the marginal one), every other channel white. The channel's lag-1
// autocorrelation is 0.9 within 3/sqrt(N), and the 1-sigma of its mean grows by
// sqrt((1 + rho)/(1 - rho)) = 4.36. The axial accelerometer bias, which only that
// channel sees, is correlated with the C_A_T nodes, which the white position channel
// also determines (the drag flies the trajectory): its corrected 1-sigma grows by
// less than the channel's mean, but by more than 3, and it warns and names the
// channel.
TEST(ReconstructVerdict, Ar1AccelerometerNoiseInflatesItsBiasSigmaAsTheory) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(23);
  testing::FlightSpec spec;
  spec.imu_rate_hz = 100.0;
  const double sigma = spec.accel_noise_m_s2;
  spec.accel_noise_m_s2 = 1e-9 * sigma;  // white noise as good as none: replaced below
  auto flight = testing::MakeFlight(truth, spec, &rng);
  const double rho = 0.9;
  std::vector<double> v = Ar1(static_cast<int>(flight.samples.size()), rho, &rng);
  int n = 0;
  for (std::size_t i = 0; i < flight.samples.size(); ++i) {
    auto& smp = flight.samples[i];
    if (!smp.present[estimation::kFlightAx]) continue;
    smp.value[estimation::kFlightAx] += sigma * v[i];
    for (int a = 0; a < 3; ++a) smp.sigma[estimation::kFlightAx + a] = sigma;
    ++n;
  }
  // The y and z accelerometers' noise was made 1e-9 sigma: give them white noise.
  std::normal_distribution<double> n01(0.0, 1.0);
  for (auto& smp : flight.samples)
    for (int a = 1; a < 3; ++a)
      if (smp.present[estimation::kFlightAx + a])
        smp.value[estimation::kFlightAx + a] += sigma * n01(rng);
  const auto free = Free(truth.aero, {4, 5, 6}, 1.0);
  auto o = Options();
  o.restart_when_suspect = false;  // the verdict is the point (and a second start's time)
  const auto r = estimation::Reconstruct({flight}, truth.aero, free, o);
  ASSERT_TRUE(r.converged) << r.termination;
  EXPECT_FALSE(r.restart.tried);
  const auto& ax = r.channel_verdicts[0][estimation::kFlightAx];
  EXPECT_NEAR(ax.lag1_autocorrelation, rho, 3.0 / std::sqrt(n));
  const estimation::ColouredSigma* bias =
      estimation::FindColouredSigma(r, "flight accel bias x_m_s2");
  ASSERT_NE(bias, nullptr);
  const double ratio = bias->coloured / bias->white, theory = std::sqrt((1 + rho) / (1 - rho));
  std::printf(
      "ax: lag-1 %.3f, lags %d, colour ratio %.3f; bias x sigma %.3g white, %.3g coloured "
      "(ratio %.3f, theory %.3f), from %s\n",
      ax.lag1_autocorrelation, ax.lags, ax.colour_sigma_ratio, bias->white, bias->coloured, ratio,
      theory, bias->dominant_channel.c_str());
  // The variance factor's estimate over L ~ 30-40 lags of N = 2000 has a relative sd of
  // sqrt(2 (2L + 1) / N) = 0.26-0.28, 14 % on the sigma; 2 sd.
  EXPECT_NEAR(ax.colour_sigma_ratio / theory, 1.0, 0.28);
  EXPECT_GT(ratio, estimation::kVerdictColourLimit);
  EXPECT_LT(ratio, 1.28 * theory);
  EXPECT_EQ(bias->dominant_channel, "flight ax_m_s2");
  EXPECT_TRUE(r.suspect);
  EXPECT_EQ(ax.verdict, "coloured");
  // The white channels stay ok.
  EXPECT_EQ(r.channel_verdicts[0][estimation::kFlightAy].verdict, "ok");
  EXPECT_EQ(r.channel_verdicts[0][estimation::kFlightP].verdict, "ok");
}

// A wind profile whose top nodes are above the flight (10 s down from 35 km):
// those nodes are never numbers, in the estimates, the summary's profile or
// wind_<flight>.csv; the nodes inside keep theirs, and a poorly determined flag.
TEST(ReconstructVerdict, WindNodesAboveTheFlownTopAreNeverNumbers) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(24);
  testing::FlightSpec spec;
  spec.duration_s = 10.0;
  const auto flight = testing::MakeFlight(truth, spec, &rng);
  const auto free = Free(truth.aero, {5, 6}, 1.0);
  auto o = Options();
  o.wind_altitude_m = {25000, 28000, 31000, 34000, 37000, 40000};
  o.wind_free = {true, false, false};
  o.wind_smoothness_m_s = 1.0;
  const auto r = estimation::Reconstruct({flight}, truth.aero, free, o);
  ASSERT_TRUE(r.converged) << r.termination;
  const auto& fe = r.flights[0];
  const auto& range = r.flown_ranges[0];
  std::printf("flown %.0f-%.0f m; north wind:", range.altitude_min_m, range.altitude_max_m);
  for (std::size_t k = 0; k < fe.wind_altitude_m.size(); ++k) std::printf(" %g", fe.wind_m_s[0][k]);
  std::printf("\n");
  ASSERT_EQ(fe.wind_outside_flown_range.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    const double h = fe.wind_altitude_m[k];
    const bool outside = h < range.altitude_min_m || h > range.altitude_max_m;
    EXPECT_EQ(fe.wind_outside_flown_range[k], outside) << h;
    EXPECT_EQ(std::isnan(fe.wind_m_s[0][k]), outside) << h;
    EXPECT_EQ(std::isnan(fe.wind_sigma_m_s[0][k]), outside) << h;
  }
  // The flight starts at 35 km and descends: 37 and 40 km are above its top, and
  // some node is inside.
  EXPECT_TRUE(fe.wind_outside_flown_range[4] && fe.wind_outside_flown_range[5]);
  EXPECT_NE(
      std::count(fe.wind_outside_flown_range.begin(), fe.wind_outside_flown_range.end(), false), 0);
  EXPECT_FALSE(estimation::OutsideFlownRangeReason(r, "flight wind north_m_s@40000m").empty());
  // wind_<flight>.csv: the header and the rows inside the flown range only, each a
  // number.
  const std::string csv = jobs::WindTableCsv(fe);
  for (std::size_t k = 0; k < 6; ++k) {
    char row[32];
    std::snprintf(row, sizeof row, "\n%.0f,", fe.wind_altitude_m[k]);
    EXPECT_EQ(csv.find(row) != std::string::npos, !fe.wind_outside_flown_range[k])
        << fe.wind_altitude_m[k] << "\n"
        << csv;
  }
  EXPECT_EQ(csv.find(",,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("nan"), std::string::npos) << csv;
}

// The known symptom (issue 22, item 5): a descent through a shear that the estimated
// profile's nodes, 2 km apart, cannot follow. The truth's north wind is a 0.25 m/s
// sine of 2.5 km wavelength about 10 m/s (nodes every 250 m); the fit's nodes at 2 km
// miss it between them by ~0.18 m/s RMS. Every channel's normalised RMS stays below
// 1.5 (reduced chi-square ~1.2), so only the residuals' colour can tell (measured:
// the axial accelerometer's lag-1 autocorrelation 0.48, its mean's 1-sigma ratio
// 6.6): the result is suspect, the channel named, and the wind's spacing named too
// coarse. (At 0.5 m/s the axial accelerometer is a misfit as well, at 0.15 m/s still
// coloured, ratio 4.6, at a reduced chi-square of 1.07.)
TEST(ReconstructVerdict, WindNodesTooCoarseForAShearAreNamed) {
  auto truth = testing::EntryCapsule();
  const double kAmplitude_m_s = 0.25;
  for (double h = 18000; h <= 37000; h += 250) {
    truth.wind.altitude_m.push_back(h);
    truth.wind.north_m_s.push_back(10.0 + kAmplitude_m_s * std::sin(2 * M_PI * h / 2500.0));
    truth.wind.east_m_s.push_back(0.0);
    truth.wind.down_m_s.push_back(0.0);
  }
  std::mt19937 rng(25);
  testing::FlightSpec spec;
  const auto flight = testing::MakeFlight(truth, spec, &rng);
  const auto free = Free(truth.aero, {4, 5, 6}, 1.0);
  auto o = Options();
  for (double h = 24000; h <= 36000; h += 2000) o.wind_altitude_m.push_back(h);
  o.wind_free = {true, false, false};
  o.wind_smoothness_m_s = 2.0;
  o.restart_when_suspect = false;  // the verdict is the point (and a second start's time)
  auto start = flight;
  start.model.wind = dynamics::Wind<double>();  // the fit starts without wind
  const auto r = estimation::Reconstruct({start}, truth.aero, free, o);
  std::printf("converged %d, reduced chi-square %.4g, suspect %d\n", r.converged,
              r.reduced_chi_square, r.suspect);
  const auto& fe = r.flights[0];
  for (int i = 0; i < 3; ++i)
    std::printf("gyro bias %d: off by %.1f white sigma, %.1f coloured sigma\n", i,
                (fe.gyro_bias_rad_s[i] - spec.gyro_bias_rad_s[i]) / fe.gyro_bias_sigma[i],
                (fe.gyro_bias_rad_s[i] - spec.gyro_bias_rad_s[i]) / fe.gyro_bias_sigma_coloured[i]);
  for (int c = 0; c < estimation::kFlightChannels; ++c)
    if (r.statistics[0][c].count > 0)
      std::printf(
          "  %-8s RMS/sigma %.3f lag-1 %.3f colour %.2f %s\n", estimation::kFlightChannelSiNames[c],
          r.statistics[0][c].rms_normalized, r.channel_verdicts[0][c].lag1_autocorrelation,
          r.channel_verdicts[0][c].colour_sigma_ratio, r.channel_verdicts[0][c].verdict.c_str());
  for (const auto& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
  ASSERT_TRUE(r.converged) << r.termination;
  for (int c = 0; c < estimation::kFlightChannels; ++c)
    EXPECT_LT(r.statistics[0][c].rms_normalized, estimation::kVerdictRmsLimit)
        << estimation::kFlightChannelSiNames[c];
  EXPECT_TRUE(r.suspect);
  EXPECT_EQ(r.channel_verdicts[0][estimation::kFlightAx].verdict, "coloured");
  EXPECT_NE(fe.wind_spacing_note.find("ax_m_s2"), std::string::npos) << fe.wind_spacing_note;
}

// --- the IMU as mounted (aerofit/estimation/flight/imu_model.hpp)
// -----------------------------------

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

}  // namespace reconstruct_test
}  // namespace aerofit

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

}  // namespace
}  // namespace aerofit

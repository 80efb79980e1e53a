// Flight reconstruction (estimation::Reconstruct) on synthetic flights of an entry
// capsule (tests/flight_data.hpp: a separate integrator, accelerometer from finite
// differences of the velocity): truth recovery within 3 sigma, multiple shooting
// against single shooting from the same far-off start, and Mach-table nodes the
// flight never reaches reported as undetermined, or as held by the regularisation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "estimation/coloured_residuals.hpp"
#include "estimation/flight_fit.hpp"
#include "jobs/reconstruct_job.hpp"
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
    if (r.restart.second_converged)
      EXPECT_EQ(r.chi_square, std::min(r.restart.first_chi_square, r.restart.second_chi_square));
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

}  // namespace
}  // namespace aerofit

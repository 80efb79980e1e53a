// The range fit on noisy synthetic data (tests/range_shots.hpp: a separate
// integration path, Gaussian noise of known sigma): estimates against the truth in
// units of the fit's own sigmas, the reduced chi-square against its distribution,
// the multiple fit against its single-shot fits, a robust loss against an outlier,
// an unobservable coefficient, and the replayed fit against the data.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "aerofit/estimation/range/range_fit.hpp"
#include "tests/range_shots.hpp"

namespace aerofit {
namespace range_fit_noise_test {

using estimation::CurveId;
using estimation::FitOptions;
using estimation::FitResult;
using estimation::FreeCoefficient;
using estimation::ShotMeasurements;

constexpr double kDeg = M_PI / 180.0;

testing::Noise RangeNoise() {
  testing::Noise n;
  n.position_m = 0.5e-3;
  n.angle_rad = 0.1 * kDeg;
  n.roll_rad = 0.2 * kDeg;
  n.roll_measured = true;
  return n;
}

double TruthTerm(const dynamics::AeroDatabase<double>& truth, const FreeCoefficient& f,
                 std::size_t k) {
  const auto& c = estimation::CurveOf(truth, f.curve);
  return c.coefficients[f.terms[k]];
}

// The capsule's free terms, each started 30-50 % off its truth, both directions.
std::vector<FreeCoefficient> CapsuleFree(const dynamics::AeroDatabase<double>& truth,
                                         bool with_clp = false) {
  const double inf = std::numeric_limits<double>::infinity();
  auto make = [&](CurveId id, std::vector<int> terms, std::vector<double> factors) {
    FreeCoefficient f{id, terms, {}, {}, {}};
    const auto& c = estimation::CurveOf(truth, id);
    for (std::size_t k = 0; k < terms.size(); ++k) {
      f.initial.push_back(c.coefficients[terms[k]] * factors[k]);
      f.lower.push_back(-inf);
      f.upper.push_back(inf);
    }
    return f;
  };
  std::vector<FreeCoefficient> free = {
      make(CurveId::kCAT, {0}, {1.4}), make(CurveId::kCNT, {1}, {0.6}),
      make(CurveId::kCm0T, {1}, {1.35}), make(CurveId::kCmqPlusAlphaDot, {0, 2}, {0.65, 1.5})};
  if (with_clp) free.push_back(make(CurveId::kClp, {0}, {1.4}));
  return free;
}

FitOptions NoisyOptions() {
  FitOptions o;
  o.tie_yaw_to_pitch = true;
  return o;
}

FitResult Fit(const std::vector<ShotMeasurements>& shots, const dynamics::AeroDatabase<double>& db,
              const std::vector<FreeCoefficient>& free, const FitOptions& o, const char* label) {
  const auto r = estimation::FitRange(shots, db, free, o);
  std::printf("[%s] %zu shot(s): %s; %d iterations, %.2f s; chi2 %.1f, dof %d, chi2_nu %.4f\n",
              label, shots.size(), r.termination.c_str(), r.iterations, r.wall_time_s, r.chi_square,
              r.dof, r.reduced_chi_square);
  for (std::size_t i = 0; i < r.aero.size(); ++i)
    std::printf("[%s]   %-26s %14.8g +- %-12.4g %s\n", label, r.aero[i].name.c_str(),
                r.aero[i].value, r.aero[i].sigma, r.aero[i].determined ? "" : "(undetermined)");
  return r;
}

// Flattened truth values, in the order of FitResult::aero.
std::vector<double> TruthValues(const dynamics::AeroDatabase<double>& truth,
                                const std::vector<FreeCoefficient>& free) {
  std::vector<double> v;
  for (const auto& f : free)
    for (std::size_t k = 0; k < f.terms.size(); ++k) v.push_back(TruthTerm(truth, f, k));
  return v;
}

void ExpectWithinThreeSigma(const FitResult& r, const std::vector<double>& truth,
                            const char* label) {
  ASSERT_EQ(r.aero.size(), truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& a = r.aero[i];
    EXPECT_TRUE(a.determined) << label << " " << a.name;
    ASSERT_TRUE(std::isfinite(a.sigma) && a.sigma > 0) << label << " " << a.name;
    EXPECT_LT(std::abs(a.value - truth[i]), 3.0 * a.sigma)
        << label << " " << a.name << ": " << a.value << " vs truth " << truth[i] << ", pull "
        << (a.value - truth[i]) / a.sigma;
  }
}

// The chi-square of dof degrees of freedom has mean dof and variance 2 dof: its
// reduced value is 1 +- sqrt(2/dof). Four of those sigmas (a false alarm of ~1e-4
// in the near-normal limit) leave room for the small nonlinearity of the model.
void ExpectReducedChiSquareNearOne(const FitResult& r, const char* label) {
  ASSERT_GT(r.dof, 0) << label;
  const double band = 4.0 * std::sqrt(2.0 / r.dof);
  EXPECT_LT(std::abs(r.reduced_chi_square - 1.0), band)
      << label << ": chi2_nu " << r.reduced_chi_square << " with dof " << r.dof;
}

// One noisy shot (the default spec: alpha_T0 10 deg, phi_aT0 30 deg, p 5 rad/s,
// 101 stations over 200 m), its noise-free twin, and its fit; shared by the tests
// below so that the single-shot fit runs once.
class NoisySingleShot : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    truth_ = new dynamics::VehicleModel<double>(testing::CapsuleModel());
    std::mt19937 rng(20240611);
    shot_ = new ShotMeasurements(testing::MakeShot("1", *truth_, {}, RangeNoise(), &rng));
    clean_ = new ShotMeasurements(testing::MakeShot("1", *truth_, {}, {}, &rng));
    free_ = new std::vector<FreeCoefficient>(CapsuleFree(truth_->aero));
    fit_ = new FitResult(Fit({*shot_}, truth_->aero, *free_, NoisyOptions(), "single"));
  }
  static void TearDownTestSuite() {
    delete truth_;
    delete shot_;
    delete clean_;
    delete free_;
    delete fit_;
  }
  static dynamics::VehicleModel<double>* truth_;
  static ShotMeasurements *shot_, *clean_;
  static std::vector<FreeCoefficient>* free_;
  static FitResult* fit_;
};
dynamics::VehicleModel<double>* NoisySingleShot::truth_ = nullptr;
ShotMeasurements* NoisySingleShot::shot_ = nullptr;
ShotMeasurements* NoisySingleShot::clean_ = nullptr;
std::vector<FreeCoefficient>* NoisySingleShot::free_ = nullptr;
FitResult* NoisySingleShot::fit_ = nullptr;

TEST_F(NoisySingleShot, EstimatesWithinThreeSigmaAndChiSquareFitsItsDof) {
  const FitResult& r = *fit_;
  ASSERT_TRUE(r.converged) << r.termination;
  ASSERT_TRUE(r.usable);
  // All six channels at every station; 12 state + 5 aero parameters determined.
  EXPECT_EQ(r.measurements, 6 * static_cast<int>(shot_->stations.size()));
  EXPECT_EQ(r.parameters, 12 + 5);
  EXPECT_TRUE(r.undetermined.empty());
  ExpectWithinThreeSigma(r, TruthValues(truth_->aero, *free_), "single");
  ExpectReducedChiSquareNearOne(r, "single");
}

// Replaying the fit: the fitted database flown from the fitted initial state by the
// separate integration path reproduces the data to within its noise, and the noise-free
// truth to well within it.
TEST_F(NoisySingleShot, ReplayReproducesDataWithinNoise) {
  const FitResult& r = *fit_;
  ASSERT_TRUE(r.converged) << r.termination;
  ASSERT_EQ(r.shots.size(), 1u);
  const testing::Noise noise = RangeNoise();
  const double sigma[6] = {noise.position_m,  noise.position_m, noise.position_m,
                           noise.RollSigma(), noise.angle_rad,  noise.angle_rad};
  const int n = static_cast<int>(shot_->stations.size());

  // FitResult::shots against the noise. Each channel has n = 101 residuals: the RMS
  // of n unit normals has a relative standard deviation of 1/sqrt(2n) = 7 %, and the
  // ~17/6 parameters per channel lower its expectation by sqrt(1 - 3/n) (1.5 %), so
  // 20 % is a ~3-sigma band.
  const auto& st = r.shots[0];
  std::array<double, 6> sum2{}, sum2_normalized{};
  std::array<int, 6> count{};
  for (const auto& row : r.residuals) {
    if (!row.present) continue;
    sum2[row.channel] += row.residual * row.residual;
    sum2_normalized[row.channel] += std::pow(row.residual / row.sigma, 2);
    ++count[row.channel];
  }
  for (int c = 0; c < 6; ++c) {
    const estimation::ResidualStatistics& ch = st.channels[c];
    std::printf("[replay] %-10s rms %.4g (noise sigma %.4g, ratio %.3f), max %.3g\n",
                estimation::kRangeChannelSiNames[c], ch.rms, sigma[c], ch.rms / sigma[c],
                ch.max_abs);
    EXPECT_EQ(ch.count, n) << c;
    EXPECT_NEAR(ch.rms / sigma[c], 1.0, 0.2) << estimation::kRangeChannelSiNames[c];
    // The statistics are those of the listed residuals.
    ASSERT_EQ(count[c], n);
    EXPECT_NEAR(std::sqrt(sum2[c] / count[c]), ch.rms, 1e-12 * sigma[c]);
    EXPECT_NEAR(std::sqrt(sum2_normalized[c] / count[c]), ch.rms_normalized, 1e-12) << c;
  }

  // The independent replay (Dormand-Prince 5(4) at rtol 1e-13, not the fit's DOP853).
  dynamics::VehicleModel<double> fitted = *truth_;
  fitted.aero = r.database;
  std::vector<double> times;
  for (const auto& m : shot_->stations) times.push_back(m.t_s);
  const auto replay = testing::ReplayAtTimes(fitted, r.t0_s[0], r.initial_states[0], times);
  ASSERT_EQ(static_cast<int>(replay.size()), n);
  std::array<double, 6> data2{}, truth2{};
  double max_vs_fit = 0;  // in sigmas
  for (int k = 0; k < n; ++k)
    for (int c = 0; c < 6; ++c) {
      auto diff = [&](double a, double b) {
        return c >= 3 ? std::remainder(a - b, 2 * M_PI) : a - b;
      };
      const double d = diff(shot_->stations[k].value[c], replay[k][c]);
      const double t = diff(clean_->stations[k].value[c], replay[k][c]);
      data2[c] += d * d;
      truth2[c] += t * t;
      const auto& row = r.residuals[k * 6 + c];
      ASSERT_EQ(row.station, shot_->stations[k].station);
      ASSERT_EQ(row.channel, c);
      max_vs_fit = std::max(max_vs_fit, std::abs(diff(row.simulated, replay[k][c])) / sigma[c]);
    }
  // The fit's own simulation and the replay differ only by integration error
  // (rtol 1e-10 against 1e-13 on a 0.2 s flight): far below the noise.
  std::printf("[replay] max |fit simulation - replay| = %.3g sigma\n", max_vs_fit);
  EXPECT_LT(max_vs_fit, 1e-2);
  for (int c = 0; c < 6; ++c) {
    const double rms_data = std::sqrt(data2[c] / n), rms_truth = std::sqrt(truth2[c] / n);
    std::printf("[replay] %-10s replay vs data %.3f sigma, vs truth %.3f sigma\n",
                estimation::kRangeChannelSiNames[c], rms_data / sigma[c], rms_truth / sigma[c]);
    EXPECT_NEAR(rms_data / sigma[c], 1.0, 0.2) << estimation::kRangeChannelSiNames[c];
    // The fitted trajectory's own error: its variance averaged over the stations is
    // sigma^2 trace(H)/N = sigma^2 17/606, an RMS of ~0.17 sigma; 0.5 sigma is 3x that.
    EXPECT_LT(rms_truth / sigma[c], 0.5) << estimation::kRangeChannelSiNames[c];
  }
}

// One 20-sigma outlier in theta at a mid-shot station: the robust (Huber) fit keeps
// the estimates at the truth and lists the station; plain least squares is pulled.
TEST_F(NoisySingleShot, HuberLossResistsOutlierAndListsIt) {
  ShotMeasurements bad = *shot_;
  const std::size_t mid = bad.stations.size() / 2;
  const double sigma_theta = RangeNoise().angle_rad;
  bad.stations[mid].value[estimation::kRangeTheta] += 20.0 * sigma_theta;
  const auto truth = TruthValues(truth_->aero, *free_);

  FitOptions o = NoisyOptions();
  o.loss = estimation::LossKind::kHuber;
  o.loss_scale = 3.0;
  const FitResult h = Fit({bad}, truth_->aero, *free_, o, "huber");
  ASSERT_TRUE(h.converged) << h.termination;
  const FitResult plain = Fit({bad}, truth_->aero, *free_, NoisyOptions(), "plain, outlier");
  ASSERT_TRUE(plain.converged) << plain.termination;

  for (const auto* r : {&h, &plain})
    for (const auto& out : r->outliers)
      std::printf("[outlier] listed: shot %s station %d line %d channel %s z %.2f\n",
                  out.shot.c_str(), out.station, out.line,
                  estimation::kRangeChannelSiNames[out.channel], out.normalized_residual);
  // Exactly that station and channel: of 606 Gaussian residuals none exceeds the 5-sigma
  // threshold but with probability 606 * 5.7e-7 = 3.5e-4.
  ASSERT_EQ(h.outliers.size(), 1u);
  EXPECT_EQ(h.outliers[0].shot, "1");
  EXPECT_EQ(h.outliers[0].station, bad.stations[mid].station);
  EXPECT_EQ(h.outliers[0].line, bad.stations[mid].line);
  EXPECT_EQ(h.outliers[0].channel, estimation::kRangeTheta);
  EXPECT_GT(h.outliers[0].normalized_residual, 15.0);

  ExpectWithinThreeSigma(h, truth, "huber");

  // Plain least squares lists the station too: its residual stays near 20 (1 - h)
  // sigma, h ~ 17/606 being the station's leverage.
  ASSERT_EQ(plain.outliers.size(), 1u);
  EXPECT_EQ(plain.outliers[0].station, bad.stations[mid].station);
  EXPECT_EQ(plain.outliers[0].channel, estimation::kRangeTheta);

  // Against the fit of the same data without the outlier (the fixture's), in its
  // sigmas. Huber's influence function caps a residual's pull at 3 sigma instead of
  // 20, so the robust estimate moves by at most 3/20 of the least-squares shift (which
  // reaches ~2.3 sigma here, printed as "plain"), plus the small effect of the few
  // ordinary residuals beyond 3 sigma it also down-weights (~1.6 of 606): below 0.5
  // sigma. Its sigmas lose at most the outlier's share of the information (a 1/606
  // part) and are scaled by sqrt(chi2_nu), which the outlier raises by ~30 % (by ~9 %
  // if the scale is the robust cost, 2 F / dof): below 1.5x.
  const FitResult& clean = *fit_;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double s = clean.aero[i].sigma;
    const double shift_huber = (h.aero[i].value - clean.aero[i].value) / s;
    const double shift_plain = (plain.aero[i].value - clean.aero[i].value) / s;
    std::printf(
        "[outlier] %-26s shift huber %+.3f sigma, plain %+.3f sigma; sigma huber/clean %.3f, "
        "plain/clean %.3f\n",
        clean.aero[i].name.c_str(), shift_huber, shift_plain, h.aero[i].sigma / s,
        plain.aero[i].sigma / s);
    EXPECT_LT(std::abs(shift_huber), 0.5) << clean.aero[i].name;
    EXPECT_LT(h.aero[i].sigma / s, 1.5) << clean.aero[i].name;
  }
}

// The continuation's stages before the last fit by least squares, the last with the
// robust loss (FitOptions::early_stage_robust_loss = false). The optimum is the last
// stage's, whatever the path: with blunders of 60 sigma on the first stage's arc
// (stations 2 and 4 of the first 6 %, which plain least squares there follows) and one
// of 20 sigma mid-shot, the end point is that of the fit with the loss in every stage,
// to 1e-3 of each sigma (the bound for a change of path). The path itself may
// differ: here least squares follows the blunders on the early arcs, and the 100 %
// arc cannot be integrated from where the 60 % one ends, so a stage at 80 % is
// inserted first (docs/performance.md, "Least squares before the robust loss").
TEST_F(NoisySingleShot, LeastSquaresEarlyStagesReachTheRobustFitsEndPoint) {
  ShotMeasurements bad = *shot_;
  const double sigma_angle = RangeNoise().angle_rad;
  bad.stations[2].value[estimation::kRangeTheta] += 60.0 * sigma_angle;
  bad.stations[4].value[estimation::kRangePsi] -= 60.0 * sigma_angle;
  bad.stations[bad.stations.size() / 2].value[estimation::kRangeTheta] += 20.0 * sigma_angle;

  FitOptions o = NoisyOptions();
  o.loss = estimation::LossKind::kHuber;
  o.loss_scale = 3.0;
  ASSERT_FALSE(o.early_stage_robust_loss);  // the default
  // Converged far enough that the end points are defined to well below 1e-3 sigma (at
  // the default 1e-10 they are to ~1e-2 sigma in the states, with chi2_nu 13).
  o.function_tolerance = 1e-14;
  FitOptions every = o;
  every.early_stage_robust_loss = true;
  const FitResult staged = Fit({bad}, truth_->aero, *free_, o, "least squares first");
  const FitResult robust = Fit({bad}, truth_->aero, *free_, every, "loss in every stage");
  ASSERT_TRUE(staged.converged) << staged.termination;
  ASSERT_TRUE(robust.converged) << robust.termination;
  std::printf("[early stages] iterations: least squares first %d, the loss in every stage %d\n",
              staged.iterations, robust.iterations);
  ASSERT_EQ(staged.aero.size(), robust.aero.size());
  for (std::size_t i = 0; i < robust.aero.size(); ++i)
    EXPECT_LT(std::abs(staged.aero[i].value - robust.aero[i].value), 1e-3 * robust.aero[i].sigma)
        << robust.aero[i].name;
  ASSERT_EQ(staged.states.size(), 1u);
  for (std::size_t k = 0; k < robust.states[0].size(); ++k) {
    const auto& a = staged.states[0][k];
    const auto& b = robust.states[0][k];
    if (b.determined) {
      EXPECT_LT(std::abs(a.value - b.value), 1e-3 * b.sigma) << b.name;
    }
  }
  EXPECT_EQ(staged.outliers.size(), robust.outliers.size());
  ExpectWithinThreeSigma(staged, TruthValues(truth_->aero, *free_), "least squares first");
}

// A 5-shot multiple fit against its own single-shot fits. The shots share the aero
// coefficients, so their Fisher informations (after each shot's state is profiled
// out) add: the multiple fit's covariance is smaller than each shot's alone.
// Shot 2 alone (8 deg, phi_aT 75 deg, p 4 rad/s, seed 1001) once failed: on the first
// arc with the aero free (8 % of the stations, two pitch cycles) the pitch damping,
// which so short an arc hardly sees, drifted from c2 = -37.5 to +5900, and the next
// arc could not be integrated. The continuation now releases a term only once its
// arc determines it (docs/estimation.md, "Initial states and convergence").
TEST(RangeFitNoise, MultipleFitSigmasBelowEverySingleShotFit) {
  const auto truth = testing::CapsuleModel();
  const auto free = CapsuleFree(truth.aero);
  const auto truth_values = TruthValues(truth.aero, free);
  const testing::ShotSpec specs[5] = {{6.0, 0.0, 2.0, 0.0, 0.0, 2.0, 200.0},
                                      {8.0, 75.0, 4.0, 0.0, 0.0, 2.0, 200.0},
                                      {10.0, 150.0, 6.0, 0.0, 0.0, 2.0, 200.0},
                                      {12.0, 225.0, 8.0, 0.0, 0.0, 2.0, 200.0},
                                      {14.0, 300.0, 10.0, 0.0, 0.0, 2.0, 200.0}};
  std::vector<ShotMeasurements> shots;
  for (int s = 0; s < 5; ++s) {
    std::mt19937 rng(1000 + s);
    shots.push_back(testing::MakeShot(std::to_string(s + 1), truth, specs[s], RangeNoise(), &rng));
  }
  // The multiple fit first, so that its numbers are printed whatever the single fits do.
  const FitResult multi = Fit(shots, truth.aero, free, NoisyOptions(), "multiple");
  ASSERT_TRUE(multi.converged) << multi.termination;
  ASSERT_TRUE(multi.usable);
  EXPECT_EQ(multi.parameters, 5 * 12 + 5);
  ExpectWithinThreeSigma(multi, truth_values, "multiple");
  ExpectReducedChiSquareNearOne(multi, "multiple");
  std::vector<FitResult> singles;
  for (int s = 0; s < 5; ++s) {
    char label[32];
    std::snprintf(label, sizeof label, "shot %d", s + 1);
    singles.push_back(Fit({shots[s]}, truth.aero, free, NoisyOptions(), label));
    ASSERT_TRUE(singles.back().converged) << label << ": " << singles.back().termination;
    ExpectWithinThreeSigma(singles.back(), truth_values, label);
  }
  for (std::size_t i = 0; i < truth_values.size(); ++i) {
    std::printf("[multiple] %-26s sigma %.4g; single/multiple:", multi.aero[i].name.c_str(),
                multi.aero[i].sigma);
    for (const auto& s : singles) std::printf(" %.2f", s.aero[i].sigma / multi.aero[i].sigma);
    std::printf("\n");
    for (int s = 0; s < 5; ++s)
      EXPECT_LT(multi.aero[i].sigma, singles[s].aero[i].sigma)
          << multi.aero[i].name << " against shot " << s + 1;
  }
}

// Nothing in this shot sees C_lp: roll is not measured, the shot starts without spin
// and the CM is on the axis, so no moment ever spins the axisymmetric capsule. C_lp
// must come back undetermined (no confident number); the others stay determined.
// With no shot measuring phi, the roll-only coefficients are held at their starting
// values and named undetermined, and so is the shot's roll angle (its data define no
// roll reference); the roll rate p0 stays free, seen through the gyroscopic coupling
// (docs/estimation.md, "Covariance and undetermined parameters").
TEST(RangeFitNoise, UnobservableRollDampingIsReportedUndetermined) {
  auto truth = testing::CapsuleModel();
  truth.r_cm_m.setZero();
  testing::ShotSpec spec;
  spec.p_rad_s = 0.0;
  testing::Noise noise = RangeNoise();
  noise.roll_measured = false;
  std::mt19937 rng(77);
  const auto shot = testing::MakeShot("1", truth, spec, noise, &rng);
  const auto free = CapsuleFree(truth.aero, /*with_clp=*/true);
  const FitResult r = Fit({shot}, truth.aero, free, NoisyOptions(), "no roll");
  for (const auto& u : r.undetermined) std::printf("[no roll] undetermined: %s\n", u.c_str());
  ASSERT_EQ(r.states.size(), 1u);
  for (const auto& p : r.states[0])
    std::printf("[no roll]   %-24s %12.6g +- %.3g\n", p.name.c_str(), p.value, p.sigma);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_EQ(r.measurements, 5 * static_cast<int>(shot.stations.size()));
  ASSERT_EQ(r.aero.size(), 6u);
  const auto& clp = r.aero.back();
  ASSERT_EQ(clp.name, "C_lp[0]");
  EXPECT_FALSE(clp.determined);
  EXPECT_TRUE(std::isnan(clp.sigma)) << clp.sigma;
  EXPECT_NE(std::find(r.undetermined.begin(), r.undetermined.end(), "C_lp[0]"),
            r.undetermined.end());
  // The roll angle is a convention, held and named; the rest of the state is
  // determined, the roll rate too (truth 0), through the gyroscopic coupling.
  EXPECT_NE(std::find(r.undetermined.begin(), r.undetermined.end(), "shot 1 attitude_x_rad"),
            r.undetermined.end());
  for (const auto& p : r.states[0])
    EXPECT_TRUE(p.determined || p.name == "shot 1 attitude_x_rad") << p.name;
  const auto& p0 = r.states[0][6];
  ASSERT_EQ(p0.name, "shot 1 p_rad_s");
  ASSERT_TRUE(std::isfinite(p0.sigma) && p0.sigma > 0);
  EXPECT_LT(std::abs(p0.value), 3.0 * p0.sigma) << p0.value << " +- " << p0.sigma;
  const auto truth_values = TruthValues(truth.aero, free);
  for (std::size_t i = 0; i + 1 < r.aero.size(); ++i) {
    const auto& a = r.aero[i];
    EXPECT_TRUE(a.determined) << a.name;
    ASSERT_TRUE(std::isfinite(a.sigma) && a.sigma > 0) << a.name;
    EXPECT_LT(std::abs(a.value - truth_values[i]), 3.0 * a.sigma)
        << a.name << ": pull " << (a.value - truth_values[i]) / a.sigma;
  }
}

// A term the data hardly see keeps its value and sigma and is flagged
// poorly_determined (docs/estimation.md: 1-sigma above half its value, information
// matrix not singular): over a 20 m arc (about two pitch cycles) the alpha^2 part of
// the pitch damping is not even known in sign (sigma ~50 against a truth of -25),
// while the static moment is known well.
TEST(RangeFitNoise, WeakTermKeepsItsValueAndSigma) {
  const auto truth = testing::CapsuleModel();
  testing::ShotSpec spec;
  spec.range_m = 20.0;
  std::mt19937 rng(4242);
  const auto shot = testing::MakeShot("1", truth, spec, RangeNoise(), &rng);
  const double inf = std::numeric_limits<double>::infinity();
  const auto& cmq = truth.aero.c_m_q_plus_alpha_dot.coefficients;
  const std::vector<FreeCoefficient> free = {
      {CurveId::kCm0T, {1}, {truth.aero.c_m0_t.coefficients[1] * 1.1}, {-inf}, {inf}},
      {CurveId::kCmqPlusAlphaDot, {0, 2}, {cmq[0] * 0.9, cmq[2] * 1.1}, {-inf, -inf}, {inf, inf}}};
  const FitResult r = Fit({shot}, truth.aero, free, NoisyOptions(), "short arc");
  ASSERT_TRUE(r.converged) << r.termination;
  ASSERT_EQ(r.aero.size(), 3u);
  for (const auto& a : r.aero)
    std::printf("[short arc] %-26s %s\n", a.name.c_str(),
                a.determined ? (a.poorly_determined ? "poorly determined" : "determined")
                             : a.why_undetermined.c_str());
  EXPECT_TRUE(r.aero[0].determined) << r.aero[0].name;
  const auto& c2 = r.aero[2];
  ASSERT_EQ(c2.name, "C_m_q_plus_alpha_dot[2]");
  // Weak but not rank-deficient: the value and its finite sigma stay, flagged.
  EXPECT_TRUE(c2.determined) << c2.why_undetermined;
  ASSERT_TRUE(std::isfinite(c2.sigma));
  EXPECT_GT(c2.sigma, 0.5 * std::fabs(c2.value));
  EXPECT_TRUE(c2.poorly_determined);
  EXPECT_TRUE(std::isfinite(c2.value));
  // The truth lies within 3 sigma of the weak estimate: the sigma is honest.
  EXPECT_LT(std::fabs(c2.value - cmq[2]), 3.0 * c2.sigma) << c2.value << " +- " << c2.sigma;
  EXPECT_FALSE(r.aero[0].poorly_determined);
  EXPECT_EQ(std::find(r.undetermined.begin(), r.undetermined.end(), c2.name), r.undetermined.end());
}

}  // namespace range_fit_noise_test
}  // namespace aerofit

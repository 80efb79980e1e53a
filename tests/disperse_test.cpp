// `aerofit disperse` (issue 13, item 4): the draws against the covariance they come
// from (chi-square), the Monte Carlo spread against the linearised one (J C J^T with
// J by central differences of flights made here, not by the job), translation
// invariance of a flat planet for a position dispersion, the same result on any
// number of threads and in any split of the samples, and each bad input.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "aerofit/data/input_error.hpp"
#include "aerofit/dynamics/simulate.hpp"
#include "aerofit/estimation/dispersion/sample_statistics.hpp"
#include "aerofit/jobs/disperse_job.hpp"
#include "aerofit/jobs/fit_inputs.hpp"
#include "aerofit/jobs/fit_job.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/reconstruct_job.hpp"
#include "app_run.hpp"
#include "dynamics/derived.hpp"
#include "estimation/toolkit/gaussian_draws.hpp"

namespace aerofit {
namespace disperse_test {

namespace fs = std::filesystem;
const fs::path kCase = fs::path(AEROFIT_SOURCE_DIR) / "cases/capsule_range/capsule_range.yaml";

// Sum over N draws of the Mahalanobis distance d^2 = x^T C^-1 x: chi-square with
// N p degrees of freedom when the draws are N(0, C). Returns it in standard
// deviations of that distribution from its mean.
double ChiSquareDeviation(const Eigen::MatrixXd& deviations, const Eigen::MatrixXd& covariance) {
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  double sum = 0.0;
  for (Eigen::Index s = 0; s < deviations.rows(); ++s)
    sum += deviations.row(s) * llt.solve(deviations.row(s).transpose());
  const double dof = static_cast<double>(deviations.rows() * deviations.cols());
  return (sum - dof) / std::sqrt(2.0 * dof);
}

// Each entry of the sample covariance of `deviations` (about zero) against C, in
// its standard errors sqrt((C_ii C_jj + C_ij^2) / N): the largest.
double WorstCovarianceError(const Eigen::MatrixXd& deviations, const Eigen::MatrixXd& c) {
  const double n = static_cast<double>(deviations.rows());
  const Eigen::MatrixXd sample = deviations.transpose() * deviations / n;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < c.rows(); ++i)
    for (Eigen::Index j = 0; j < c.cols(); ++j)
      worst = std::max(worst, std::abs(sample(i, j) - c(i, j)) /
                                  std::sqrt((c(i, i) * c(j, j) + c(i, j) * c(i, j)) / n));
  return worst;
}

Eigen::MatrixXd CorrelatedCovariance() {
  Eigen::MatrixXd c(4, 4);
  const Eigen::Vector4d sigma(2.0, 0.5, 1e-3, 30.0);
  const double rho[4][4] = {
      {1, 0.8, -0.3, 0.1}, {0.8, 1, 0.2, 0.0}, {-0.3, 0.2, 1, -0.6}, {0.1, 0.0, -0.6, 1}};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) c(i, j) = sigma[i] * sigma[j] * rho[i][j];
  return c;
}

TEST(GaussianDraws, SampleCovarianceIsTheCovarianceByChiSquare) {
  const Eigen::MatrixXd c = CorrelatedCovariance();
  estimation::GaussianDraws draws;
  std::string error;
  ASSERT_TRUE(draws.Factor(c, &error)) << error;
  const int n = 20000;
  Eigen::MatrixXd x(n, 4);
  for (int s = 0; s < n; ++s) {
    std::mt19937_64 rng = estimation::SampleGenerator(7, s);
    x.row(s) = draws.Draw(Eigen::VectorXd::Zero(4), &rng).transpose();
  }
  // 5 standard deviations: a false alarm once in 1.7 million runs.
  EXPECT_LT(std::abs(ChiSquareDeviation(x, c)), 5.0);
  EXPECT_LT(WorstCovarianceError(x, c), 5.0);
  // The mean: each component within 5 of its standard errors sigma / sqrt(N).
  for (int i = 0; i < 4; ++i)
    EXPECT_LT(std::abs(x.col(i).mean()), 5.0 * std::sqrt(c(i, i) / n)) << i;
}

TEST(GaussianDraws, SemiDefiniteCovarianceDrawsNothingAlongItsNullDirection) {
  // C = v v^T + w w^T in 3 dimensions: rank 2, null direction v x w.
  const Eigen::Vector3d v(1.0, 2.0, 0.5), w(-0.3, 0.1, 1.0);
  const Eigen::Matrix3d c = v * v.transpose() + w * w.transpose();
  estimation::GaussianDraws draws;
  std::string error;
  ASSERT_TRUE(draws.Factor(c, &error)) << error;
  const Eigen::Vector3d null = v.cross(w).normalized();
  for (int s = 0; s < 100; ++s) {
    std::mt19937_64 rng = estimation::SampleGenerator(3, s);
    const Eigen::VectorXd x = draws.Draw(Eigen::VectorXd::Zero(3), &rng);
    EXPECT_LT(std::abs(null.dot(x)), 1e-12 * c.norm()) << s;
  }
}

TEST(GaussianDraws, NotPositiveSemiDefiniteIsRefused) {
  // Pairwise correlations each possible, together impossible (an eigenvalue of -0.8).
  Eigen::Matrix3d c;
  c << 1, 0.9, -0.9, 0.9, 1, 0.9, -0.9, 0.9, 1;
  estimation::GaussianDraws draws;
  std::string error;
  EXPECT_FALSE(draws.Factor(c, &error));
  EXPECT_NE(error.find("not positive semi-definite"), std::string::npos) << error;
  c(0, 1) = 0.5;  // and one that is not symmetric
  EXPECT_FALSE(draws.Factor(c, &error));
  EXPECT_NE(error.find("not symmetric"), std::string::npos) << error;
}

TEST(GaussianDraws, SampleNumbersDependOnSeedAndIndexOnly) {
  std::mt19937_64 a = estimation::SampleGenerator(11, 5), b = estimation::SampleGenerator(11, 5);
  std::mt19937_64 c = estimation::SampleGenerator(11, 6), d = estimation::SampleGenerator(12, 5);
  const double x = estimation::StandardNormal(&a);
  EXPECT_EQ(x, estimation::StandardNormal(&b));
  EXPECT_NE(x, estimation::StandardNormal(&c));
  EXPECT_NE(x, estimation::StandardNormal(&d));
}

TEST(DisperseEnvelope, PercentilesAreNumpysLinearOnesOverTheFiniteValues) {
  std::vector<double> v{4.0, NAN, 1.0, 3.0, 2.0, INFINITY, 5.0};
  // numpy.percentile([1, 2, 3, 4, 5], [1, 5, 50, 95, 99]) = 1.04, 1.2, 3, 4.8, 4.96
  const auto p = estimation::Percentiles(v, jobs::kEnvelopePercentiles);
  const double expected[] = {1.04, 1.2, 3.0, 4.8, 4.96};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(p[k], expected[k], 1e-12) << k;
  std::vector<double> none{NAN};
  EXPECT_TRUE(std::isnan(estimation::Percentiles(none, jobs::kEnvelopePercentiles)[2]));
  EXPECT_EQ(estimation::PercentileLabel(1.0), "01");
  EXPECT_EQ(estimation::PercentileLabel(99.0), "99");
}

// The default case fitted once per test (each test is its own process under ctest).
class DisperseFit : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::FreshTempDir("aerofit_disperse");
    const jobs::FitRun fit = jobs::FitCaseAt(kCase.string(), 1);
    ASSERT_TRUE(fit.result.converged);
    jobs::WriteFitChecked(fit, dir_ / "fit");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A copy of the case's folder in the test's own, its case with `block` appended
  // as its dispersions.
  std::string CaseWith(const std::string& block) {
    const fs::path copy = dir_ / "case";
    fs::remove_all(copy);
    fs::copy(kCase.parent_path(), copy, fs::copy_options::recursive);
    std::ofstream(copy / kCase.filename(), std::ios::app) << "\n" << block;
    return (copy / kCase.filename()).string();
  }

  fs::path dir_;
};

TEST_F(DisperseFit, DrawnTermsHaveTheFitsCovariance) {
  jobs::DisperseInputs in = jobs::ReadDisperseInputs(kCase.string(), (dir_ / "fit").string());
  in.flights.resize(1);  // the draws do not depend on the shots flown
  jobs::DisperseOptions o;
  o.samples = 3000;
  o.seed = 42;
  const jobs::DisperseRun run = jobs::Disperse(in, o);
  ASSERT_EQ(run.Samples(), 3000);
  Eigen::MatrixXd dev = run.aero_draws;
  for (std::size_t k = 0; k < in.terms.size(); ++k) dev.col(k).array() -= in.terms[k].value;
  EXPECT_LT(std::abs(ChiSquareDeviation(dev, in.covariance)), 5.0);
  EXPECT_LT(WorstCovarianceError(dev, in.covariance), 5.0);
  // The covariance is the fit's: its diagonal the sigmas of fit_summary.json.
  for (std::size_t k = 0; k < in.terms.size(); ++k)
    EXPECT_DOUBLE_EQ(std::sqrt(in.covariance(k, k)), in.terms[k].sigma) << in.terms[k].name;
}

// At the last station of a shot: y, z and alpha_T.
std::array<double, 3> LastStation(const jobs::DispersedFlight& shot,
                                  const dynamics::VehicleModel<double>& model,
                                  const dynamics::SimulationSettings& settings) {
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;
  plan.times_s = {shot.times_s.back()};
  plan.t_end_s = plan.times_s.back();
  const dynamics::SimulationResult r =
      dynamics::Simulate(model, shot.start.t0_s, shot.start.x, plan, settings);
  EXPECT_TRUE(r.ok());
  for (const auto& smp : r.samples)
    if (smp.kind == dynamics::SampleKind::kTime) {
      const auto f = dynamics::ComputeFlightQuantities(model, smp.x);
      return {smp.x[1], smp.x[2], f.alpha_total_rad * 180.0 / M_PI};
    }
  ADD_FAILURE() << "no sample at the last station";
  return {};
}

TEST_F(DisperseFit, SpreadMatchesTheLinearisedOneForTheFitsSmallCovariance) {
  jobs::DisperseInputs in = jobs::ReadDisperseInputs(kCase.string(), (dir_ / "fit").string());
  in.flights.resize(1);
  jobs::DisperseOptions o;
  o.samples = 2000;
  const jobs::DisperseRun run = jobs::Disperse(in, o);
  ASSERT_EQ(run.FailedSamples(), 0);

  // J: central differences of the flight in each term, +-0.5 sigma, flown here with
  // the database written term by term (not through the job's draws), with the
  // replay's settings (jobs::ReplaySettings of the case: the inputs' own).
  const jobs::DispersedFlight& shot = in.flights[0];
  const dynamics::SimulationSettings settings = in.settings;
  const std::size_t p = in.terms.size();
  Eigen::MatrixXd jac(3, p);
  for (std::size_t k = 0; k < p; ++k) {
    std::array<double, 3> side[2];
    for (int s = 0; s < 2; ++s) {
      dynamics::VehicleModel<double> model = shot.model;
      model.aero = in.database;
      estimation::FreeCoefficient f;
      f.curve = in.terms[k].curve;
      f.terms = {in.terms[k].term};
      const double h = (s ? 0.5 : -0.5) * in.terms[k].sigma;
      const double v = in.terms[k].value + h;
      estimation::ApplyFreeCoefficient(f, &v, &model.aero);
      if (in.tie_yaw_to_pitch) estimation::TieYawToPitch(&model.aero);
      side[s] = LastStation(shot, model, settings);
    }
    for (int q = 0; q < 3; ++q) jac(q, k) = (side[1][q] - side[0][q]) / in.terms[k].sigma;
  }
  const Eigen::Matrix3d linear = jac * in.covariance * jac.transpose();
  const int qs[3] = {jobs::kDispersedY, jobs::kDispersedZ, jobs::kDispersedAlphaTotal};
  const int last = run.shots[0].Times() - 1;
  for (int q = 0; q < 3; ++q) {
    std::vector<double> v;
    for (int s = 0; s < run.Samples(); ++s) v.push_back(run.shots[0].Value(s, last, qs[q]));
    const estimation::SampleMoments m = estimation::MomentsOf(v);
    // The sample variance's relative standard error is sqrt(2 / (N - 1)) = 3.2 %;
    // 5 of them, with room for the flight's curvature over 1 sigma.
    const double ratio = m.sd * m.sd / linear(q, q);
    EXPECT_NEAR(ratio, 1.0, 5.0 * std::sqrt(2.0 / (run.Samples() - 1)))
        << jobs::DispersedQuantityName(qs[q]) << ": Monte Carlo sd " << m.sd << ", linearised "
        << std::sqrt(linear(q, q));
  }
}

TEST_F(DisperseFit, PositionDispersionTranslatesTheFlightOnAFlatPlanet) {
  // A constant atmosphere and uniform gravity: moving the start in x or y moves the
  // whole flight by as much (the equations do not see X_P or Y_P). Up to the
  // integration's error control, which scales with |X_P| (relative tolerance 1e-9 of
  // 200 m a step) and so steps a shifted flight a little differently: 1e-6 m and
  // 1e-6 deg, 1e4 below the dispersion itself.
  const std::string c =
      CaseWith("dispersions:\n  aero: none\n  initial_state:\n    position_m: [0.05, 0.02, 0]\n");
  jobs::DisperseOptions o;
  o.samples = 20;
  const jobs::DisperseRun run = jobs::DisperseAt(c, (dir_ / "fit").string(), o);
  for (std::size_t j = 0; j < run.shots.size(); ++j) {
    const jobs::DispersedShot& shot = run.shots[j];
    for (int s = 0; s < run.Samples(); ++s)
      for (int g = 0; g < shot.Times(); ++g) {
        const double* nominal = &shot.nominal[g * jobs::kDispersedQuantities];
        EXPECT_NEAR(shot.Value(s, g, jobs::kDispersedX) - nominal[jobs::kDispersedX],
                    run.deviations[s][j].state[0], 1e-6);
        EXPECT_NEAR(shot.Value(s, g, jobs::kDispersedY) - nominal[jobs::kDispersedY],
                    run.deviations[s][j].state[1], 1e-6);
        EXPECT_NEAR(shot.Value(s, g, jobs::kDispersedAlphaTotal),
                    nominal[jobs::kDispersedAlphaTotal], 1e-6);
      }
  }
}

TEST_F(DisperseFit, SameSeedSameResultOnAnyThreadsAndInAnySplit) {
  const std::string c = CaseWith(
      "dispersions:\n  initial_state:\n    velocity_m_s: 0.5\n    attitude_deg: 0.3\n"
      "  density_relative: 0.02\n  mass_relative: 0.01\n  wind:\n    east_m_s: 2\n");
  jobs::DisperseOptions o;
  o.samples = 24;
  o.seed = 9;
  o.threads = 1;
  const jobs::DisperseRun one = jobs::DisperseAt(c, (dir_ / "fit").string(), o);
  o.threads = 2;
  const jobs::DisperseRun two = jobs::DisperseAt(c, (dir_ / "fit").string(), o);
  ASSERT_EQ(one.FailedSamples(), 0);
  for (std::size_t j = 0; j < one.shots.size(); ++j) {
    EXPECT_EQ(one.EnvelopeCsv(j), two.EnvelopeCsv(j));
    EXPECT_EQ(one.ScatterCsv(j), two.ScatterCsv(j));
  }
  EXPECT_EQ(one.SummaryJson(), two.SummaryJson());
  // Samples 10-23 on their own are the same numbers as in the whole study.
  o.first_sample = 10;
  const jobs::DisperseRun part = jobs::DisperseAt(c, (dir_ / "fit").string(), o);
  ASSERT_EQ(part.Samples(), 14);
  for (std::size_t j = 0; j < one.shots.size(); ++j)
    for (int s = 0; s < part.Samples(); ++s)
      for (int g = 0; g < one.shots[j].Times(); ++g)
        for (int q = 0; q < jobs::kDispersedQuantities; ++q)
          ASSERT_EQ(part.shots[j].Value(s, g, q), one.shots[j].Value(s + 10, g, q));
  // Gathered as MPI gathers the ranks' parts: [0, 10) and [10, 24) packed and
  // appended are the whole study, file for file.
  o.first_sample = 0;
  o.count = 10;
  jobs::DisperseRun head = jobs::DisperseAt(c, (dir_ / "fit").string(), o);
  jobs::AppendPackedSamples(jobs::PackedSamples(part), part.Samples(), part.failures, &head);
  for (std::size_t j = 0; j < one.shots.size(); ++j) {
    EXPECT_EQ(head.EnvelopeCsv(j), one.EnvelopeCsv(j));
    EXPECT_EQ(head.ScatterCsv(j), one.ScatterCsv(j));
  }
  EXPECT_EQ(head.SummaryJson(), one.SummaryJson());
  EXPECT_THROW(jobs::AppendPackedSamples({1.0, 2.0}, 1, {}, &head), std::invalid_argument);
  o.count = -1;
  // Another seed is another study.
  o.first_sample = 0;
  o.seed = 10;
  EXPECT_NE(jobs::DisperseAt(c, (dir_ / "fit").string(), o).ScatterCsv(0), one.ScatterCsv(0));
}

TEST_F(DisperseFit, CommandWritesEveryFileAndRefusesBadInput) {
  const auto r = testing::RunAerofit(
      dir_, "disperse " + kCase.string() + " --from fit -o out --samples 50 --sample-files");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"envelope_shot1.csv", "scatter_shot5.csv", "disperse_summary.json",
                        "samples/sample_49_shot3.csv"})
    EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / f)) << f;
  const auto zero =
      testing::RunAerofit(dir_, "disperse " + kCase.string() + " --from fit -o o2 --samples 0");
  EXPECT_EQ(zero.status, 2);
  EXPECT_NE(zero.err.find("--samples"), std::string::npos) << zero.err;
  EXPECT_FALSE(fs::exists(dir_ / "o2"));
  const auto none =
      testing::RunAerofit(dir_, "disperse " + kCase.string() + " --from nowhere -o o3");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("nowhere"), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(dir_ / "o3"));
}

// A copy of the fit's folder whose fit_summary.json has `from` replaced by `to`.
fs::path Doctored(const fs::path& fit, const fs::path& dir, const std::string& from,
                  const std::string& to) {
  fs::create_directories(dir);
  for (const char* f : {"fitted.aero.yaml", "fitted_states.yaml"}) fs::copy_file(fit / f, dir / f);
  std::string text = testing::Read(fit / "fit_summary.json");
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  std::ofstream(dir / "fit_summary.json") << text;
  return dir;
}

TEST_F(DisperseFit, FitThatIsNotUsableIsBadInputNamingTheKey) {
  const auto expect_bad = [&](const fs::path& from, const std::string& key) {
    try {
      jobs::ReadDisperseInputs(kCase.string(), from.string());
      ADD_FAILURE() << "no error for " << key;
    } catch (const data::InputError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
      EXPECT_EQ(fs::path(e.file()).filename(), "fit_summary.json") << e.what();
    }
  };
  expect_bad(Doctored(dir_ / "fit", dir_ / "a", "\"converged\": true", "\"converged\": false"),
             "converged");
  expect_bad(Doctored(dir_ / "fit", dir_ / "b", "\"covariance_computed\": true",
                      "\"covariance_computed\": false"),
             "covariance_computed");
  // An undetermined term: no distribution to draw it from.
  const std::string summary = testing::Read(dir_ / "fit" / "fit_summary.json");
  const std::smatch m = [&] {
    std::smatch sm;
    std::regex_search(summary, sm, std::regex("\"sigma\": [-0-9.e+]+"));
    return sm;
  }();
  ASSERT_FALSE(m.empty());
  expect_bad(Doctored(dir_ / "fit", dir_ / "c", m.str(), "\"sigma\": null"), "parameters[0].sigma");
}

TEST_F(DisperseFit, SummaryWhoseCorrelationIsNotPositiveSemiDefiniteNamesItsLine) {
  // The first three terms pairwise correlated by +-0.95 in fit_summary.json's matrix
  // (each row on its own line, as the fit writes it).
  std::string text = testing::Read(dir_ / "fit" / "fit_summary.json");
  std::vector<std::string> lines;
  for (std::stringstream in(text); std::getline(in, text);) lines.push_back(text);
  std::size_t at = 0;
  while (at < lines.size() && lines[at].find("\"matrix\": [") == std::string::npos) ++at;
  ASSERT_LT(at + 3, lines.size());
  const double rho[3][3] = {{1, 0.95, -0.95}, {0.95, 1, 0.95}, {-0.95, 0.95, 1}};
  for (int i = 0; i < 3; ++i) {
    std::string& row = lines[at + 1 + i];
    const std::size_t open = row.find('['), close = row.find(']');
    std::vector<std::string> cells;
    std::stringstream cs(row.substr(open + 1, close - open - 1));
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    for (int j = 0; j < 3; ++j) cells[j] = std::to_string(rho[i][j]);
    std::string joined;
    for (std::size_t k = 0; k < cells.size(); ++k) joined += (k ? ", " : "") + cells[k];
    row = row.substr(0, open + 1) + joined + row.substr(close);
  }
  const fs::path bad = dir_ / "bad";
  fs::create_directories(bad);
  for (const char* f : {"fitted.aero.yaml", "fitted_states.yaml"})
    fs::copy_file(dir_ / "fit" / f, bad / f);
  {
    std::ofstream out(bad / "fit_summary.json");
    for (const std::string& l : lines) out << l << "\n";
  }
  try {
    jobs::ReadDisperseInputs(kCase.string(), bad.string());
    ADD_FAILURE() << "no error";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.key(), "correlation.matrix") << e.what();
    EXPECT_EQ(e.line(), static_cast<int>(at + 1)) << e.what();
    EXPECT_NE(e.message().find("not positive semi-definite"), std::string::npos) << e.what();
  }
}

TEST_F(DisperseFit, CorrelationThatIsNotPositiveSemiDefiniteIsBadInput) {
  // Three terms pairwise correlated by +-0.95 as no covariance can be.
  jobs::DisperseInputs in = jobs::ReadDisperseInputs(kCase.string(), (dir_ / "fit").string());
  ASSERT_GE(in.terms.size(), 3u);
  const double rho[3][3] = {{1, 0.95, -0.95}, {0.95, 1, 0.95}, {-0.95, 0.95, 1}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      in.covariance(i, j) = rho[i][j] * in.terms[i].sigma * in.terms[j].sigma;
  in.flights.resize(1);
  try {
    jobs::Disperse(in, jobs::DisperseOptions{});
    ADD_FAILURE() << "no error";
  } catch (const jobs::JobError& e) {
    EXPECT_EQ(e.kind(), jobs::JobError::Kind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("fit_summary.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not positive semi-definite"), std::string::npos)
        << e.what();
  }
}

// From a reconstruction (cases/capsule_descent, its 60 s descent): each flight starts
// from the best-estimate state at its first sample, with the reconstructed database,
// density scale and wind; the nominal flight is the reconstruction's own trajectory
// (its segments are joined to 0.1 m and 1e-3 m/s by the continuity residuals, so one
// integration from the first state stays on it), and the samples spread about it.
TEST(DisperseReconstruction, FliesTheFlightFromItsFirstStateAndSpreadsAboutIt) {
  const fs::path dir = testing::FreshTempDir("aerofit_disperse_rec");
  const fs::path flight_case =
      fs::path(AEROFIT_SOURCE_DIR) / "cases/capsule_descent/capsule_descent.yaml";
  const jobs::ReconstructRun rec = jobs::ReconstructCaseAt(flight_case.string(), false, 0);
  ASSERT_TRUE(rec.result.converged);
  jobs::WriteReconstructChecked(rec, dir / "rec");
  jobs::DisperseOptions o;
  o.samples = 40;
  const jobs::DisperseRun run = jobs::DisperseAt(flight_case.string(), (dir / "rec").string(), o);
  EXPECT_EQ(run.inputs.kind, "reconstruct");
  ASSERT_EQ(run.shots.size(), 1u);
  EXPECT_EQ(run.FailedSamples(), 0);
  const jobs::DispersedShot& shot = run.shots[0];
  EXPECT_LE(shot.Times(), jobs::kMaxFlightTimes);
  EXPECT_EQ(shot.times_s.back(), rec.result.trajectories[0].back().t_s);
  EXPECT_EQ(run.inputs.terms.size(), rec.result.aero.size());
  // The nominal flight against the reconstruction's trajectory at the same times.
  std::size_t k = 0;
  double worst_m = 0.0, worst_mach = 0.0;
  for (int g = 0; g < shot.Times(); ++g) {
    while (rec.result.trajectories[0][k].t_s < shot.times_s[g]) ++k;
    const auto& pt = rec.result.trajectories[0][k];
    ASSERT_EQ(pt.t_s, shot.times_s[g]);
    const double* nominal = &shot.nominal[g * jobs::kDispersedQuantities];
    worst_m = std::max(worst_m, std::abs(nominal[jobs::kDispersedAltitude] - pt.altitude_m));
    worst_mach = std::max(worst_mach, std::abs(nominal[jobs::kDispersedMach] - pt.mach));
  }
  // 20 joins of 0.1 m each, through 60 s: a few metres at most against 48 km, and its
  // Mach to 1e-3 (the position data's own noise is 5 m).
  EXPECT_LT(worst_m, 10.0);
  EXPECT_LT(worst_mach, 1e-3);
  // The samples spread: the altitude at the last sample moves by more than rounding,
  // and its spread is of the order of the trajectory's own 1-sigma there.
  std::vector<double> h;
  for (int s = 0; s < run.Samples(); ++s)
    h.push_back(shot.Value(s, shot.Times() - 1, jobs::kDispersedAltitude));
  const estimation::SampleMoments m = estimation::MomentsOf(h);
  const double sigma_h = rec.result.trajectories[0].back().altitude_sigma_m;
  EXPECT_GT(m.sd, 1e-3);
  // The study draws the aero terms only (the reconstruction's covariance of the
  // states, biases and wind is not drawn), so its spread is below the trajectory's
  // full 1-sigma, which has all of them.
  EXPECT_LT(m.sd, 3.0 * sigma_h) << "sd " << m.sd << " m, trajectory 1-sigma " << sigma_h << " m";
  fs::remove_all(dir);
}

}  // namespace disperse_test
}  // namespace aerofit

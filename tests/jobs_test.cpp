// The jobs library called in-process (docs/library.md), as the Python module and a
// user's program call it: errors of each kind, the guard on a library caller's
// writes, and the command's files made from the same result.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "aerofit/data/case_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/jobs/campaign_job.hpp"
#include "aerofit/jobs/fit_job.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/reconstruct_job.hpp"
#include "aerofit/jobs/replay_job.hpp"
#include "aerofit/jobs/simulate_job.hpp"
#include "aerofit/jobs/validate_job.hpp"
#include "estimation/toolkit/memory_estimate.hpp"
#include "tests/app_run.hpp"

namespace aerofit {
namespace jobs_test {

namespace fs = std::filesystem;
using testing::Read;
using testing::RunAerofit;
using testing::ScopedTempDir;

const fs::path kCases = fs::path(AEROFIT_SOURCE_DIR) / "cases";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void WriteText(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// The capsule shot with theta = 90 deg in Euler angles: the singularity of that form,
// where the integration fails.
TEST(Jobs, FailedIntegrationIsAJobErrorOfKindFailed) {
  const ScopedTempDir tmp("jobs_failed");
  const fs::path& dir = tmp.path();
  fs::copy_file(kCases / "capsule" / "capsule.aero.yaml", dir / "capsule.aero.yaml");
  std::string text = Read(kCases / "capsule" / "capsule.yaml");
  text = Replace(text, "theta_deg: 8.682203901046167", "theta_deg: 90");
  text = Replace(text, "attitude: quaternion", "attitude: euler");
  WriteText(dir / "capsule.yaml", text);
  const data::CaseFile c = data::ReadCase((dir / "capsule.yaml").string());
  try {
    jobs::Simulate(c);
    FAIL() << "the integration should have failed";
  } catch (const jobs::JobError& e) {
    EXPECT_EQ(e.kind(), jobs::JobError::Kind::kFailed);
    EXPECT_EQ(std::string(e.what()).rfind("capsule: integration failed", 0), 0u) << e.what();
  }
}

// What `aerofit simulate` writes is the job's result: the same trajectory, byte for byte.
TEST(Jobs, SimulateGivesTheCommandsTrajectory) {
  const ScopedTempDir tmp("jobs_simulate");
  const fs::path& dir = tmp.path();
  const std::string case_path = (kCases / "capsule" / "capsule.yaml").string();
  const jobs::SimulateRun run = jobs::Simulate(data::ReadCase(case_path));
  const testing::RunResult r = RunAerofit(dir, "simulate '" + case_path + "' -o out");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Read(dir / "out" / "trajectory.csv"), run.TrajectoryCsv());
  // Its report is the command's, which adds only the files written.
  EXPECT_EQ(r.out.rfind(run.FullReport().substr(0, run.FullReport().find("right-hand")), 0), 0u)
      << r.out;
  ASSERT_EQ(run.trajectory.values.size() + 1, data::TrajectoryColumns().size());
  EXPECT_EQ(run.trajectory.rows(), run.trajectory.values[0].size());
}

// A one-shot fit case whose range data file is named residuals.csv, an output of a
// fit; two iterations, on one thread: what is tested is what the job does with the
// result, not the fit (which stops unconverged).
fs::path OneShotCaseWithDataNamedResiduals(const fs::path& dir) {
  const fs::path range = kCases / "capsule_range";
  fs::copy_file(range / "start.aero.yaml", dir / "start.aero.yaml");
  fs::copy_file(range / "shot1.csv", dir / "residuals.csv");
  std::string text = Replace(Read(range / "capsule_range.yaml"), "settings:\n",
                             "settings:\n  max_iterations: 2\n  threads: 1\n");
  text = text.substr(0, text.find("shots:")) + "shots:\n  - {id: shot1, data: residuals.csv}\n";
  WriteText(dir / "case.yaml", text);
  return dir / "case.yaml";
}

TEST(Jobs, WriteNeverReplacesAFileTheFitRead) {
  const ScopedTempDir tmp("jobs_guard");
  const fs::path& dir = tmp.path();
  const fs::path case_path = OneShotCaseWithDataNamedResiduals(dir);
  const std::string data_before = Read(dir / "residuals.csv");
  const jobs::FitRun run = jobs::FitCaseAt(case_path.string(), 1);
  EXPECT_FALSE(run.input_files.empty());
  try {
    jobs::WriteFitChecked(run, dir);
    FAIL() << "writing residuals.csv over the range data should be refused";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.key(), "dir") << e.what();
    EXPECT_NE(e.message().find("residuals.csv"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Read(dir / "residuals.csv"), data_before);
  EXPECT_FALSE(fs::exists(dir / "fit_summary.json"));
  // Into another folder it writes, and the summary is the result's.
  jobs::WriteFitChecked(run, dir / "out");
  EXPECT_EQ(Read(dir / "out" / "fit_summary.json"), run.SummaryJson());
  EXPECT_EQ(Read(dir / "out" / "residuals.csv"), run.ResidualsCsv());
}

TEST(Jobs, MemoryRefusalIsBadInputBeforeTheFitRuns) {
  const ScopedTempDir tmp("jobs_memory");
  const fs::path& dir = tmp.path();
  const fs::path case_path = OneShotCaseWithDataNamedResiduals(dir);
  const std::uint64_t limit = estimation::MemoryLimit();
  estimation::SetMemoryLimit(1);
  try {
    jobs::FitCaseAt(case_path.string());
    ADD_FAILURE() << "a limit of 1 byte should refuse the fit";
  } catch (const jobs::JobError& e) {
    EXPECT_EQ(e.kind(), jobs::JobError::Kind::kBadInput);
    EXPECT_EQ(std::string(e.what()).rfind(case_path.string() + ": the fit needs about", 0), 0u)
        << e.what();
  }
  estimation::SetMemoryLimit(limit);
}

TEST(Jobs, ACampaignIsNotOneFit) {  // FitCampaignAt fits it
  try {
    jobs::FitCaseAt((kCases / "basic_finner_campaign" / "basic_finner_campaign.yaml").string());
    FAIL() << "a campaign of groups should be refused";
  } catch (const jobs::JobError& e) {
    EXPECT_EQ(e.kind(), jobs::JobError::Kind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("groups"), std::string::npos) << e.what();
  }
}

TEST(Jobs, BadCaseIsAnInputErrorWithItsLineAndKey) {
  const ScopedTempDir tmp("jobs_bad");
  const fs::path& dir = tmp.path();
  const fs::path case_path = OneShotCaseWithDataNamedResiduals(dir);
  WriteText(case_path, Replace(Read(case_path), "mass_kg: 0.092", "mass_kg: -1"));
  try {
    jobs::FitCaseAt(case_path.string());
    FAIL() << "a negative mass should be refused";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.file(), case_path.string());
    EXPECT_GT(e.line(), 0);
    EXPECT_EQ(e.key(), "vehicle.mass_kg");
  }
}

// Replay: a states file that is not there is bad input naming it; a shot without a
// fitted state is a failed run naming the shot; the writer never replaces an input.
TEST(Jobs, ReplayErrorsAndGuard) {
  const ScopedTempDir tmp("jobs_replay");
  const fs::path& dir = tmp.path();
  const fs::path case_path = OneShotCaseWithDataNamedResiduals(dir);
  const std::string db = (dir / "start.aero.yaml").string();
  try {
    jobs::ReplayAt(case_path.string(), db);  // no fitted_states.yaml beside the database
    FAIL() << "a missing states file is bad input";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.file(), (dir / "fitted_states.yaml").string());
    EXPECT_NE(e.message().find("no such file"), std::string::npos);
  }
  // A replay of the fit's own states (two iterations from the start database).
  const jobs::FitRun fit = jobs::FitCaseAt(case_path.string(), 1);
  WriteText(dir / "fitted_states.yaml", fit.FittedStatesYaml());
  const jobs::ReplayRun run = jobs::ReplayAt(case_path.string(), db);
  const jobs::ReplayInputs in = jobs::ReadReplayInputs(case_path.string(), db);
  try {
    jobs::Replay(in.fit_case, in.database.database, {}, db);
    ADD_FAILURE() << "a shot without its state cannot be replayed";
  } catch (const jobs::JobError& e) {
    EXPECT_EQ(e.kind(), jobs::JobError::Kind::kFailed);
    EXPECT_NE(std::string(e.what()).find("shot shot1: no fitted initial state"), std::string::npos)
        << e.what();
  }
  ASSERT_EQ(run.shots.size(), 1u);
  EXPECT_EQ(run.residuals.size(), fit.result.residuals.size());
  EXPECT_GT(run.MeasuredValues(), 0);
  EXPECT_TRUE(std::isfinite(run.ChiSquare()));
  // The states given in a file named replay_residuals.csv: a replay into their folder
  // would replace them, and is refused with nothing written.
  fs::copy_file(dir / "fitted_states.yaml", dir / jobs::kReplayResidualsFile);
  const jobs::ReplayRun odd =
      jobs::ReplayAt(case_path.string(), db, (dir / jobs::kReplayResidualsFile).string());
  try {
    jobs::WriteReplayChecked(odd, dir);
    ADD_FAILURE() << "writing replay_residuals.csv over the states should be refused";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.key(), "dir") << e.what();
  }
  EXPECT_EQ(Read(dir / jobs::kReplayResidualsFile), fit.FittedStatesYaml());
  EXPECT_FALSE(fs::exists(dir / "replay_shot1.csv"));
  jobs::WriteReplayChecked(run, dir / "out");
  EXPECT_EQ(Read(dir / "out" / jobs::kReplayResidualsFile), run.ResidualsCsv());
}

// Validate: the kind follows the case; a tolerance that is not positive is bad input.
TEST(Jobs, ValidateKindsAndTolerance) {
  const jobs::ValidateInputs flight = jobs::ReadValidateInputs(
      (kCases / "capsule_descent" / "capsule_descent.yaml").string(),
      (kCases / "capsule_descent" / "truth" / "capsule_descent.aero.yaml").string());
  EXPECT_EQ(flight.kind, jobs::ValidateKind::kFlight);
  EXPECT_TRUE(flight.flight_case.has_value());
  EXPECT_FALSE(flight.files.empty());
  const jobs::ValidateInputs range =
      jobs::ReadValidateInputs((kCases / "capsule_range" / "capsule_range.yaml").string(),
                               (kCases / "capsule_range" / "truth" / "capsule.aero.yaml").string());
  EXPECT_EQ(range.kind, jobs::ValidateKind::kRange);
  EXPECT_TRUE(range.range_inputs.free.empty());  // the database is held
  for (const double tolerance : {0.0, -1.0, std::nan("")}) {
    try {
      jobs::Validate(range, tolerance);
      ADD_FAILURE() << "tolerance " << tolerance << " should be refused";
    } catch (const jobs::JobError& e) {
      EXPECT_EQ(e.kind(), jobs::JobError::Kind::kBadInput);
    }
  }
}

TEST(Jobs, ReconstructMemoryRefusalIsBadInput) {
  const std::string case_path = (kCases / "capsule_descent" / "capsule_descent.yaml").string();
  const std::uint64_t limit = estimation::MemoryLimit();
  estimation::SetMemoryLimit(1);
  try {
    jobs::ReconstructCaseAt(case_path);
    ADD_FAILURE() << "a limit of 1 byte should refuse the reconstruction";
  } catch (const jobs::JobError& e) {
    EXPECT_EQ(e.kind(), jobs::JobError::Kind::kBadInput);
    EXPECT_EQ(std::string(e.what()).rfind(case_path + ": the reconstruction needs about", 0), 0u)
        << e.what();
  }
  estimation::SetMemoryLimit(limit);
}

// The campaign job: a case without groups is refused; the largest group's memory
// is checked before any group is fitted.
TEST(Jobs, CampaignRefusalsComeBeforeAnyFit) {
  try {
    jobs::FitCampaignAt((kCases / "capsule_range" / "capsule_range.yaml").string());
    ADD_FAILURE() << "a case without groups is one fit";
  } catch (const jobs::JobError& e) {
    EXPECT_EQ(e.kind(), jobs::JobError::Kind::kBadInput);
  }
  const std::string campaign =
      (kCases / "basic_finner_campaign" / "basic_finner_campaign.yaml").string();
  const std::uint64_t limit = estimation::MemoryLimit();
  estimation::SetMemoryLimit(1);
  try {
    jobs::FitCampaignAt(campaign);
    ADD_FAILURE() << "a limit of 1 byte should refuse the campaign";
  } catch (const jobs::JobError& e) {
    EXPECT_EQ(e.kind(), jobs::JobError::Kind::kBadInput);
    EXPECT_EQ(std::string(e.what()).rfind(campaign + ": the fit of group g1 needs about", 0), 0u)
        << e.what();
  }
  estimation::SetMemoryLimit(limit);
  const data::FitCase c = data::ReadFitCase(campaign);
  const std::vector<std::string> names = jobs::GroupNames(c);
  ASSERT_EQ(names.size(), 8u);
  std::size_t shots = 0;
  for (const std::string& n : names) shots += jobs::GroupCase(c, n).shots.size();
  EXPECT_EQ(shots, c.shots.size());
}

}  // namespace jobs_test
}  // namespace aerofit

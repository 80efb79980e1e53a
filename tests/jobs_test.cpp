// The jobs library called in-process (docs/library.md), as the Python module and a
// user's program call it: errors of each kind, the guard on a library caller's
// writes, and the command's files made from the same result.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "data/case_file.hpp"
#include "data/input_error.hpp"
#include "estimation/memory_estimate.hpp"
#include "jobs/fit_job.hpp"
#include "jobs/job_error.hpp"
#include "jobs/simulate_job.hpp"
#include "tests/app_run.hpp"

namespace aerofit {
namespace {

namespace fs = std::filesystem;
using testing::FreshTempDir;
using testing::Read;
using testing::RunAerofit;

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
  const fs::path dir = FreshTempDir("jobs_failed");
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
  const fs::path dir = FreshTempDir("jobs_simulate");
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
  const fs::path dir = FreshTempDir("jobs_guard");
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
  const fs::path dir = FreshTempDir("jobs_memory");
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

TEST(Jobs, ACampaignIsNotOneFit) {
  try {
    jobs::FitCaseAt((kCases / "basic_finner_campaign" / "basic_finner_campaign.yaml").string());
    FAIL() << "a campaign of groups should be refused";
  } catch (const jobs::JobError& e) {
    EXPECT_EQ(e.kind(), jobs::JobError::Kind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("groups"), std::string::npos) << e.what();
  }
}

TEST(Jobs, BadCaseIsAnInputErrorWithItsLineAndKey) {
  const fs::path dir = FreshTempDir("jobs_bad");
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

}  // namespace
}  // namespace aerofit

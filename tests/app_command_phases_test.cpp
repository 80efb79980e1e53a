// The command skeleton (app/command_phases.hpp): each phase's failure becomes the
// line and the exit status of the command-line contract, and a failing phase stops
// the ones after it. The table in the header is what is checked here.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "aerofit/data/input_error.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "app/command_phases.hpp"

namespace aerofit::app {
namespace app_command_phases_test {

using jobs::JobError;

struct Outcome {
  int status;
  std::string err;
  std::string ran;  // the phases that ran, in order
};

// Runs the five phases; `fail` (one of "read", "guard", "run", "write") throws `e`.
template <typename E>
Outcome RunWith(const std::string& fail, const E& e) {
  std::ostringstream err;
  std::string ran;
  const auto step = [&](const char* name) {
    ran += std::string(ran.empty() ? "" : ",") + name;
    if (fail == name) throw e;
  };
  const int status = RunPhases("case.yaml",
                               {.read = [&]() -> std::optional<int> {
                                  step("read");
                                  return std::nullopt;
                                },
                                .guard = [&] { step("guard"); },
                                .run = [&] { step("run"); },
                                .write = [&] { step("write"); },
                                .print =
                                    [&] {
                                      step("print");
                                      return int{kExitOk};
                                    }},
                               err);
  return {status, err.str(), ran};
}

const data::InputError kBadCase("case.yaml", 7, "aero", "no such file");

TEST(CommandPhases, AllPhasesRunInOrderAndPrintGivesTheStatus) {
  const Outcome o = RunWith("none", std::runtime_error("unused"));
  EXPECT_EQ(o.status, kExitOk);
  EXPECT_EQ(o.err, "");
  EXPECT_EQ(o.ran, "read,guard,run,write,print");
}

TEST(CommandPhases, BadInputInAnyPhaseIsExitTwoWithItsLineUnchanged) {
  const std::string line = std::string("aerofit: error: ") + kBadCase.what() + "\n";
  EXPECT_NE(line.find("case.yaml:7"), std::string::npos) << line;
  for (const char* phase : {"read", "guard", "run", "write"}) {
    const Outcome o = RunWith(phase, kBadCase);
    EXPECT_EQ(o.status, kExitBadInput) << phase;
    EXPECT_EQ(o.err, line) << phase;
    // The phase that failed is the last that ran: nothing is written after a refusal.
    EXPECT_EQ(o.ran.substr(o.ran.rfind(phase)), phase) << o.ran;
  }
}

TEST(CommandPhases, JobErrorTakesItsKindsStatus) {
  for (const char* phase : {"read", "guard", "run", "write"}) {
    const Outcome bad = RunWith(phase, JobError(JobError::Kind::kBadInput, "too many samples"));
    EXPECT_EQ(bad.status, kExitBadInput) << phase;
    EXPECT_EQ(bad.err, "aerofit: error: too many samples\n") << phase;
    const Outcome failed = RunWith(phase, JobError(JobError::Kind::kFailed, "integration failed"));
    EXPECT_EQ(failed.status, kExitFailure) << phase;
    EXPECT_EQ(failed.err, "aerofit: error: integration failed\n") << phase;
  }
}

TEST(CommandPhases, OtherExceptionsNameWhatFailed) {
  const std::runtime_error boom("boom");
  EXPECT_EQ(RunWith("read", boom).err, "aerofit: error: case.yaml: boom\n");
  EXPECT_EQ(RunWith("guard", boom).err, "aerofit: error: case.yaml: boom\n");
  EXPECT_EQ(RunWith("run", boom).err, "aerofit: error: boom\n");
  EXPECT_EQ(RunWith("write", boom).err, "aerofit: error: cannot write the output: boom\n");
  for (const char* phase : {"read", "guard", "run", "write"})
    EXPECT_EQ(RunWith(phase, boom).status, kExitFailure) << phase;
  EXPECT_EQ(RunWith("run", 42).err,
            "aerofit: error: case.yaml: an exception that is not "
            "std::exception\n");
}

TEST(CommandPhases, ReadMayEndTheCommandWithItsOwnStatus) {
  std::ostringstream err;
  bool ran = false;
  const int status = RunPhases(
      "case.yaml",
      {.read = []() -> std::optional<int> { return kExitBadInput; }, .run = [&] { ran = true; }},
      err);
  EXPECT_EQ(status, kExitBadInput);
  EXPECT_FALSE(ran);
  EXPECT_EQ(err.str(), "");
}

TEST(CommandPhases, AbsentPhasesAreSkippedAndNoPrintMeansOk) {
  std::ostringstream err;
  EXPECT_EQ(RunPhases("x", {}, err), kExitOk);
}

TEST(CommandPhases, OutputFolderDefaultsUnderOut) {
  EXPECT_EQ(OutputFolder("", "capsule-fit"), std::filesystem::path("out") / "capsule-fit");
  EXPECT_EQ(OutputFolder("/tmp/x", "capsule-fit"), std::filesystem::path("/tmp/x"));
}

TEST(CommandPhases, GuardedOutputsRefusesAnOutputThatIsAnInput) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "aerofit_phases_guard";
  std::filesystem::create_directories(dir);
  const std::string input = (dir / "fitted.aero.yaml").string();
  { std::ofstream(input) << "x\n"; }
  EXPECT_THROW(GuardedOutputs({input}, {dir / "fitted.aero.yaml"}), data::InputError);
  EXPECT_NO_THROW(GuardedOutputs({input}, {dir / "fit_summary.json"}));
  std::filesystem::remove_all(dir);
}

}  // namespace app_command_phases_test
}  // namespace aerofit::app

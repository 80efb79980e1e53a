#include "app/command_phases.hpp"

#include <exception>

#include "aerofit/data/input_error.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "jobs/report_job.hpp"  // AddReportOutputs

namespace aerofit::app {
namespace {

namespace fs = std::filesystem;

enum class Phase { kRead, kRun, kWrite };

// The exit status of a phase that threw, its line on `err` (the table in the header).
int Failed(Phase phase, const std::string& input_path, std::ostream& err) {
  try {
    throw;
  } catch (const data::InputError& e) {
    err << "aerofit: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const jobs::JobError& e) {
    err << "aerofit: error: " << e.what() << "\n";
    return e.kind() == jobs::JobError::Kind::kBadInput ? kExitBadInput : kExitFailure;
  } catch (const std::exception& e) {
    err << "aerofit: error: ";
    if (phase == Phase::kRead) err << input_path << ": ";
    if (phase == Phase::kWrite) err << "cannot write the output: ";
    err << e.what() << "\n";
    return kExitFailure;
  } catch (...) {  // not thrown by anything of ours; still one line, not an abort
    err << "aerofit: error: " << input_path << ": an exception that is not std::exception\n";
    return kExitFailure;
  }
}

}  // namespace

fs::path OutputFolder(const std::string& given, const std::string& default_name) {
  return given.empty() ? fs::path("out") / default_name : fs::path(given);
}

data::OutputGuard GuardedOutputs(const std::vector<std::string>& inputs,
                                 const std::vector<fs::path>& outputs,
                                 const std::vector<fs::path>& report_dirs) {
  data::OutputGuard guard(inputs);
  for (const fs::path& p : outputs) guard.AddFile(p, "-o");
  for (const fs::path& dir : report_dirs) jobs::AddReportOutputs(dir, "--report", &guard);
  guard.Check();
  return guard;
}

int RunPhases(const std::string& input_path, const CommandPhases& phases, std::ostream& err) {
  try {
    if (phases.read)
      if (const std::optional<int> status = phases.read()) return *status;
    if (phases.guard) phases.guard();
  } catch (...) {
    return Failed(Phase::kRead, input_path, err);
  }
  try {
    if (phases.run) phases.run();
  } catch (...) {
    return Failed(Phase::kRun, input_path, err);
  }
  try {
    if (phases.write) phases.write();
  } catch (...) {
    return Failed(Phase::kWrite, input_path, err);
  }
  return phases.print ? phases.print() : kExitOk;
}

}  // namespace aerofit::app

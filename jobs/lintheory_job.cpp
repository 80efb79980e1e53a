#include "aerofit/jobs/lintheory_job.hpp"

#include "aerofit/jobs/summaries/fit_summary.hpp"
#include "aerofit/jobs/summaries/lintheory_table.hpp"
#include "estimation/toolkit/job_control.hpp"
#include "jobs/job_memory.hpp"

namespace aerofit::jobs {

bool LinearTheoryRun::AllReduced() const {
  for (const auto& r : shots)
    if (!r.ok) return false;
  return true;
}

std::string LinearTheoryRun::TableCsv() const { return LintheoryCsv(shots); }

std::string LinearTheoryRun::SummaryJson() const {
  return LintheoryJson(fit_case, shots, time_utc);
}

std::string LinearTheoryRun::FullReport() const {
  return "aerofit lintheory: " + fit_case.name + ": " + std::to_string(shots.size()) + " shot" +
         (shots.size() == 1 ? "" : "s") + " reduced separately by linear theory\n" +
         LintheoryText(shots);
}

LinearTheoryRun LinearTheory(const data::FitCase& c, FitInputs in) {
  CheckJobMemory(EstimateLinearTheoryMemory(c), "linear-theory reduction", c.path);
  LinearTheoryRun run;
  run.time_utc = NowUtc();
  for (auto& shot : in.shots) {
    estimation::ThrowIfCancelled();  // Ctrl-C from Python: before each shot's reduction
    // Each shot flies the case's starting database for the values linear theory holds.
    shot.model.aero = c.model.aero;
    run.shots.push_back(estimation::ReduceShot(shot));
  }
  run.fit_case = c;
  return run;
}

LinearTheoryRun LinearTheoryAt(const std::string& case_path) {
  const data::FitCase c = data::ReadFitCase(case_path);
  return LinearTheory(c, MakeFitInputs(c, false));
}

}  // namespace aerofit::jobs

#include "jobs/simulate_job.hpp"

#include <chrono>
#include <sstream>

#include "data/numbers.hpp"
#include "data/settings_names.hpp"
#include "dynamics/derived.hpp"
#include "jobs/job_error.hpp"
#include "jobs/job_memory.hpp"
#include "jobs/simulate_summary.hpp"

namespace aerofit::jobs {

std::string SimulateRun::TrajectoryCsv() const { return data::TrajectoryCsv(trajectory); }

std::string SimulateRun::SummaryJson() const {
  return SimulateSummaryJson(case_file, result, static_cast<long>(trajectory.rows()), wall_s);
}

std::string SimulateRun::FullReport() const {
  const data::CaseFile& c = case_file;
  const dynamics::SimulationSettings& s = c.settings;
  std::ostringstream out;
  out << "aerofit simulate: " << c.name << "\n"
      << "  integrator " << data::NameOf(data::IntegratorNames(), s.integrator) << " ("
      << data::NameOf(data::FormulationNames(), s.formulation) << ", "
      << data::NameOf(data::AttitudeNames(), s.attitude) << "), rtol "
      << data::FormatG(s.relative_tolerance, 3) << ", atol "
      << data::FormatG(s.absolute_tolerance, 3) << "\n"
      << "  ended: " << result.termination << " at t = " << data::FormatG(result.t_final_s, 6)
      << " s; " << trajectory.rows() << " samples, " << result.rhs_evaluations
      << " right-hand-side evaluations, " << data::FormatG(wall_s, 3) << " s\n";
  if (!result.samples.empty()) {
    const auto f = dynamics::ComputeFlightQuantities(c.model, result.samples.back().x,
                                                     result.samples.back().t_s);
    out << "  final: h = " << data::FormatG(f.altitude_m, 6)
        << " m, V = " << data::FormatG(f.airspeed_m_s, 6) << " m/s, Mach "
        << data::FormatG(f.mach, 4) << "\n";
  }
  if (const std::string warning = AtmosphereRangeWarning(c, result); !warning.empty())
    out << "  warning: " << warning << "\n";
  return out.str();
}

SimulateRun Simulate(const data::CaseFile& c) {
  CheckJobMemory(EstimateSimulateMemory(c), "simulation", c.path);  // before it flies
  SimulateRun run;
  run.case_file = c;
  const auto start = std::chrono::steady_clock::now();
  try {
    run.result = dynamics::Simulate(c.model, c.t0_s, c.initial_state, c.plan, c.settings);
  } catch (const std::exception& e) {
    throw JobError(JobError::Kind::kFailed, c.name + ": integration failed: " + e.what());
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!run.result.ok())
    throw JobError(JobError::Kind::kFailed, c.name + ": integration failed at t = " +
                                                data::FormatG(run.result.t_final_s, 9) +
                                                " s: " + run.result.termination);
  run.trajectory = data::MakeTrajectoryTable(c.model, run.result);
  return run;
}

}  // namespace aerofit::jobs

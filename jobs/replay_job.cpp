#include "aerofit/jobs/replay_job.hpp"

#include <sstream>
#include <stdexcept>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/data/result_manifest.hpp"
#include "aerofit/data/trajectory_writer.hpp"
#include "aerofit/dynamics/rotation.hpp"
#include "aerofit/dynamics/simulate.hpp"
#include "aerofit/estimation/range/measurements.hpp"
#include "aerofit/jobs/fit_inputs.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/summaries/fit_summary.hpp"
#include "aerofit/jobs/summaries/json.hpp"
#include "data/created_directories.hpp"
#include "data/database_check.hpp"
#include "data/input_record.hpp"
#include "data/text_file.hpp"
#include "estimation/toolkit/angle_wrap.hpp"
#include "estimation/toolkit/job_control.hpp"
#include "jobs/job_memory.hpp"

namespace aerofit::jobs {
namespace {

namespace fs = std::filesystem;

// Flies one shot to its station times: the station CSV and the residual rows. The
// station states are the time samples at the station times. Returns the error, empty
// when it flew.
std::string ReplayShotAtStations(const data::FitShot& shot,
                                 const dynamics::AeroDatabase<double>& aero,
                                 const data::FittedShotState& x0,
                                 const dynamics::SimulationSettings& settings, ReplayShot* out,
                                 std::vector<estimation::ResidualRow>* rows) {
  dynamics::VehicleModel<double> model = shot.model;
  model.aero = aero;
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;  // as the fit
  for (const auto& s : shot.data.stations) plan.times_s.push_back(s.t_s);
  plan.t_end_s = plan.times_s.back();
  const dynamics::SimulationResult result =
      dynamics::Simulate(model, x0.t0_s, x0.x, plan, settings);
  if (!result.ok())
    return "shot " + shot.id + ": integration failed at t = " + data::FormatG(result.t_final_s, 9) +
           " s: " + result.termination;
  std::vector<const dynamics::QuaternionState<double>*> at(shot.data.stations.size(), nullptr);
  for (const auto& smp : result.samples)
    if (smp.kind == dynamics::SampleKind::kTime && smp.index >= 0 &&
        smp.index < static_cast<int>(at.size()))
      at[smp.index] = &smp.x;
  for (std::size_t k = 0; k < at.size(); ++k) {
    if (!at[k])
      return "shot " + shot.id + ": no sample at station " +
             std::to_string(shot.data.stations[k].station);
    const auto& m = shot.data.stations[k];
    const auto& x = *at[k];
    const auto e = dynamics::EulerFromBodyToPlanet<double>(dynamics::BodyToPlanet<double, 13>(x));
    const double sim[estimation::kRangeChannels] = {x[0],      x[1],        x[2],
                                                    e.phi_rad, e.theta_rad, e.psi_rad};
    for (int c = 0; c < estimation::kRangeChannels; ++c) {
      estimation::ResidualRow row{shot.id,    m.station, m.line, c,          m.t_s,
                                  m.value[c], sim[c],    0.0,    m.sigma[c], m.present[c]};
      if (m.present[c]) {
        double d = m.value[c] - sim[c];
        if (c >= estimation::kRangePhi) d = estimation::WrappedAngleDifference(d);  // as the fit
        row.residual = d;
      }
      rows->push_back(row);
    }
  }
  out->shot = shot.id;
  out->stations_csv = data::TrajectoryCsv(model, result);
  return "";
}

}  // namespace

double ReplayRun::ChiSquare() const {
  double chi_square = 0.0;
  for (const auto& row : residuals)
    if (row.present) {
      const double z = row.residual / row.sigma;
      chi_square += z * z;
    }
  return chi_square;
}

int ReplayRun::MeasuredValues() const {
  int measured = 0;
  for (const auto& row : residuals) measured += row.present ? 1 : 0;
  return measured;
}

std::vector<estimation::ShotStatistics> ReplayRun::Statistics() const {
  std::vector<estimation::ShotStatistics> stats;
  for (const data::FitShot& shot : fit_case.shots)
    stats.push_back(estimation::ShotStatisticsOf(shot.id, residuals));
  return stats;
}

std::string ReplayRun::ResidualsCsv() const { return jobs::ResidualsCsv(residuals); }

std::string ReplayRun::SummaryJson() const {
  Json j = Json::Object();
  j.Set("format", Json::String("aerofit-replay-summary"));
  j.Set("version", Json::Integer(1));
  j.Set("case", Json::String(fit_case.name));
  j.Set("case_file", Json::String(fit_case.path));
  j.Set("database", Json::String(aero_path));
  j.Set("chi_square", Json::Number(ChiSquare()));
  j.Set("measurements", Json::Integer(MeasuredValues()));
  Json shots_json = Json::Array();
  for (const estimation::ShotStatistics& st : Statistics()) {
    Json shot = Json::Object();
    shot.Set("id", Json::String(st.id));
    shot.Set("stations", Json::Integer(st.stations_used));
    Json channels = Json::Object();
    for (int c = 0; c < estimation::kRangeChannels; ++c) {
      const estimation::ResidualStatistics& s = st.channels[c];
      if (s.count == 0) continue;
      Json one = Json::Object();
      one.Set("count", Json::Integer(s.count));
      one.Set("rms", Json::Number(InChannelUnit(c, s.rms)));
      one.Set("max_abs", Json::Number(InChannelUnit(c, s.max_abs)));
      channels.Set(ChannelNameWithUnit(c), std::move(one));
    }
    shot.Set("channels", std::move(channels));
    shots_json.Push(std::move(shot));
  }
  j.Set("shots", std::move(shots_json));
  return j.Text() + "\n";
}

std::string ReplayRun::FullReport() const {
  std::ostringstream out;
  const std::size_t n = fit_case.shots.size();
  out << "aerofit replay: " << fit_case.name << " with " << aero_path << ": " << n << " shot"
      << (n == 1 ? "" : "s") << ", " << MeasuredValues() << " measured values, chi-square "
      << data::FormatG(ChiSquare(), 6) << "\n";
  PrintShotTable(Statistics(), out);
  return out.str();
}

ReplayRun Replay(const data::FitCase& c, const dynamics::AeroDatabase<double>& aero,
                 const std::map<std::string, data::FittedShotState>& states,
                 const std::string& aero_path) {
  CheckJobMemory(EstimateReplayMemory(c), "replay", c.path);  // before any shot flies
  ReplayRun run;
  run.fit_case = c;
  run.aero_path = aero_path;
  const dynamics::SimulationSettings settings = ReplaySettings(c);
  for (const data::FitShot& shot : c.shots) {
    estimation::ThrowIfCancelled();  // Ctrl-C from Python: before each shot flies
    std::string error;
    ReplayShot r;
    try {
      const auto it = states.find(shot.id);
      if (it == states.end()) {
        error = "shot " + shot.id + ": no fitted initial state";
      } else {
        error = ReplayShotAtStations(shot, aero, it->second, settings, &r, &run.residuals);
        if (error.empty())
          r.trajectory = FlyShotTrajectory(shot, aero, it->second.t0_s, it->second.x, settings);
      }
    } catch (const std::exception& e) {
      error = "shot " + shot.id + ": " + e.what();
    }
    if (!error.empty()) throw JobError(JobError::Kind::kFailed, c.path + ": " + error);
    run.shots.push_back(std::move(r));
  }
  return run;
}

ReplayInputs ReadReplayInputs(const std::string& case_path, const std::string& aero_path,
                              const std::string& states_path) {
  data::InputRecord record;  // the case and its files, the database and its tables, the states
  ReplayInputs in;
  in.fit_case = data::ReadFitCase(case_path);
  in.aero_path = aero_path;
  in.database = data::ReadAeroDatabaseFile(aero_path);
  // The database flown must share the case's reference (a fitted one does).
  data::CheckDatabaseAgainstCase(in.database, aero_path, data::ReferenceOf(in.fit_case));
  const std::string states_file =
      states_path.empty() ? (fs::path(aero_path).parent_path() / "fitted_states.yaml").string()
                          : states_path;
  if (!data::InputExists(states_file))
    throw data::InputError(states_file, 0, "",
                           "no such file: replay starts each shot from the fitted_states.yaml "
                           "that aerofit fit writes beside fitted.aero.yaml (or give --states)");
  in.states = data::ReadFittedStates(states_file, in.fit_case);
  // A database or states file of a result set is read only as the set's manifest
  // names it (aerofit/data/result_manifest.hpp): not one of two runs mixed in one folder.
  for (const std::string& f : {aero_path, states_file}) {
    const fs::path p(f);
    const fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    for (const char* command : {"fit", "reconstruct"})
      data::CheckResultSet(folder, command, p.filename().string());
  }
  in.files = record.files();
  return in;
}

ReplayRun ReplayAt(const std::string& case_path, const std::string& aero_path,
                   const std::string& states_path) {
  const ReplayInputs in = ReadReplayInputs(case_path, aero_path, states_path);
  ReplayRun run = Replay(in.fit_case, in.database.database, in.states, in.aero_path);
  run.input_files = in.files;
  return run;
}

std::vector<fs::path> ReplayOutputPaths(const fs::path& dir, const data::FitCase& c) {
  std::vector<fs::path> paths;
  for (const data::FitShot& shot : c.shots) paths.push_back(dir / ("replay_" + shot.id + ".csv"));
  for (const fs::path& p : ShotTrajectoryPaths(dir, "replay", c)) paths.push_back(p);
  paths.push_back(dir / kReplayResidualsFile);
  paths.push_back(dir / data::ManifestFileName("replay"));
  return paths;
}

void WriteReplayChecked(const ReplayRun& run, const fs::path& dir) {
  data::OutputGuard guard(run.input_files);
  for (const fs::path& p : ReplayOutputPaths(dir, run.fit_case)) guard.AddFile(p, "dir");
  guard.Check();
  WriteReplay(run, dir);
}

void WriteReplay(const ReplayRun& run, const fs::path& dir) {
  data::CreatedDirectories created(dir);
  data::AtomicFileSet files;
  for (const ReplayShot& s : run.shots)
    files.Write((dir / ("replay_" + s.shot + ".csv")).string(), s.stations_csv);
  std::vector<ShotTrajectory> trajectories;
  for (const ReplayShot& s : run.shots) trajectories.push_back(s.trajectory);
  WriteShotTrajectories(dir, "replay", trajectories, &files);
  files.Write((dir / kReplayResidualsFile).string(), run.ResidualsCsv());
  files.Seal(dir / data::ManifestFileName("replay"), "replay");
  files.Commit();
  created.Keep();
}

}  // namespace aerofit::jobs

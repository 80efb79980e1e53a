#include "app/replay_command.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "app/report_command.hpp"
#include "app/simulate_command.hpp"
#include "data/aero_database_io.hpp"
#include "data/atomic_file.hpp"
#include "data/created_directories.hpp"
#include "data/database_check.hpp"
#include "data/fit_case.hpp"
#include "data/fitted_states.hpp"
#include "data/input_error.hpp"
#include "data/input_record.hpp"
#include "data/numbers.hpp"
#include "data/output_guard.hpp"
#include "data/trajectory_writer.hpp"
#include "data/yaml_map.hpp"
#include "dynamics/rotation.hpp"
#include "dynamics/simulate.hpp"
#include "estimation/angle_wrap.hpp"
#include "estimation/measurements.hpp"
#include "jobs/fit_inputs.hpp"
#include "jobs/fit_summary.hpp"
#include "jobs/fit_trajectories.hpp"

namespace aerofit::app {

// What a library user needs too is in aerofit::jobs (jobs/); this file runs the command.
using namespace aerofit::jobs;  // NOLINT(google-build-using-namespace)
namespace {

namespace fs = std::filesystem;

struct ShotReplay {
  std::string csv;
  std::vector<estimation::ResidualRow> rows;
  ShotTrajectory trajectory;  // the fine grid and the stations (app/fit_trajectories.hpp)
};

// Flies one shot; the station states are the time samples at the station times.
ShotReplay Replay(const data::FitShot& shot, const dynamics::AeroDatabase<double>& aero,
                  const data::FittedShotState& x0, const dynamics::SimulationSettings& settings,
                  std::string* error) {
  dynamics::VehicleModel<double> model = shot.model;
  model.aero = aero;
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;  // as the fit
  for (const auto& s : shot.data.stations) plan.times_s.push_back(s.t_s);
  plan.t_end_s = plan.times_s.back();
  const dynamics::SimulationResult result =
      dynamics::Simulate(model, x0.t0_s, x0.x, plan, settings);
  ShotReplay out;
  if (!result.ok()) {
    *error = "shot " + shot.id +
             ": integration failed at t = " + data::FormatG(result.t_final_s, 9) +
             " s: " + result.termination;
    return out;
  }
  std::vector<const dynamics::QuaternionState<double>*> at(shot.data.stations.size(), nullptr);
  for (const auto& smp : result.samples)
    if (smp.kind == dynamics::SampleKind::kTime && smp.index >= 0 &&
        smp.index < static_cast<int>(at.size()))
      at[smp.index] = &smp.x;
  for (std::size_t k = 0; k < at.size(); ++k) {
    if (!at[k]) {
      *error = "shot " + shot.id + ": no sample at station " +
               std::to_string(shot.data.stations[k].station);
      return out;
    }
    const auto& m = shot.data.stations[k];
    const auto& x = *at[k];
    const auto e = dynamics::EulerFromBodyToPlanet<double>(dynamics::BodyToPlanet<double, 13>(x));
    const double sim[estimation::kChannels] = {x[0], x[1], x[2], e.phi_rad, e.theta_rad, e.psi_rad};
    for (int c = 0; c < estimation::kChannels; ++c) {
      estimation::ResidualRow row{shot.id,    m.station, m.line, c,          m.t_s,
                                  m.value[c], sim[c],    0.0,    m.sigma[c], m.present[c]};
      if (m.present[c]) {
        double d = m.value[c] - sim[c];
        if (c >= estimation::kPhi) d = estimation::WrappedAngleDifference(d);  // as the fit
        row.residual = d;
      }
      out.rows.push_back(row);
    }
  }
  out.csv = data::TrajectoryCsv(model, result);
  return out;
}

}  // namespace

CLI::App* AddReplayCommand(CLI::App& app, ReplayOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Re-fly every shot of a fit case with a fitted database from its fitted initial state");
  cmd->add_option("case", options->case_path, "Fit case (YAML, docs/fit-case.md)")
      ->required()
      ->type_name("CASE.yaml");
  cmd->add_option("--aero", options->aero_path, "Aero database to fly (fitted.aero.yaml of a fit)")
      ->required()
      ->type_name("FITTED.yaml");
  cmd->add_option("--states", options->states_path,
                  "Fitted initial states (default: fitted_states.yaml beside FITTED.yaml)")
      ->type_name("FITTED_STATES.yaml");
  cmd->add_option("-o,--output", options->out_dir,
                  "Output folder (default: ./out/<case name>-replay/); created only on success")
      ->type_name("OUT_DIR");
  cmd->add_flag("--report", options->report,
                "Then write OUT_DIR/report.html and its figures (as aerofit report OUT_DIR)");
  cmd->footer(
      "Writes OUT_DIR/replay_<shot>.csv (the trajectory at the station times) for every shot,\n"
      "OUT_DIR/replay_residuals.csv (the format of the fit's residuals.csv), and per shot\n"
      "replay_trajectory_<shot>.csv and replay_stations_<shot>.csv (docs/report.md).\n"
      "Exit status: 0 ok, 1 integration failed or output not written, 2 bad input.");
  return cmd;
}

int RunReplay(const ReplayOptions& options, std::ostream& out, std::ostream& err) {
  data::FitCase c;
  dynamics::SimulationSettings settings;
  data::AeroDatabaseFile db;
  std::map<std::string, data::FittedShotState> states;
  const std::string states_path =
      options.states_path.empty()
          ? (fs::path(options.aero_path).parent_path() / "fitted_states.yaml").string()
          : options.states_path;
  data::InputRecord inputs;  // the case and its files, --aero and its tables, the states
  fs::path dir;
  try {
    c = data::ReadFitCase(options.case_path);
    settings = ReplaySettings(c);
    db = data::ReadAeroDatabaseFile(options.aero_path);
    // The database flown must share the case's reference (a fitted one does).
    data::CheckDatabaseAgainstCase(db, options.aero_path, data::ReferenceOf(c));
    if (!fs::exists(states_path))
      throw data::InputError(states_path, 0, "",
                             "no such file: replay starts each shot from the fitted_states.yaml "
                             "that aerofit fit writes beside fitted.aero.yaml (or give --states)");
    states = data::ReadFittedStates(states_path, c);
    // No output may replace an input (docs/case-format.md).
    dir = options.out_dir.empty() ? fs::path("out") / (c.name + "-replay")
                                  : fs::path(options.out_dir);
    data::OutputGuard guard(inputs.files());
    for (const data::FitShot& shot : c.shots)
      guard.AddFile(dir / ("replay_" + shot.id + ".csv"), "-o");
    for (const fs::path& p : ShotTrajectoryPaths(dir, "replay", c)) guard.AddFile(p, "-o");
    guard.AddFile(dir / "replay_residuals.csv", "-o");
    if (options.report) AddReportOutputs(dir, "--report", &guard);
    guard.Check();
  } catch (const data::InputError& e) {
    err << "aerofit: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "aerofit: error: " << options.case_path << ": " << e.what() << "\n";
    return kExitFailure;
  }

  std::vector<ShotReplay> replays;
  std::vector<estimation::ResidualRow> rows;
  for (const data::FitShot& shot : c.shots) {
    std::string error;
    ShotReplay r;
    try {
      r = Replay(shot, db.database, states.at(shot.id), settings, &error);
      if (error.empty())
        r.trajectory = FlyShotTrajectory(shot, db.database, states.at(shot.id).t0_s,
                                         states.at(shot.id).x, settings);
    } catch (const std::exception& e) {
      error = "shot " + shot.id + ": " + e.what();
    }
    if (!error.empty()) {
      err << "aerofit: error: " << c.path << ": " << error << "\n";
      return kExitFailure;
    }
    rows.insert(rows.end(), r.rows.begin(), r.rows.end());
    replays.push_back(std::move(r));
  }

  std::vector<fs::path> written;
  try {
    data::CreatedDirectories created(dir);
    data::AtomicFileSet files;
    for (std::size_t s = 0; s < c.shots.size(); ++s) {
      written.push_back(dir / ("replay_" + c.shots[s].id + ".csv"));
      files.Write(written.back().string(), replays[s].csv);
    }
    std::vector<ShotTrajectory> trajectories;
    for (const ShotReplay& r : replays) trajectories.push_back(r.trajectory);
    for (const fs::path& p : WriteShotTrajectories(dir, "replay", trajectories, &files))
      written.push_back(p);
    written.push_back(dir / "replay_residuals.csv");
    files.Write(written.back().string(), ResidualsCsv(rows));
    files.Commit();
    created.Keep();
  } catch (const std::exception& e) {
    err << "aerofit: error: cannot write the output: " << e.what() << "\n";
    return kExitFailure;
  }

  std::vector<estimation::ShotStatistics> stats;
  double chi_square = 0.0;
  int measured = 0;
  for (const auto& row : rows)
    if (row.present) {
      const double z = row.residual / row.sigma;
      chi_square += z * z;
      ++measured;
    }
  for (const data::FitShot& shot : c.shots) stats.push_back(StatisticsOf(shot.id, rows));
  out << "aerofit replay: " << c.name << " with " << options.aero_path << ": " << c.shots.size()
      << " shot" << (c.shots.size() == 1 ? "" : "s") << ", " << measured
      << " measured values, chi-square " << data::FormatG(chi_square, 6) << "\n";
  PrintShotTable(stats, out);
  for (std::size_t k = 0; k < written.size(); ++k)
    out << (k ? "        " : "  wrote ") << written[k].string() << "\n";
  if (options.report && RunReport({dir.string(), false, ""}, out, err) != kExitOk)
    return kExitFailure;
  return kExitOk;
}

}  // namespace aerofit::app

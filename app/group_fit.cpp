#include "app/group_fit.hpp"

#include <cmath>
#include <filesystem>
#include <map>

#include "app/report_command.hpp"
#include "app/simulate_command.hpp"
#include "data/aero_database_io.hpp"
#include "data/atomic_file.hpp"
#include "data/created_directories.hpp"
#include "data/input_error.hpp"
#include "data/output_guard.hpp"
#include "estimation/memory_estimate.hpp"
#include "jobs/fit_inputs.hpp"
#include "jobs/fit_job.hpp"
#include "jobs/fit_summary.hpp"
#include "jobs/fit_trajectories.hpp"
#include "jobs/group_table.hpp"

namespace aerofit::app {

// What a library user needs too is in aerofit::jobs (jobs/); this file runs the command.
using namespace aerofit::jobs;  // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;

namespace {

constexpr char kGroupCsv[] = "groups.csv";
constexpr char kGroupJson[] = "groups.json";

// The case restricted to one group's shots, named after it.
data::FitCase GroupCase(const data::FitCase& c, const std::string& group) {
  data::FitCase g = c;
  g.name = c.name + "_" + group;
  g.shots.clear();
  for (const auto& s : c.shots)
    if (s.group == group) g.shots.push_back(s);
  return g;
}

// The group's Mach: the mean over its shots of the launch Mach, from the least-squares
// line x(t) through each shot's first 5 stations (the speed at its first station).
double GroupMach(const data::FitCase& g) {
  double sum = 0;
  int n = 0;
  for (const auto& shot : g.shots) {
    double st = 0, sx = 0, stt = 0, stx = 0, sz = 0;
    int m = 0;
    const auto& stations = shot.data.stations;
    for (std::size_t k = 0; k < stations.size() && m < 5; ++k) {
      if (!stations[k].present[data::kRangeX]) continue;
      const double t = stations[k].t_s - stations.front().t_s, x = stations[k].value[data::kRangeX];
      st += t;
      sx += x;
      stt += t * t;
      stx += t * x;
      sz += stations[k].present[data::kRangeZ] ? stations[k].value[data::kRangeZ] : 0.0;
      ++m;
    }
    if (m < 2) continue;
    const double speed = (m * stx - st * sx) / (m * stt - st * st);
    const auto air = shot.model.atmosphere.Evaluate(-sz / m);
    sum += speed / air.speed_of_sound_m_s;
    ++n;
  }
  return n ? sum / n : NAN;
}

// Every curve's Mach slopes are about the group's Mach (C_XM, C_maM of Table IX).
void SetMachReference(double mach, dynamics::AeroDatabase<double>* db) {
  for (dynamics::Curve<double>* c :
       {&db->c_a_t, &db->c_n_t, &db->c_l0_t, &db->c_m0_t, &db->c_a, &db->c_y, &db->c_n_force,
        &db->c_l, &db->c_m, &db->c_n, &db->c_lp, &db->c_m_q_plus_alpha_dot,
        &db->c_n_r_minus_beta_dot, &db->c_mq, &db->c_nr, &db->c_y_p_alpha, &db->c_n_p_alpha})
    if (!c->mach_slopes.empty()) c->mach_reference = mach;
}

// Mean squared yaw of a group's shots, from the fit's own starting reductions.
void GroupFigures(const estimation::FitResult& r, GroupRow* row) {
  double yaw = 0;
  int n_yaw = 0;
  for (const auto& lin : r.linear_theory)
    if (lin.ok && lin.tricyclic.ok) {
      yaw += lin.mean_squared_yaw_rad2;
      ++n_yaw;
    }
  row->mean_squared_yaw_rad2 = n_yaw ? yaw / n_yaw : NAN;
}

}  // namespace

int RunGroupFits(const data::FitCase& c, const std::string& dir_text,
                 const std::vector<std::string>& inputs, const FitCommandOptions& options,
                 std::ostream& out, std::ostream& err) {
  const fs::path dir(dir_text);
  std::vector<std::string> names;  // in the order of their first shot
  for (const auto& s : c.shots)
    if (std::find(names.begin(), names.end(), s.group) == names.end()) names.push_back(s.group);
  try {
    data::OutputGuard guard(inputs);
    guard.AddFile(dir / kGroupCsv, "-o");
    guard.AddFile(dir / kGroupJson, "-o");
    for (const auto& n : names) {
      const fs::path g = dir / ("group_" + n);
      for (const fs::path& f : FitOutputPaths(g, GroupCase(c, n))) guard.AddFile(f, "-o");
      if (options.report) AddReportOutputs(g, "--report", &guard);
    }
    if (options.report) AddReportOutputs(dir, "--report", &guard);
    guard.Check();
  } catch (const data::InputError& e) {
    err << "aerofit: error: " << e.what() << "\n";
    return kExitBadInput;
  }

  // The groups are fitted one after the other: the largest must fit in memory, and
  // is refused before any is fitted (docs/decisions.md, "Memory estimate before a fit").
  std::vector<estimation::MemoryEstimate> memory;
  try {
    for (const auto& n : names) {
      FitInputs in = MakeFitInputs(GroupCase(c, n), false);
      if (options.threads >= 0) in.options.threads = options.threads;
      memory.push_back(estimation::EstimateRangeFitMemory(in.shots, in.free, in.options));
      if (const std::string refusal = estimation::MemoryRefusal(memory.back(), "fit of group " + n);
          !refusal.empty()) {
        err << "aerofit: error: " << c.path << ": " << refusal << "\n";
        return kExitBadInput;
      }
    }
  } catch (const data::InputError& e) {
    err << "aerofit: error: " << e.what() << "\n";
    return kExitBadInput;
  }

  const std::string time_utc = NowUtc();
  std::vector<GroupRow> rows;
  bool all_converged = true;
  try {
    data::CreatedDirectories created(dir);
    data::AtomicFileSet files;
    for (const auto& n : names) {
      data::FitCase g = GroupCase(c, n);
      const double mach = GroupMach(g);
      if (std::isfinite(mach)) {
        SetMachReference(mach, &g.model.aero);
        for (auto& s : g.shots) SetMachReference(mach, &s.model.aero);
      }
      FitInputs in = MakeFitInputs(g, false);
      if (options.threads >= 0) in.options.threads = options.threads;
      if (!options.quiet) {
        out << "aerofit fit: group " << n << ": " << g.shots.size() << " shot"
            << (g.shots.size() == 1 ? "" : "s") << "\n";
        out.flush();
      }
      GroupRow row;
      row.name = n;
      for (const auto& s : g.shots) row.shots.push_back(s.id);
      row.fit = estimation::FitRange(in.shots, g.model.aero, in.free, in.options);
      row.mach = mach;
      GroupFigures(row.fit, &row);
      all_converged = all_converged && row.fit.converged;
      const fs::path gdir = dir / ("group_" + n);
      fs::create_directories(gdir);
      FitRunInfo info;
      info.memory_estimate_bytes = memory[rows.size()].bytes;
      info.time_utc = time_utc;
      if (row.fit.converged) info.fitted_database = kFittedDatabaseFile;
      files.Write((gdir / kFitSummaryFile).string(), FitSummaryJson(g, in, row.fit, info));
      files.Write((gdir / kResidualsFile).string(), ResidualsCsv(row.fit.residuals));
      if (row.fit.converged) {
        // The fitted motion of every shot, flown as replay flies it (for the report).
        std::vector<ShotTrajectory> trajectories;
        for (std::size_t s = 0; s < g.shots.size(); ++s)
          trajectories.push_back(FlyShotTrajectory(g.shots[s], row.fit.database, row.fit.t0_s[s],
                                                   row.fit.initial_states[s], ReplaySettings(g)));
        WriteShotTrajectories(gdir, "fit", trajectories, &files);
        files.Write((gdir / kFittedStatesFile).string(), FittedStatesYaml(g, row.fit));
        data::AeroDatabaseMetadata meta;
        meta.name = g.name + "-fit";
        meta.description = "fitted by aerofit fit, group " + n + " of case " + c.name;
        meta.source = "aerofit fit " + c.path + " (group " + n + ")";
        meta.centre_of_mass_m = c.aero_metadata.centre_of_mass_m;
        data::WriteAeroDatabase((gdir / kFittedDatabaseFile).string(), row.fit.database, meta);
      }
      if (!options.quiet) {
        for (const auto& note : row.fit.start_notes) out << "  " << note << "\n";
      }
      rows.push_back(std::move(row));
    }
    files.Write((dir / kGroupCsv).string(), GroupTableCsv(rows));
    files.Write((dir / kGroupJson).string(), GroupTableJson(c, rows, time_utc));
    files.Commit();
    created.Keep();
  } catch (const data::InputError& e) {
    err << "aerofit: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "aerofit: error: cannot write the output: " << e.what() << "\n";
    return kExitFailure;
  }
  if (!options.quiet) {
    out << "aerofit fit: " << c.name << ": " << rows.size() << " Mach groups\n"
        << GroupTableText(rows) << "  wrote " << (dir / kGroupCsv).string() << ", "
        << (dir / kGroupJson).string() << " and group_<name>/ per group\n";
  }
  for (const auto& r : rows)
    if (!r.fit.converged)
      err << "aerofit: error: " << c.path << ": group " << r.name
          << ": the fit did not converge: " << r.fit.termination << "\n";
  // The groups' page and each group's fit page, converged or not.
  const int report_status =
      options.report ? RunReport({dir.string(), options.quiet, "groups"}, out, err) : kExitOk;
  return all_converged && report_status == kExitOk ? kExitOk : kExitFailure;
}

}  // namespace aerofit::app

#include "aerofit/jobs/campaign_job.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <sstream>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/data/result_manifest.hpp"
#include "aerofit/jobs/fit_inputs.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/summaries/fit_summary.hpp"
#include "data/created_directories.hpp"
#include "data/input_record.hpp"
#include "estimation/toolkit/memory_estimate.hpp"
#include "estimation/toolkit/parallel_for.hpp"

namespace aerofit::jobs {
namespace {

namespace fs = std::filesystem;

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
  for (const dynamics::AeroCurve<double>& c : dynamics::AeroCurves<double>()) {
    dynamics::Curve<double>& curve = db->*(c.member);
    if (!curve.mach_slopes.empty()) curve.mach_reference = mach;
  }
}

// A yaw figure's mean over a group's shots, from the fit's own starting reductions:
// the mean squared yaw (Table IX's dbsq) or the largest yaw (its abarm).
double MeanOverShots(const estimation::FitResult& r, double estimation::LinearReduction::*yaw) {
  double sum = 0;
  int n = 0;
  for (const auto& lin : r.linear_theory)
    if (lin.ok && lin.tricyclic.ok) {
      sum += lin.*yaw;
      ++n;
    }
  return n ? sum / n : NAN;
}

// The group's case with its Mach slopes about its Mach.
data::FitCase GroupCaseAtItsMach(const data::FitCase& c, const std::string& name, double* mach) {
  data::FitCase g = GroupCase(c, name);
  *mach = GroupMach(g);
  if (std::isfinite(*mach)) {
    SetMachReference(*mach, &g.model.aero);
    for (auto& s : g.shots) SetMachReference(*mach, &s.model.aero);
  }
  return g;
}

}  // namespace

std::vector<std::string> GroupNames(const data::FitCase& c) {
  std::vector<std::string> names;
  for (const auto& s : c.shots)
    if (std::find(names.begin(), names.end(), s.group) == names.end()) names.push_back(s.group);
  return names;
}

data::FitCase GroupCase(const data::FitCase& c, const std::string& group) {
  data::FitCase g = c;
  g.name = c.name + "_" + group;
  g.shots.clear();
  for (const auto& s : c.shots)
    if (s.group == group) g.shots.push_back(s);
  return g;
}

bool CampaignRun::AllConverged() const {
  return std::all_of(groups.begin(), groups.end(),
                     [](const GroupFit& g) { return g.run.result.converged; });
}

std::vector<GroupRow> CampaignRun::Rows() const {
  std::vector<GroupRow> rows;
  for (const GroupFit& g : groups) {
    GroupRow row;
    row.name = g.name;
    for (const auto& s : g.run.fit_case.shots) row.shots.push_back(s.id);
    row.mach = g.mach;
    row.mean_squared_yaw_rad2 = g.mean_squared_yaw_rad2;
    row.mean_max_yaw_rad = g.mean_max_yaw_rad;
    row.drag = FitDragAcrossShots(g.run.result);
    if (!g.run.fit_case.shots.empty())
      row.stability = StabilityOfGroup(g.run.result, g.run.fit_case.shots.front().model, g.mach);
    row.fit = &g.run.result;
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string CampaignRun::TableCsv() const { return GroupTableCsv(fit_case, Rows()); }

std::string CampaignRun::TableJson() const { return GroupTableJson(fit_case, Rows(), time_utc); }

std::string CampaignRun::FullReport() const {
  std::ostringstream out;
  out << "aerofit fit: " << fit_case.name << ": " << groups.size() << " Mach groups\n"
      << GroupTableText(Rows());
  return out.str();
}

CampaignRun FitCampaign(const data::FitCase& c, int threads,
                        const std::function<void(const std::string&)>& progress) {
  const std::vector<std::string> names = GroupNames(c);
  // The groups are fitted one after the other: the largest must fit in memory, and
  // is refused before any is fitted (docs/decisions.md, "Memory estimate before a fit").
  std::uint64_t largest_bytes = 0;
  std::size_t largest_shots = 1;
  for (const auto& n : names) {
    double mach = 0;
    FitInputs in = MakeFitInputs(GroupCaseAtItsMach(c, n, &mach), false);
    if (threads >= 0) in.options.threads = threads;
    const estimation::MemoryEstimate memory =
        estimation::EstimateRangeFitMemory(in.shots, in.free, in.options);
    if (const std::string refusal = estimation::MemoryRefusal(memory, "fit of group " + n);
        !refusal.empty())
      throw JobError(JobError::Kind::kBadInput, c.path + ": " + refusal);
    largest_bytes = std::max(largest_bytes, memory.bytes);
    largest_shots = std::max(largest_shots, in.shots.size());
  }
  // A group's fit is parallel over its shots only, so groups of fewer shots than
  // threads (a shell's rounds, each reduced on its own) left cores idle one after the
  // other: then several are fitted at once, each on its share of the threads, as
  // long as that many of the largest fit in memory too. The results do not depend on
  // it (estimation/toolkit/parallel_for.hpp; tests/range_fit_threads_test.cpp).
  const int total_threads = estimation::ThreadCount(threads >= 0 ? threads : c.settings.threads);
  int workers = std::max(
      1, std::min(static_cast<int>(names.size()), total_threads / static_cast<int>(largest_shots)));
  while (workers > 1) {
    estimation::MemoryEstimate all;
    all.bytes = largest_bytes * static_cast<std::uint64_t>(workers);
    if (estimation::MemoryRefusal(all, "fit").empty()) break;
    --workers;
  }
  const int group_threads = std::max(1, total_threads / workers);
  CampaignRun run;
  run.fit_case = c;
  run.time_utc = NowUtc();
  run.groups.resize(names.size());
  std::vector<std::exception_ptr> failed(names.size());
  std::mutex progress_mutex;
  estimation::ParallelFor(static_cast<int>(names.size()), workers, [&](int i) {
    try {
      const std::string& n = names[i];
      GroupFit& group = run.groups[i];
      group.name = n;
      const data::FitCase g = GroupCaseAtItsMach(c, n, &group.mach);
      FitInputs in = MakeFitInputs(g, false);
      if (threads >= 0) in.options.threads = threads;
      if (workers > 1) in.options.threads = group_threads;
      if (progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        progress("aerofit fit: group " + n + ": " + std::to_string(g.shots.size()) + " shot" +
                 (g.shots.size() == 1 ? "" : "s") + "\n");
      }
      group.run = Fit(g, std::move(in));
      group.run.info.time_utc = run.time_utc;  // one time for the campaign's files
      group.mean_squared_yaw_rad2 =
          MeanOverShots(group.run.result, &estimation::LinearReduction::mean_squared_yaw_rad2);
      group.mean_max_yaw_rad =
          MeanOverShots(group.run.result, &estimation::LinearReduction::max_yaw_rad);
      if (progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        for (const auto& note : group.run.result.start_notes) progress("  " + note + "\n");
      }
    } catch (...) {
      failed[i] = std::current_exception();
    }
  });
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
  return run;
}

CampaignRun FitCampaignAt(const std::string& case_path, int threads) {
  data::InputRecord record;  // the case, its database and tables, the range data
  const data::FitCase c = data::ReadFitCase(case_path);
  if (!HasGroups(c))
    throw JobError(JobError::Kind::kBadInput,
                   c.path + ": the shots carry no group: it is one multiple fit (FitCaseAt)");
  CampaignRun run = FitCampaign(c, threads);
  run.input_files = record.files();
  return run;
}

std::vector<fs::path> CampaignOutputPaths(const fs::path& dir, const data::FitCase& c) {
  std::vector<fs::path> paths{dir / kGroupTableCsvFile, dir / kGroupTableJsonFile,
                              dir / data::ManifestFileName("groups")};
  for (const auto& n : GroupNames(c))
    for (const fs::path& f : FitOutputPaths(dir / ("group_" + n), GroupCase(c, n)))
      paths.push_back(f);
  return paths;
}

void WriteCampaign(const CampaignRun& run, const fs::path& dir, const data::OutputGuard& guard) {
  data::CreatedDirectories created(dir);
  data::AtomicFileSet files;
  for (const GroupFit& g : run.groups) {
    const fs::path gdir = dir / ("group_" + g.name);
    fs::create_directories(gdir);
    StageFit(g.run, gdir, &files);
    RemoveStaleFitFiles(g.run, gdir, guard, &files);
  }
  files.Write((dir / kGroupTableCsvFile).string(), run.TableCsv());
  files.Write((dir / kGroupTableJsonFile).string(), run.TableJson());
  // One manifest for the whole campaign, its groups' files included.
  files.Seal(dir / data::ManifestFileName("groups"), "groups");
  files.Commit();
  created.Keep();
}

void WriteCampaignChecked(const CampaignRun& run, const fs::path& dir) {
  data::OutputGuard guard(run.input_files);
  for (const fs::path& p : CampaignOutputPaths(dir, run.fit_case)) guard.AddFile(p, "dir");
  guard.Check();
  WriteCampaign(run, dir, guard);
}

}  // namespace aerofit::jobs

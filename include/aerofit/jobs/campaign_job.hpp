// The campaign job (docs/fit-case.md, "Groups"): a fit case whose shots carry a
// `group` is one multiple fit per Mach group, all in one run, each about its
// group's mean launch Mach (the reference of the Mach slopes, as Table IX's C_XM
// and C_maM), with the campaign table shaped like DREV-TM-9703's Table IX.
// `aerofit fit` on such a case, the Python module's aerofit.fit and a user's
// program call it.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "aerofit/data/fit_case.hpp"
#include "aerofit/jobs/fit_job.hpp"
#include "aerofit/jobs/summaries/group_table.hpp"

namespace aerofit::jobs {

/// One group of a campaign.
struct GroupFit {
  std::string name;
  double mach = 0.0;                   // mean launch Mach of its shots (NaN: none measured)
  double mean_squared_yaw_rad2 = 0.0;  // mean over its shots of the linear-theory arms
  double mean_max_yaw_rad = 0.0;       // mean over its shots of the arms' largest yaw
  FitRun run;  // its fit; run.fit_case is the group's case, named CASE_GROUP
};

/// Every group fitted, in the order of their first shot.
struct CampaignRun {
  data::FitCase fit_case;
  std::vector<GroupFit> groups;
  std::string time_utc;                  // when it ran, ISO 8601
  std::vector<std::string> input_files;  // what FitCampaignAt read (the output guard)

  bool AllConverged() const;
  std::vector<GroupRow> Rows() const;  // the table's rows (pointing into `groups`)
  std::string TableCsv() const;        // groups.csv
  std::string TableJson() const;       // groups.json
  /// What `aerofit fit` prints after the groups' fits: the campaign table.
  std::string FullReport() const;
};

/// The names of the groups of `c`, in the order of their first shot.
std::vector<std::string> GroupNames(const data::FitCase& c);

/// The case restricted to one group's shots, named CASE_GROUP.
data::FitCase GroupCase(const data::FitCase& c, const std::string& group);

/// Fits every group of `c` (`threads` < 0: the case's settings.threads). The
/// groups are fitted one after the other, so the largest must fit in memory: it is
/// refused (JobError kBadInput) before any is fitted. `progress`, when given,
/// receives the lines the command prints as it goes ("aerofit fit: group G1: 3
/// shots", the fit's notes on its start). Throws data::InputError for bad input and
/// as jobs::Fit does; a group that does not converge is a result.
CampaignRun FitCampaign(const data::FitCase& c, int threads = -1,
                        const std::function<void(const std::string&)>& progress = {});

/// Reads the fit case at `case_path` and fits its groups. Throws JobError
/// (kBadInput) when its shots carry no group (a single fit: FitCaseAt).
CampaignRun FitCampaignAt(const std::string& case_path, int threads = -1);

/// The files WriteCampaign writes into `dir`: groups.csv, groups.json and every
/// group's fit files in dir/group_<name>/.
std::vector<std::filesystem::path> CampaignOutputPaths(const std::filesystem::path& dir,
                                                       const data::FitCase& c);

/// Writes every group's fit into dir/group_<name>/ and the table into `dir`, the
/// text files all together or none. Throws std::runtime_error when an output cannot
/// be written.
void WriteCampaign(const CampaignRun& run, const std::filesystem::path& dir,
                   const data::OutputGuard& guard);

/// WriteCampaign after checking that no output would replace one of
/// run.input_files (data::InputError otherwise, key `dir`).
void WriteCampaignChecked(const CampaignRun& run, const std::filesystem::path& dir);

inline constexpr char kGroupTableCsvFile[] = "groups.csv";
inline constexpr char kGroupTableJsonFile[] = "groups.json";

}  // namespace aerofit::jobs

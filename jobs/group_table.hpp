// The campaign table of a grouped fit (docs/fit-case.md, "Groups"), shaped like
// DREV-TM-9703's Table IX: one row per Mach group with its shots, mean Mach, mean
// squared yaw, every free term with its 1-sigma, and the residual RMS per channel.
#pragma once

#include <string>
#include <vector>

#include "data/fit_case.hpp"
#include "estimation/range_fit.hpp"

namespace aerofit::jobs {

struct GroupRow {
  std::string name;
  std::vector<std::string> shots;
  double mach = 0.0;                           // mean launch Mach of its shots
  double mean_squared_yaw_rad2 = 0.0;          // mean over its shots (linear-theory arms)
  double mean_max_yaw_rad = 0.0;               // mean of its shots' largest yaw (Table IX's abarm)
  const estimation::FitResult* fit = nullptr;  // the group's fit (owned by its FitRun)
};

/// One row per group, shaped as Table IX: group, shots (space-separated), mach,
/// dbsq_deg2, abarm_deg (mean maximum yaw), converged, reduced_chi_square,
/// poorly_determined (the names), then for each free term NAME, sigma_NAME,
/// pe_NAME, pe_pct_NAME, then the Mach slopes' correlations corr_NAME_NAMEM, then
/// rms_x_m ... rms_psi_deg and the residuals' probable errors as Table IX gives them
/// (pe_x_m, pe_angle_deg of pitch and yaw together, pe_yz_m of the cross-range
/// positions together, pe_roll_deg). Comment lines say the conventions and the
/// Table IX names of the columns.
std::string GroupTableCsv(const data::FitCase& c, const std::vector<GroupRow>& groups);
std::string GroupTableJson(const data::FitCase& c, const std::vector<GroupRow>& groups,
                           const std::string& time_utc);
std::string GroupTableText(const std::vector<GroupRow>& groups);

}  // namespace aerofit::jobs

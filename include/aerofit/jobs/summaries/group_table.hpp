// The campaign table of a grouped fit (docs/fit-case.md, "Groups"), shaped like
// DREV-TM-9703's Table IX: one row per Mach group with its shots, mean Mach, mean
// squared yaw, every free term with its 1-sigma, and the residual RMS per channel.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "aerofit/data/fit_case.hpp"
#include "aerofit/estimation/linear/linear_reduction.hpp"
#include "aerofit/estimation/range/range_fit.hpp"

namespace aerofit::jobs {

/// Table VII's CD0 and CDSQ of a group: the drag of its shots' linear theory fitted
/// across them as C_D = C_D0 + C_D_delta2 delta^2 + C_DM (M - M_mean) (delta^2 each
/// shot's mean squared yaw, M its mid-arc Mach), weighted by 1/sigma^2, the sigmas
/// widened by the root of the reduced chi-square where it exceeds 1. Undetermined
/// (NaN, with the note) with fewer than three shots (two cannot tell the yaw's drag
/// from the Mach's) or yaws too alike to tell the slope from the scatter.
struct DragAcrossShots {
  estimation::Estimate c_d0, c_d_delta2, c_d_mach;
  double mach_reference = std::numeric_limits<double>::quiet_NaN();
  double correlation = std::numeric_limits<double>::quiet_NaN();  // of C_D0 and C_D_delta2
  int shots = 0;                                                  // with a measured C_D
  double chi_square;  // of the line through them (dof = shots - 2)
  std::string note;
};
DragAcrossShots FitDragAcrossShots(const estimation::FitResult& r);

/// McCoy's stability factors of a group (Modern Exterior Ballistics, eqs 10.71-10.76,
/// his rates per p D/V): S_g = I_x^2 (p/V)^2 / (2 rho S d I_y C_M_alpha), S_d = 2
/// (C_L_alpha + k_x^-2 C_M_p_alpha) / (C_L_alpha - C_D - k_y^-2 (C_M_q + C_M_alpha_dot)),
/// C_L_alpha = C_N_alpha - C_D, and the margin S_d (2 - S_d) - 1/S_g of his condition
/// 1/S_g < S_d (2 - S_d) (positive: both arms damp). At the group fit's coefficients
/// (zero yaw, the group's Mach) and its shots' mean (p/V)^2 and density (their linear
/// theory at mid-arc); the sigmas from the fit's covariance of the terms they use
/// (a held term adds none). NaN, with the note, where the spin is not known.
struct GroupStability {
  estimation::Estimate s_g, s_d, margin;
  double spin_per_m = std::numeric_limits<double>::quiet_NaN();  // the root-mean-square p/V
  std::string note;
};
GroupStability StabilityOfGroup(const estimation::FitResult& r,
                                const dynamics::VehicleModel<double>& vehicle, double mach);

struct GroupRow {
  std::string name;
  std::vector<std::string> shots;
  double mach = 0.0;                           // mean launch Mach of its shots
  double mean_squared_yaw_rad2 = 0.0;          // mean over its shots (linear-theory arms)
  double mean_max_yaw_rad = 0.0;               // mean of its shots' largest yaw (Table IX's abarm)
  const estimation::FitResult* fit = nullptr;  // the group's fit (owned by its FitRun)
  DragAcrossShots drag;                        // CD0 and CDSQ from its shots' linear theory
  GroupStability stability;                    // S_g, S_d and the dynamic margin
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

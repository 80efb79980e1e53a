// Starting values of the free aero terms from the shots' linear-theory reductions
// (docs/linear-theory.md, "Starting the 6-DOF fit"), so that a campaign can be
// reduced with no guessed database: a free term whose start is missing (0) or more
// than 50 % off the reductions' value starts from that value.
#pragma once

#include <string>
#include <vector>

#include "aerofit/dynamics/aero_database.hpp"
#include "aerofit/estimation/linear/linear_reduction.hpp"
#include "aerofit/estimation/toolkit/free_coefficients.hpp"

namespace aerofit::estimation {

/// Adjusts `free[*].initial` in place; returns one line per term it changed. The
/// terms linear theory gives: C_A_T[0] (the drag C_D at small yaw), C_N_T[1]
/// (C_N_alpha), C_m0_T[1] (C_m_alpha), C_m_q_plus_alpha_dot[0], C_n_p_alpha[0] and
/// C_lp[0], for constant or polynomial curves in alpha_T (or alpha); each a robust
/// weighted mean over the shots that measure it (linear_start.cpp: outliers named in
/// the line and left out, no shot above half the weight).
std::vector<std::string> StartFromLinearTheory(const dynamics::AeroDatabase<double>& start,
                                               const std::vector<LinearReduction>& shots,
                                               std::vector<FreeCoefficient>* free);

}  // namespace aerofit::estimation

// The settings that define a database's coefficients, as the summaries record them
// under "reference" (fit_summary.json, reconstruct_summary.json,
// validate_summary.json; docs/fit-case.md, "Output files").
#pragma once

#include <Eigen/Core>

#include "aerofit/dynamics/aero_database.hpp"
#include "aerofit/jobs/summaries/json.hpp"

namespace aerofit::jobs {

/// length_m, area_m2, roll/pitch/yaw_length_m, rate_nondim, static_model and
/// centre_of_mass_m {xi_m, eta_m, zeta_m}.
Json ReferenceJson(const dynamics::AeroDatabase<double>& db,
                   const Eigen::Vector3d& centre_of_mass_m);

}  // namespace aerofit::jobs

// What `aerofit reconstruct` writes and prints (docs/reconstruct.md, "Output"):
// trajectory_<flight>.csv (the reconstructed state with the 1-sigma of altitude,
// speed, Mach, dynamic pressure and alpha_T), residuals.csv (one row per sample and
// channel), reconstruct_summary.json, and the readable report.
#pragma once

#include <string>
#include <vector>

#include "aerofit/data/flight_case.hpp"
#include "aerofit/dynamics/atmosphere.hpp"
#include "aerofit/estimation/flight/flight_fit.hpp"
#include "aerofit/jobs/reconstruct_inputs.hpp"

namespace aerofit::jobs {

/// trajectory_<flight>.csv: one row per trajectory point; `k` and `k_sigma` are the
/// flight's density scale and its 1-sigma (0 when the scale is not free). The
/// 1-sigma of q_inf = k rho(h) V^2 / 2 is from those of V, h and k, taken as
/// independent.
std::string ReconstructTrajectoryCsv(const std::vector<estimation::TrajectoryPoint>& points,
                                     const dynamics::Atmosphere& atmosphere, double k,
                                     double k_sigma);

/// residuals.csv of a reconstruction: flight,line,t_s,channel,measured,simulated,
/// residual,sigma,normalized_residual.
std::string FlightResidualsCsv(const std::vector<estimation::FlightResidualRow>& rows);

/// reconstruct_summary.json; `fitted_database` is the database's file name in the
/// output folder (null in the file when the reconstruction did not converge).
std::string ReconstructSummaryJson(const data::FlightCase& c, const ReconstructInputs& in,
                                   const estimation::ReconstructResult& r,
                                   const std::string& time_utc, const std::string& fitted_database);

/// The report `aerofit reconstruct` prints: every free term with its start, value
/// and 1-sigma, the biases and density scale, the residual statistics per channel.
std::string ReconstructReport(const data::FlightCase& c, const ReconstructInputs& in,
                              const estimation::ReconstructResult& r);

}  // namespace aerofit::jobs

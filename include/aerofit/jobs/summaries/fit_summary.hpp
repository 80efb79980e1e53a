// What `aerofit fit` and `aerofit replay` write (docs/fit-case.md, "Output files"):
// OUT_DIR/fit_summary.json (the record of a fit: the settings that define the
// coefficients, the estimates with their sigmas and correlations, per-shot
// statistics, the solver's figures), residuals.csv (one row per station and
// channel, also replay_residuals.csv), fitted_states.yaml (each shot's fitted
// initial state, which `replay` starts from), and the readable tables on stdout.
#pragma once

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "aerofit/data/fit_case.hpp"
#include "aerofit/estimation/range/range_fit.hpp"
#include "aerofit/jobs/fit_inputs.hpp"
#include "aerofit/jobs/summaries/json.hpp"

namespace aerofit::jobs {

/// The channel names of the residual files and summaries, with the unit the values
/// are written in: x_m, y_m, z_m, phi_deg, theta_deg, psi_deg.
const char* ChannelNameWithUnit(int channel);
/// `value_si` (m or rad) in the unit of ChannelNameWithUnit (m or deg).
double InChannelUnit(int channel, double value_si);

/// The settings of a range fit that the fit and validate summaries both record, in
/// this order: integrator, the integration's tolerances and step limits, Ceres'
/// iteration limit and tolerances, attitude_initial_guess_stations. Each summary
/// adds its own after them.
Json RangeFitSettingsJson(const estimation::FitOptions& o);

/// The current time, UTC, ISO 8601 ("2026-12-13T08:52:21Z"), as the summaries record it.
std::string NowUtc();

/// Facts about the run that FitResult does not hold.
struct FitRunInfo {
  std::string fitted_database;              // file name written in OUT_DIR; empty when none
  std::string time_utc;                     // when the fit ran, ISO 8601
  std::uint64_t memory_estimate_bytes = 0;  // estimation::EstimateRangeFitMemory; 0: not made
};

/// The JSON text of fit_summary.json (valid JSON: non-finite numbers are null).
std::string FitSummaryJson(const data::FitCase& c, const FitInputs& in,
                           const estimation::FitResult& r, const FitRunInfo& info);

/// The CSV text of residuals.csv: header
///   shot,station,line,t_s,channel,measured,simulated,residual,sigma,normalized_residual
/// then one row per station and channel (all six channels, in the order x_m, y_m,
/// z_m, phi_deg, theta_deg, psi_deg); `line` is the station's line in its data
/// file; measured, simulated, residual (measured - simulated, angles wrapped to
/// (-180, 180]) and sigma are in the unit the channel's name carries (m or deg);
/// normalized_residual = residual / sigma. A channel not measured at a station has
/// empty measured, residual, sigma and normalized_residual cells.
std::string ResidualsCsv(const std::vector<estimation::ResidualRow>& rows);

/// The YAML text of fitted_states.yaml: per shot its id, t0_s and the fitted
/// 13-state at t0 (position_m, velocity_body_m_s, rates_rad_s, quaternion e1..e4),
/// every number printed exactly.
std::string FittedStatesYaml(const data::FitCase& c, const estimation::FitResult& r);

/// The per-shot table (stations used, RMS residual per channel in m and deg).
void PrintShotTable(const std::vector<estimation::ShotStatistics>& shots, std::ostream& out);

/// The readable report of a fit on stdout.
void PrintFitReport(const data::FitCase& c, const FitInputs& in, const estimation::FitResult& r,
                    std::ostream& out);

}  // namespace aerofit::jobs

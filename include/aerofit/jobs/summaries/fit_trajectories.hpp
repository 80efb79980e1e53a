// The fitted (or replayed) motion of each shot, for `aerofit report` and for anyone
// plotting a fit (docs/report.md, "Trajectory files"): `aerofit fit` writes
// fit_trajectory_<shot>.csv and fit_stations_<shot>.csv, `aerofit replay`
// replay_trajectory_<shot>.csv and replay_stations_<shot>.csv.
//
// The trajectory file is the shot flown from its fitted initial state with the
// fitted database, as `replay` flies it, sampled at every station time and at
// kTrajectorySubdivisions - 1 evenly spaced times between consecutive stations. The
// stations file gives, per station, the wind angles of the data: the range measures
// position and attitude, not velocity, so the measured alpha and beta are those of
// the measured attitude (T_BP from the measured psi, theta, phi, eq 23) against the
// fitted planet-frame velocity at that station.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/fit_case.hpp"
#include "aerofit/dynamics/aero_database.hpp"
#include "aerofit/dynamics/simulation_settings.hpp"
#include "aerofit/dynamics/state.hpp"

namespace aerofit::jobs {

/// Samples per station interval of the trajectory file (10x the station density).
inline constexpr int kTrajectorySubdivisions = 10;

/// The two files of one shot, as CSV text.
struct ShotTrajectory {
  std::string shot;
  std::string trajectory_csv;
  std::string stations_csv;
};

/// The trajectory file's header, in column order: t_s, station (the station number
/// at a station time, empty between), x_m, y_m, z_m, vx_planet_m_s, vy_planet_m_s,
/// vz_planet_m_s, V_m_s, mach, alpha_deg, beta_deg, alpha_t_deg, phi_alpha_t_deg,
/// phi_deg, theta_deg, psi_deg, p_deg_s, q_deg_s, r_deg_s.
const std::vector<std::string>& TrajectoryFileColumns();

/// The stations file's header, in column order: shot, station, line, t_s,
/// measured_x_m, measured_phi_deg, measured_theta_deg, measured_psi_deg (empty where
/// not measured), phi_measured (1, or 0 when the station has no roll angle and the
/// simulated phi stands in), measured_alpha_deg, measured_beta_deg,
/// measured_alpha_t_deg (empty where theta or psi is not measured),
/// simulated_x_m, simulated_alpha_deg, simulated_beta_deg, simulated_alpha_t_deg,
/// vx_planet_m_s, vy_planet_m_s, vz_planet_m_s (the simulated velocity the measured
/// angles are taken against).
const std::vector<std::string>& StationsFileColumns();

/// Flies `shot` with `aero` from (t0_s, x0) with `settings` (as `replay` does: no
/// stop at the ground, to the last station time) and makes both files. Throws
/// std::runtime_error "integration failed at t = ... s: ..." when the integration
/// fails.
ShotTrajectory FlyShotTrajectory(const data::FitShot& shot,
                                 const dynamics::AeroDatabase<double>& aero, double t0_s,
                                 const dynamics::QuaternionState<double>& x0,
                                 const dynamics::SimulationSettings& settings);

/// DIR/PREFIX_trajectory_<shot>.csv and DIR/PREFIX_stations_<shot>.csv of every shot
/// of the case, in its order (PREFIX is "fit" or "replay").
std::vector<std::filesystem::path> ShotTrajectoryPaths(const std::filesystem::path& dir,
                                                       const std::string& prefix,
                                                       const data::FitCase& c);

/// Adds both files of every shot to `files` (written on its Commit) and returns
/// their paths.
std::vector<std::filesystem::path> WriteShotTrajectories(const std::filesystem::path& dir,
                                                         const std::string& prefix,
                                                         const std::vector<ShotTrajectory>& shots,
                                                         data::AtomicFileSet* files);

}  // namespace aerofit::jobs

// Range data from a simulation (`aerofit simulate CASE.yaml --range-data OUT.csv`):
// the simulated
// station and time samples as ballistic-range data (docs/range-data.md), with
// Gaussian noise of given sigmas: how the synthetic range tests in cases/ are made
// (docs/fit-case.md, "Making synthetic range data").
#pragma once

#include <cstdint>
#include <string>

#include "aerofit/data/case_file.hpp"
#include "aerofit/data/range_data.hpp"
#include "aerofit/dynamics/simulation_result.hpp"

namespace aerofit::jobs {

struct RangeDataOptions {
  std::string path;     // the file written (empty: DIR/range_data.csv of WriteSimulate)
  std::string shot_id;  // empty: the case's name
  std::uint64_t noise_seed = 1;
  double sigma_position_m = 0.0;  // noise on x, y, z, m (0: none)
  double sigma_angle_deg = 0.0;   // noise on phi, theta, psi, deg (0: none)
  double sigma_roll_deg = -1.0;   // noise on phi alone, deg (< 0: sigma_angle_deg)
  bool no_roll = false;           // phi not measured (empty cells)
};

/// An empty string if the options are usable (the path is not looked at), else the
/// message for the one-line error ("--sigma-angle-deg: must be finite and not negative").
std::string CheckRangeDataOptions(const RangeDataOptions& options, const std::string& case_name);

/// The station samples (kind station or time) of `result` as one shot of range
/// data: stations numbered 1, 2, ... in time order (a sample at the time of the one
/// before it is dropped), the planet-frame position and the Euler angles of eq (23)
/// plus noise. The noise is std::normal_distribution draws from std::mt19937_64
/// seeded with noise_seed, six per station in the order x, y, z, phi, theta, psi
/// (phi drawn even with no_roll, so the other channels' noise does not depend on
/// it), times the sigma of the channel; phi and psi are then wrapped to
/// [-180, 180] deg and theta clamped to [-90, 90] deg. Each row's sigma columns are
/// the noise sigmas (none where a sigma is 0).
data::RangeShotData RangeDataFromSimulation(const dynamics::SimulationResult& result,
                                            const RangeDataOptions& options,
                                            const std::string& case_name);

}  // namespace aerofit::jobs

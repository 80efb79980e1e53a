// What `aerofit disperse` reads (docs/disperse.md): the case with its
// `dispersions:` block and the folder of a converged run of it:
//  - a fit case and the `-o` folder of `aerofit fit`: fitted.aero.yaml (the mean),
//    fitted_states.yaml (each shot's start), fit_summary.json (the fitted aero terms
//    with their sigmas and correlations); each shot is followed at its station
//    times;
//  - a flight case and the `-o` folder of `aerofit reconstruct`:
//    reconstructed.aero.yaml, reconstruct_summary.json (the terms, and each flight's
//    density scale and wind profile as reconstructed) and trajectory_<flight>.csv
//    (the best-estimate state at the flight's first sample); each flight is followed
//    at its data's sample times, at most kMaxFlightTimes of them.
#pragma once

#include <string>
#include <vector>

#include "aerofit/estimation/dispersion/monte_carlo.hpp"

namespace aerofit::jobs {

using estimation::DispersedFlight;
using estimation::DispersedTerm;

/// A flight of a flight case is followed at most at this many of its sample times
/// (every k-th, and the last): a 100 Hz IMU's 6,001 would hold 0.3 MB per sample.
inline constexpr int kMaxFlightTimes = 601;

/// What the Monte Carlo engine draws from and flies (estimation::MonteCarloInputs),
/// and where it came from.
struct DisperseInputs : estimation::MonteCarloInputs {
  std::string kind;  // "fit" or "reconstruct": what `from_dir` holds
  std::string case_path, case_name;
  std::string from_dir;
  std::vector<std::string> files;  // every file read (the output guard)
};

/// Reads the case and the run in `from_dir` (a fit's folder when it holds
/// fit_summary.json, a reconstruction's when it holds reconstruct_summary.json; the
/// case must be of the same kind). Bad input (data::InputError, at the file, line
/// and key): a folder without the run's files; a run of another case; a run that did
/// not converge or has no covariance; an undetermined term (no distribution to draw
/// it from) when the dispersions draw the aero terms; correlations that are not a
/// symmetric matrix of the parameters with unit diagonal. The covariance's positive
/// semi-definiteness is checked where it is factored (Disperse).
DisperseInputs ReadDisperseInputs(const std::string& case_path, const std::string& from_dir);

}  // namespace aerofit::jobs

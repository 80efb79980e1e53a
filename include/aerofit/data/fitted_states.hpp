#pragma once
// fitted_states.yaml: the fitted initial state of each shot of a fit, written by
// aerofit fit (and each group of a campaign), read by aerofit replay (issue 12: the
// format's reader and writer in one place). docs/fit-case.md has the format.
#include <map>
#include <string>
#include <vector>

#include "aerofit/data/fit_case.hpp"
#include "aerofit/dynamics/state.hpp"

namespace aerofit::data {

struct FittedShotState {
  std::string id;
  double t0_s = 0.0;  // the shot's first station time
  /// Planet-frame position (Z down), body velocity, body rates, Euler parameters
  /// e1 e2 e3 e4 (e4 the scalar part): the 13-state of docs/model.md.
  dynamics::QuaternionState<double> x;
};

/// The file's text (every number exact, so that a replay flies the fitted state).
std::string FittedStatesYaml(const std::string& case_name,
                             const std::vector<FittedShotState>& shots);

/// Reads `path` and checks it against the fit case: every shot of the case once and
/// no other, each t0_s its first station's time (to 1e-9 s; the data changed
/// otherwise), unit Euler parameters (to 1e-6; normalised). Throws InputError at the
/// file, line and key.
std::map<std::string, FittedShotState> ReadFittedStates(const std::string& path, const FitCase& c);

}  // namespace aerofit::data

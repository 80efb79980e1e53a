// The blocks of a fit case, each read by its own function (fit_case_*.cpp). Internal
// to aerofit_data: ReadFitCase in fit_case.cpp is the interface.
#pragma once

#include "data/fit_case.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data::fit_case_sections {

/// `free:` (optional list) and `tie_yaw_to_pitch:`. Needs c->model.aero (the starting
/// database); sets c->free and c->tie_yaw_to_pitch, and puts every free term's
/// initial value (and the tied yaw curve) into c->model.aero.
void ReadFree(const YamlMap& root, FitCase* c);

/// `shots:` (required list): reads every data file, checks that each shot has enough
/// rows and that every row belongs to a shot, resolves sigmas (needs
/// c->default_sigma) and builds each shot's model from c->model and its conditions.
void ReadShots(const YamlMap& root, FitCase* c);

}  // namespace aerofit::data::fit_case_sections

// The blocks of a case file, each read by its own function (case_*.cpp). Internal to
// aerofit_data: ReadCase in case_file.cpp is the interface.
#pragma once

#include "data/case_file.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data::case_sections {

/// `vehicle:` mass properties and centre of mass. Sets model->body, model->r_cm_m.
void ReadVehicle(const YamlMap& vehicle, dynamics::VehicleModel<double>* model);

/// `environment:` gravity and atmosphere. Sets model->gravity, model->atmosphere.
void ReadEnvironment(const YamlMap& environment, dynamics::VehicleModel<double>* model);

/// `initial_state:` position, velocity (speed and wind angles), attitude, rates, t0.
void ReadInitialState(const YamlMap& initial, CaseFile* c);

/// `output:` end time and sample times or stations. Needs c->t0_s.
void ReadOutput(const YamlMap& output, CaseFile* c);

/// `settings:` (optional block) attitude form, formulation, integrator, tolerances.
void ReadSettings(const YamlMap& settings, dynamics::SimulationSettings* s);

}  // namespace aerofit::data::case_sections

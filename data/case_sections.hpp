// The blocks of a case file, each read by its own function (case_*.cpp). Internal to
// aerofit_data: ReadCase in case_file.cpp is the interface.
#pragma once

#include <cstddef>
#include <string>

#include "aerofit/data/case_file.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data::case_sections {

/// The three kinds of case, told apart by the block only each has: a fit case's
/// `shots:`, a flight case's `flights:`, a simulation case's `output:`.
enum class CaseKind { kSimulation, kFit, kFlight };

/// Refuses a case of another kind than `wanted`, at the key that shows its kind,
/// saying what it is and which commands read it (instead of the first key the
/// wanted kind does not know). A case of no recognisable kind passes (its own keys'
/// errors say the rest).
void CheckCaseKind(const YamlMap& root, CaseKind wanted);

/// `name:` (safe as a folder name) and optional `description:`.
void ReadNameAndDescription(const YamlMap& root, std::string* name, std::string* description);

/// `aero:` the database file (relative to the case), and the check that its centre of
/// mass is the vehicle's (dynamic coefficients cannot be moved). Sets model->aero.
void ReadCaseAeroDatabase(const YamlMap& root, const YamlMap& vehicle, const std::string& case_path,
                          dynamics::VehicleModel<double>* model, std::string* database_path,
                          AeroDatabaseMetadata* metadata);

/// `vehicle:` mass properties and centre of mass. Sets model->body, model->r_cm_m.
void ReadVehicle(const YamlMap& vehicle, dynamics::VehicleModel<double>* model);

/// `environment:` gravity and atmosphere. Sets model->gravity, model->atmosphere.
void ReadEnvironment(const YamlMap& environment, dynamics::VehicleModel<double>* model);

/// `initial_state:` position, velocity (speed and wind angles), attitude, rates, t0.
void ReadInitialState(const YamlMap& initial, CaseFile* c);

/// US 1976 is defined from -5 to 86 km: a start outside it is refused at the
/// `initial_state` block's altitude (or z) key; a flight that leaves it later holds
/// the end values and says so (docs/decisions.md, "Models outside their range").
/// Other atmospheres pass.
void CheckStartInsideAtmosphere(const YamlMap& initial, const dynamics::Atmosphere& atmosphere,
                                const dynamics::QuaternionState<double>& state);

/// `output:` end time and sample times or stations. Needs c->t0_s.
void ReadOutput(const YamlMap& output, CaseFile* c);

/// `settings:` (optional block) attitude form, formulation, integrator, tolerances.
void ReadSettings(const YamlMap& settings, dynamics::SimulationSettings* s);

/// More integration steps than this is a typing mistake (a step takes a microsecond
/// or more: 10^12 steps is eleven days).
inline constexpr long kMaxSteps = 1'000'000'000'000;

/// `max_steps` of a settings block (`fallback` when absent): a whole number from 1 to
/// kMaxSteps; a larger one is refused as too large, naming the limit.
long ReadMaxSteps(const YamlMap& settings, long fallback);

/// The integrator's tolerances, each within what a step can meet and what still
/// checks the state (docs/case-format.md, "settings"): relative_tolerance from 1e-15
/// (a double's rounding, 2.2e-16, is the floor a step cannot beat) to 1e-3 (0.1 % of
/// the state per step: beyond that a flown trajectory is no longer the model's
/// motion); absolute_tolerance from 0 to 1e-3 (the state holds a unit quaternion, whose
/// error a larger one leaves unchecked). Refused at the key.
void ReadTolerances(const YamlMap& settings, double* relative_tolerance,
                    double* absolute_tolerance);

/// The longest shot, flight or group name a case may give, in bytes: each names
/// output files (fit_trajectory_NAME.csv.tmp, sample_N_NAME.csv.tmp, group_NAME/),
/// and a name of a file is at most 255 bytes (NAME_MAX) on Linux file systems. So a
/// case whose names would make a file name too long is refused when it is read, not
/// when its last output is written.
inline constexpr std::size_t kMaxNameBytes = 200;

/// Refuses `name` at `key` of `m` when longer than kMaxNameBytes.
void CheckNameLength(const YamlMap& m, const std::string& key, const std::string& name);

/// Refuses mass properties whose inertia tensor is not positive definite, at the key
/// that broke it: a moment of inertia that is not positive, else the product of
/// inertia whose 2x2 minor is not positive (ixx iyy - ixy^2 <= 0 for ixy_kg_m2),
/// else the product with the largest |Ixy| / sqrt(Ixx Iyy). `context` ends the
/// message (where the other values came from).
void CheckInertia(const YamlMap& m, const dynamics::MassProperties& p, const std::string& context);

}  // namespace aerofit::data::case_sections

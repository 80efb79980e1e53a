// The blocks of a fit case, each read by its own function (fit_case_*.cpp). Internal
// to aerofit_data: ReadFitCase in fit_case.cpp is the interface.
#pragma once

#include <string>
#include <vector>

#include "aerofit/data/fit_case.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data::fit_case_sections {

/// `free:` (optional list) and `tie_yaw_to_pitch:`. Needs c->model.aero (the starting
/// database); sets c->free and c->tie_yaw_to_pitch, and puts every free term's
/// initial value (and the tied yaw curve) into c->model.aero.
void ReadFree(const YamlMap& root, FitCase* c);

/// What the `free:` list of a case is read against: ReadFree's, shared with the
/// flight case (data/flight_case.cpp).
struct FreeListContext {
  std::string aero_database_path;  // for messages
  bool tie_yaw_to_pitch = false;   // C_n_r_minus_beta_dot is C_m_q_plus_alpha_dot
  bool allow_terms_all = false;    // `terms: all` accepted (flight cases)
};

/// The `free:` list of `root` (optional; none: empty), the terms' initial values put
/// into `db`, and with the tie the yaw curve set from the pitch curve (after checking
/// that the starting database gives no other). ReadFree without the FitCase.
std::vector<FreeCoefficientSpec> ReadFreeList(const YamlMap& root, const FreeListContext& context,
                                              dynamics::AeroDatabase<double>* db);

/// `settings:` of a fit case (integrator, tolerances, Ceres settings); also the
/// flight case's. `m` may be an empty mapping (all defaults).
void ReadFitSettings(const YamlMap& m, FitSettings* s);

/// A `spin:` mapping (the case's or a shot's; docs/fit-case.md, "Spin"): one of
/// twist_calibres_per_turn (calibres of `calibre_m`), twist_m_per_turn or p0_rad_s
/// (p0_deg_s), optionally sigma_percent or (with p0) sigma_p0_rad_s for a prior
/// instead of a hold, and direction: right | left. `direction` is the case's
/// direction for a shot's mapping (empty: any sign). Throws InputError at the key.
SpinSpec ReadSpin(const YamlMap& m, double calibre_m, std::string* direction);

/// `shots:` (required list): reads every data file, checks that each shot has enough
/// rows and that every row belongs to a shot, resolves sigmas (needs
/// c->default_sigma) and builds each shot's model from c->model and its conditions.
void ReadShots(const YamlMap& root, FitCase* c);

}  // namespace aerofit::data::fit_case_sections

// A fit case (docs/fit-case.md): one YAML describing a ballistic-range data reduction
// — the vehicle, its environment, the starting aero database, which coefficients are
// free (terms, initial values, bounds), default sigmas, the loss, the solver
// settings, and the shots with their data files and conditions. ReadFitCase
// validates everything and converts to SI units and radians, so that estimation/
// builds its Ceres problem from this struct alone.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/dispersions.hpp"
#include "aerofit/data/range_data.hpp"
#include "aerofit/dynamics/rk_settings.hpp"
#include "aerofit/dynamics/simulation_settings.hpp"
#include "aerofit/dynamics/vehicle_model.hpp"

namespace aerofit::data {

/// The names of the aero database curves a fit may free, as in the database file:
/// C_A, C_Y, C_N, C_l, C_m, C_n (static_model body_axes), C_A_T, C_N_T, C_l0_T,
/// C_m0_T (axisymmetric), C_lp, C_m_q_plus_alpha_dot, C_n_r_minus_beta_dot, C_mq,
/// C_nr (dynamic).
const std::vector<std::string>& FreeableCoefficientNames();

/// The curve of `database` with that name (FreeableCoefficientNames()), or nullptr.
dynamics::Curve<double>* CurveByName(dynamics::AeroDatabase<double>* database,
                                     const std::string& name);
const dynamics::Curve<double>* CurveByName(const dynamics::AeroDatabase<double>& database,
                                           const std::string& name);

/// One free coefficient curve: which of its numbers the fit adjusts.
struct FreeCoefficientSpec {
  std::string coefficient;  // a FreeableCoefficientNames() entry
  int line = 0;             // line of the item in the fit case, for messages
  /// Indices into the curve's numbers, distinct, in the order given: a constant's
  /// value (0), a polynomial's coefficient c_k (k), a table's node value (k, or
  /// m * angle_nodes + j for a (Mach, angle) table, row-major as in dynamics::Curve).
  std::vector<int> terms;
  /// One per term. `initial` is what FitCase::model holds (the starting database's
  /// values unless the case gave others); lower/upper are -inf/+inf when absent.
  std::vector<double> initial, lower, upper;
};

struct FitSettings {
  /// How each shot is integrated: integrator (default dop853), tolerances, steps.
  /// Always the quaternion attitude form and the exact formulation.
  /// Defaults as estimation::FitOptions: rtol 1e-9 (~3e-8 relative state error over
  /// a 26-cycle shot, far below range noise), atol 1e-12.
  dynamics::SimulationSettings simulation = [] {
    dynamics::SimulationSettings s;
    s.integrator = dynamics::IntegratorKind::kDop853;
    s.relative_tolerance = 1e-9;
    s.absolute_tolerance = 1e-12;
    return s;
  }();
  // Ceres' Solver::Options of the same names (max_iterations is
  // max_num_iterations), for the last stage of the fit (estimation::FitOptions).
  int max_iterations = 50;
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-10;
  /// How many first stations of a shot the automatic initial state is estimated
  /// from (>= 2; a shot with fewer stations uses all it has).
  int attitude_initial_guess_stations = 3;
  /// Relative tolerance of the Jet integration that gives the Jacobian (0: the
  /// residuals' own), as estimation::FitOptions::jacobian_relative_tolerance.
  double jacobian_relative_tolerance = 1e-6;
  /// Each shot's starting state from its linear-theory reduction (`initial_state:
  /// linear_theory`, the default) or the quadratic guess (`quadratic`).
  bool initial_state_from_linear_theory = true;
  /// Free terms whose start is missing (0) or 50 % off start from linear theory.
  bool start_from_linear_theory = false;
  /// Threads of the fit (0: every core); `--threads` overrides it.
  int threads = 0;
  /// Ceres' trust-region strategy: "levenberg_marquardt" or "dogleg" (traditional);
  /// empty: Levenberg-Marquardt.
  std::string trust_region;
  /// `integration_frame`: auto (the default), body or non_rolling
  /// (estimation::FitOptions::frame, dynamics/non_rolling.hpp).
  dynamics::IntegrationFrame integration_frame = dynamics::IntegrationFrame::kAuto;
};

/// The spin of a shot whose range data carry no roll (a shell's; docs/fit-case.md,
/// "Spin"): the barrel's twist, p0 = 2 pi V0 / twist at the first station's speed V0,
/// or p0 itself; held, or a Gaussian prior. Signed: p > 0 is a right-hand spin (the
/// body x axis forward, clockwise seen from behind), a right-hand twist positive.
struct SpinSpec {
  enum class Source { kNone, kTwist, kP0 };
  Source source = Source::kNone;
  double twist_m_per_turn = 0.0;  // kTwist: metres of travel per turn, signed
  double p0_rad_s = 0.0;          // kP0
  double sigma_fraction = 0.0;    // the prior's 1-sigma as a fraction of p0; 0: held
  std::string direction;          // "right", "left" or empty (any sign)
  int line = 0;                   // line of the `spin:` mapping, for messages
};

/// One shot of the fit: its model (the case's, with this shot's conditions) and its
/// measurements, every present value's sigma resolved (the row's override, or the
/// case's default); a value not present has sigma 0.
struct FitShot {
  std::string id;
  int line = 0;  // line of the shot's entry in the fit case
  /// The Mach group the shot belongs to (docs/fit-case.md, "Groups"): each group is
  /// its own multiple fit. Empty: the case has no groups (one fit of every shot).
  std::string group;
  int group_line = 0;
  dynamics::VehicleModel<double> model;
  RangeShotData data;
  SpinSpec spin;  // the shot's `spin:`, else the case's
};

struct FitCase {
  std::string path;  // as given to ReadFitCase
  std::string name;  // a file-name-safe identifier: [A-Za-z0-9_.-]+
  std::string description;
  /// The case's vehicle, environment and starting aero database, with every free
  /// term at its initial value (and C_n_r_minus_beta_dot replaced by the tied
  /// C_m_q_plus_alpha_dot when tie_yaw_to_pitch). Per-shot models are in `shots`.
  dynamics::VehicleModel<double> model;
  AeroDatabaseMetadata aero_metadata;
  std::string aero_database_path;  // resolved against the case file's directory
  std::vector<FreeCoefficientSpec> free;
  /// C_n(r-beta_dot)(beta) is the curve C_m(q+alpha_dot)(alpha), with beta for alpha
  /// (an axisymmetric body); C_n_r_minus_beta_dot is then never itself free.
  bool tie_yaw_to_pitch = false;
  /// Default 1-sigma per channel: position (m; x, y, z), phi, theta, psi (rad).
  /// 0 where the case gives none (then every such measured value has a row sigma).
  std::array<double, 4> default_sigma{};
  /// true: the sigmas are nominal, and the covariance is scaled by the reduced
  /// chi-square; false: they are trusted as given.
  bool sigmas_nominal = true;
  std::string loss = "none";  // none, huber or cauchy
  double loss_scale = 0.0;    // in units of sigma; 3 by default for huber and cauchy
  FitSettings settings;
  SpinSpec spin;               // the case's `spin:` (every shot's unless it gives its own)
  std::vector<FitShot> shots;  // in the order of the case
  /// The optional `dispersions:` block, for `aerofit disperse`; the fit ignores it.
  Dispersions dispersions;
};

/// Reads, converts and validates a fit case, its aero database and its data files.
/// Throws InputError naming file, line and key (or CSV column) on any bad input.
FitCase ReadFitCase(const std::string& path);

}  // namespace aerofit::data

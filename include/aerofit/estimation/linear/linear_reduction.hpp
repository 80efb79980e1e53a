// The linear-theory reduction of one range shot, as ranges do before any 6-DOF fit
// (DREV-TM-9703, Table VII; McCoy ch. 10): drag from the velocity decay, the
// tricyclic fit of the attitude, the roll rate and its decay, the swerve, and from
// them C_m_alpha, C_m(q+alpha_dot), C_N_alpha, the Magnus moment and S_g, each with
// its 1-sigma. docs/linear-theory.md, "Reduction of a shot".
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "aerofit/dynamics/state.hpp"
#include "aerofit/estimation/linear/epicyclic.hpp"
#include "aerofit/estimation/linear/tricyclic_fit.hpp"
#include "aerofit/estimation/range/measurements.hpp"

namespace aerofit::estimation {

/// A value and its 1-sigma; `sigma` NaN where it could not be computed, `value` NaN
/// where the quantity was not determined (with the reason in `note`).
struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  double sigma = std::numeric_limits<double>::quiet_NaN();
  std::string note;  // "held at the database's value", "not determined: ...", ...
  /// Not measured: a value taken from elsewhere (the database) so that the reduction
  /// can go on. Written as an empty cell with its note, never as a number.
  bool held = false;
  bool Determined() const { return std::isfinite(value); }
  bool Measured() const { return Determined() && !held; }
};

struct LinearReductionOptions {
  /// Below this amplitude of both arms, in units of the angle noise, the shot has
  /// no epicyclic motion to reduce.
  double min_arm_to_noise = 3.0;
  /// Magnus moment solved only when the roll over the arc exceeds this (rad):
  /// without spin it does not enter the motion.
  double min_roll_for_magnus_rad = 3.0;
  TricyclicOptions tricyclic;
};

/// Where a reduction's spin came from (docs/linear-theory.md, "Spin").
enum class SpinSource { kNone, kRoll, kTwist, kP0, kArms };

/// What the check of the spin found: the arms' own spin against the body's static
/// stability, the measured roll and the twist.
enum class SpinCheck {
  kOk,
  /// Both arms turn the same way on a body the database makes statically stable
  /// (C_m_alpha < 0): their product would be -M > 0, so the spin they imply is an
  /// artefact of the fit, not the body's (a statically unstable shell's arms turn
  /// with the spin: right, not a failure).
  kArmsSameWayOnStableBody,
  kArmsContradictSpin,   // the arms' spin is not the roll's, the twist's or p0's
  kRollContradictsTwist  // the measured roll is not the twist's (or p0's) spin
};

const char* SpinSourceName(SpinSource s);  // "roll", "twist", "p0", "arms", "none"
const char* SpinCheckName(SpinCheck c);    // "ok", "arms_same_way_stable", ...

struct LinearReduction {
  std::string shot;
  bool ok = false;                 // the drag and attitude fits ran
  bool epicyclic = false;          // an epicyclic motion was found above the noise
  std::vector<std::string> notes;  // per-shot remarks for the user

  double t0_s = 0.0, x0_m = 0.0;
  Estimate speed_m_s;          // at the first station
  double mach = 0.0;           // at the first station
  double density_kg_m3 = 0.0;  // at the mean altitude
  double arc_m = 0.0;
  double mean_squared_yaw_rad2 = 0.0;  // mean of |xi_arms|^2 over the arc
  double max_yaw_rad = 0.0;            // the largest |xi_arms| over the arc
  Estimate c_drag;                     // at the shot's mean squared yaw
  Estimate spin_rad_s;                 // p at the first station
  /// The arc's mid-point: where the constant-coefficient arc's C_D, C_m_alpha, ...
  /// belong (the arms and the velocity decay average over the arc). The moment
  /// coefficients and S_g are solved with the arc's mean p/V: the arms' own for a
  /// gyroscopic body, else the external spin's (docs/linear-theory.md, "Spin").
  double mid_speed_m_s = 0.0, mid_mach = 0.0;
  Estimate mid_spin_rad_s;  // p at the mid-point (from the roll, twist, p0 or arms)
  SpinSource spin_source = SpinSource::kNone;
  SpinCheck spin_check = SpinCheck::kOk;
  Estimate spin_decay_per_m;  // d ln(p/V)/ds
  Estimate c_lp;
  Estimate c_n_alpha;  // from the swerve (or held)
  Estimate c_m_alpha, c_mq_alpha_dot, c_n_p_alpha;
  Estimate gyroscopic_stability;
  /// McCoy's dynamic stability factor S_d = 2 (C_L_alpha + k_x^-2 C_M_p_alpha) /
  /// (C_L_alpha - C_D - k_y^-2 (C_M_q + C_M_alpha_dot)) (rates per p D/V), and the
  /// margin S_d (2 - S_d) - 1/S_g of his dynamic-stability condition 1/S_g < S_d
  /// (2 - S_d): positive where both arms damp.
  Estimate dynamic_stability, dynamic_margin;
  Estimate repose_yaw_rad;  // |yaw of repose| (arc-mean trend of axis minus velocity)
  TricyclicResult tricyclic;
  double position_rms_m = 0.0;

  /// Initial state at the first station from these fits (planet-frame position,
  /// body velocity, rates, attitude): the start of the 6-DOF fit.
  bool has_initial_state = false;
  dynamics::QuaternionState<double> initial_state;
};

/// Reduces one shot. `shot.model` supplies the mass properties, reference geometry,
/// atmosphere and gravity; its aero database supplies the values held (the Magnus
/// force, and C_N_alpha when the swerve does not determine it).
LinearReduction ReduceShot(const ShotMeasurements& shot,
                           const LinearReductionOptions& options = {});

}  // namespace aerofit::estimation

// The kinematic reconstruction (docs/kinematic.md): an output-error fit of the
// kinematic equations driven by the IMU (estimation/flight/kinematic_model.hpp) to the
// flight's position, pressure and air data, with the aerodynamic force coefficients
// along the path fitted at the same time by equation error on the accelerometer:
//
//   f_B (corrected reading) = F_aero(x, database) / m   + noise,
//
// the free force terms of the database (C_A_T's Mach nodes, C_N_T, ...) fitted to it.
// One Ceres problem: the starting state (position, velocity, attitude on its
// manifold), the IMU's biases, scale factors and time offset, the static source's K
// and the force terms, with one covariance for all, the verdict per channel and the
// sigmas corrected for coloured residuals (estimation/flight/coloured_residuals.hpp), so
// that C_A(Mach) comes with sigmas even where the moments are unknown.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "aerofit/dynamics/aero_database.hpp"
#include "aerofit/dynamics/state.hpp"
#include "aerofit/estimation/flight/flight_measurements.hpp"
#include "aerofit/estimation/flight/flight_verdict.hpp"
#include "aerofit/estimation/flight/kinematic_inputs.hpp"
#include "aerofit/estimation/flight/static_source.hpp"
#include "aerofit/estimation/flight/strapdown.hpp"
#include "aerofit/estimation/range/range_fit.hpp"
#include "aerofit/estimation/toolkit/free_coefficients.hpp"
#include "aerofit/estimation/toolkit/parameter_priors.hpp"
#include "aerofit/estimation/toolkit/residual_statistics.hpp"

namespace aerofit::estimation {

/// A force term whose correlation with a free thrust scale exceeds this is not
/// determined beyond it (a 5 % thrust error is about half the drag in a burn).
inline constexpr double kThrustScaleDegenerate = 0.95;

struct KinematicOptions {
  KinematicMounting mounting;
  /// Sensor-axis error parameters estimated (else held at 0, or at the strapdown's
  /// rest estimate for the biases).
  bool gyro_bias = false, accel_bias = false, gyro_scale = false, accel_scale = false;
  /// The IMU's misalignment to the vehicle's axis (KinematicImuErrors): two small
  /// angles, about body y and z, free (else none). Seen through the force rows:
  /// the thrust and the drag along the vehicle's axis, not the board's.
  bool misalignment = false;
  /// The IMU's time offset against the flight's clock (the readings logged at t are
  /// the quantities at t + dt): held at `time_offset_initial_s`, or free.
  bool time_offset_free = false;
  double time_offset_initial_s = 0.0;
  /// The static port of p_pa (aerofit/estimation/flight/static_source.hpp).
  StaticSourceModel static_source;
  std::vector<double> static_k_initial = {0.0};
  bool static_k_free = false;
  /// The GNSS latency (estimation/flight/gnss_fix.hpp): held at `gnss_latency_s`, or free.
  double gnss_latency_s = 0.0;
  bool gnss_latency_free = false;
  /// Equation-error rows on the body's y and z accelerometer axes too (the normal
  /// and side force); the axial row is always fitted.
  bool normal_force_rows = false;
  /// The start: a strapdown from the rail, else `initial_guess`, else the data's
  /// guess (InitialFlightGuess).
  std::optional<StrapdownOptions> strapdown;
  bool has_initial_guess = false;
  dynamics::QuaternionState<double> initial_guess;
  int max_iterations = 100;
  double function_tolerance = 1e-10, gradient_tolerance = 1e-10, parameter_tolerance = 1e-10;
  bool progress = false;
  int threads = 1;
  /// After the fit, fly on from the window's end as a point mass (drag C_A(Mach) of
  /// the fitted database along the airspeed, gravity, the case's wind) to apogee.
  bool predict_apogee = false;
  /// A motor (the boost): thrust along body x and the burning mass in the force rows
  /// (KinematicMotor; vehicle mass = the burnout mass). Its ignition (the log's time
  /// of the table's zero), thrust scale and power-on C_A offset, each free or held.
  std::optional<KinematicMotor> motor;
  double ignition_s = 0.0, thrust_scale = 1.0, power_on_c_a = 0.0;
  bool ignition_free = false, thrust_scale_free = false, power_on_c_a_free = false;
  /// Holds and Gaussian priors on named parameters (KinematicParameterNames; the
  /// attitude's tangent coordinates take none).
  std::vector<ParameterPrior> priors;
  bool IsValid(std::string* error) const;
};

/// One fitted channel's statistics and verdict. `channel` is a FlightChannel, or for
/// the equation-error rows kKinematicForceChannel + body axis (0 axial, 1 side, 2 normal).
inline constexpr int kKinematicForceChannel = 100;
struct KinematicChannel {
  int channel = 0;
  std::string name;  // "p_pa", "gnss_n_m", "axial specific force"
  ResidualStatistics statistics;
  ChannelVerdict verdict;
};

/// One point of the reconstructed path, at an IMU reading.
struct KinematicTrajectoryRow {
  double t_s = 0;
  Eigen::Vector3d r_planet_m, v_planet_m_s;
  double phi_rad = 0, theta_rad = 0, psi_rad = 0;
  double altitude_m = 0, airspeed_m_s = 0, mach = 0, dynamic_pressure_pa = 0, alpha_total_rad = 0;
  /// The force coefficients the corrected accelerometer says (C_A = -m f_x / (q S),
  /// C_N = -m f_z / (q S)) and the fitted database's at the same point.
  double c_a_measured = 0, c_a_model = 0, c_n_measured = 0, c_n_model = 0;
};

struct KinematicResidualRow {
  int line = 0;
  double t_s = 0;
  std::string channel;
  double measured = 0, predicted = 0, residual = 0, sigma = 0;
};

/// The point-mass flight on from the window's end to apogee (KinematicOptions::
/// predict_apogee), its 1-sigma from the covariance (by finite differences).
struct ApogeePrediction {
  bool computed = false;
  double from_t_s = 0;
  double t_s = std::numeric_limits<double>::quiet_NaN();
  double altitude_m = std::numeric_limits<double>::quiet_NaN();
  double altitude_sigma_m = std::numeric_limits<double>::quiet_NaN();
  std::string note;
};

struct KinematicResult {
  bool converged = false, usable = false, suspect = false;
  std::string termination, covariance_not_computed;
  int iterations = 0;
  double chi_square = 0, reduced_chi_square = 0;
  int measurements = 0, parameters = 0, dof = 0;
  double wall_time_s = 0;
  /// Every parameter (start state, IMU errors, K, force terms) in the tangent-space
  /// order of the covariance, with the coloured-residual sigma beside.
  std::vector<ParameterEstimate> estimates;
  std::vector<ColouredSigma> coloured_sigmas;  // one per estimate, same order
  /// With a free thrust scale: each estimate's correlation with it (NaN without
  /// covariance), and the force terms whose |correlation| exceeds
  /// kThrustScaleDegenerate (not determined beyond the thrust scale).
  std::vector<double> thrust_scale_correlation;
  std::vector<std::string> degenerate_with_thrust_scale;
  std::vector<std::string> undetermined;
  std::vector<std::string> held;            // fixed at their value (KinematicOptions::priors)
  std::vector<std::string> held_by_prior;   // the data alone hardly; its prior does
  std::vector<PriorOutcome> priors;         // one per prior that is not a hold
  std::vector<FreeCoefficient> free;        // as fitted
  std::vector<ParameterEstimate> aero;      // the force terms (subset of estimates)
  dynamics::AeroDatabase<double> database;  // the start with the fitted terms
  std::vector<OutsideFlownRange> outside_flown_range;
  FlownRange flown_range;
  std::vector<KinematicChannel> channels;
  std::vector<std::string> warnings;
  /// Channels in the flight that the kinematic mode does not read (Euler angles,
  /// alpha, beta), so that nobody thinks they were fitted.
  std::vector<std::string> channels_not_read;
  std::vector<KinematicTrajectoryRow> trajectory;
  std::vector<KinematicResidualRow> residuals;
  /// The start: where the first state came from and the strapdown's rest estimates.
  std::string start_from;
  /// With the propellant's place given (tanks, a grain): how far the centre of mass
  /// moved between the window's first and last reading (m); NaN otherwise.
  double centre_of_mass_shift_m = std::numeric_limits<double>::quiet_NaN();
  /// The launch rail, when the window starts on it (docs/kinematic.md, "The rail"):
  /// the lift-off the strapdown detected in the log, and the fitted path's rail exit
  /// (the first reading free of it) and speed there. NaN where there is none.
  struct RailOutcome {
    bool on_rail = false;
    double length_m = std::numeric_limits<double>::quiet_NaN();
    double liftoff_s = std::numeric_limits<double>::quiet_NaN();
    double exit_s = std::numeric_limits<double>::quiet_NaN();
    double exit_speed_m_s = std::numeric_limits<double>::quiet_NaN();
  } rail;
  ApogeePrediction apogee;

  std::string FullReport() const;
};

/// The parameters a prior or hold may name, as the summary names them (the 6-DOF
/// reconstruction's names where the quantity is the same: "ID gyro bias p_rad_s").
std::vector<std::string> KinematicParameterNames(const std::string& flight,
                                                 const std::vector<FreeCoefficient>& free,
                                                 const KinematicOptions& options);

/// The estimate of that name; null when there is none (held, or not a parameter).
const ParameterEstimate* FindKinematicEstimate(const KinematicResult& r, const std::string& name);

KinematicResult ReconstructKinematic(const FlightMeasurements& flight,
                                     const dynamics::AeroDatabase<double>& start,
                                     const std::vector<FreeCoefficient>& free,
                                     const KinematicOptions& options);

}  // namespace aerofit::estimation

// Flight trajectory reconstruction: the initial state of every multiple-shooting
// segment, aero coefficients (typically Mach-table nodes, shared by every flight),
// constant gyro and accelerometer biases and a density scale factor per flight,
// fitted by Levenberg-Marquardt (Ceres) to a flight's sensor data, with continuity
// residuals joining the segments and an optional smoothness regularisation of the
// tables. Covariance as in the range fit: 1-sigma, correlations, and the names of
// the parameters the data cannot determine (docs/reconstruct.md).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "aerofit/dynamics/aero_database.hpp"
#include "aerofit/dynamics/rk_settings.hpp"
#include "aerofit/dynamics/state.hpp"
#include "aerofit/estimation/flight/flight_measurements.hpp"
#include "aerofit/estimation/flight/flight_verdict.hpp"
#include "aerofit/estimation/flight/imu_model.hpp"
#include "aerofit/estimation/flight/strapdown.hpp"
#include "aerofit/estimation/range/range_fit.hpp"
#include "aerofit/estimation/toolkit/free_coefficients.hpp"
#include "aerofit/estimation/toolkit/parameter_priors.hpp"

namespace aerofit::estimation {

struct ReconstructOptions {
  int segments = 6;  // multiple shooting; 1 = single shooting
  bool gyro_bias = false, accel_bias = false, density_scale = false;
  double density_scale_initial = 1.0;
  double regularisation_weight = 0.0;  // smoothness of free table nodes (0: none)
  /// The wind profile estimated per flight (docs/reconstruct.md, "Wind"): its node
  /// altitudes (m, increasing; empty: the flights' wind is held) and which of the
  /// north, east and down components are free. The starting values are each flight
  /// model's wind at the nodes; `wind_smoothness_m_s` > 0 adds the second
  /// differences of the free nodes divided by it (the Mach tables' smoothness).
  std::vector<double> wind_altitude_m;
  std::array<bool, 3> wind_free{};
  double wind_smoothness_m_s = 0.0;
  /// The IMU as mounted (aerofit/estimation/flight/imu_model.hpp): axes, lever arm, which scale
  /// factors and time offsets are estimated (per flight). The default is the ideal
  /// IMU in body axes at the centre of mass.
  ImuModel imu;
  /// The static port of the p_pa channel (aerofit/estimation/flight/static_source.hpp,
  /// docs/reconstruct.md "Static pressure"): K's Mach nodes (none: one constant K),
  /// the starting (or held) K at each, free or held (free: a block per flight), and
  /// the lag tau (s, held).
  std::vector<double> static_k_mach_nodes;
  std::vector<double> static_k_initial = {0.0};
  bool static_k_free = false;
  double static_lag_s = 0.0;
  /// The GNSS latency (s) of the gnss_*_m channels (estimation/flight/gnss_fix.hpp): its
  /// starting (or held) value, free or held (free: a block per flight).
  double gnss_latency_initial_s = 0.0;
  bool gnss_latency_free = false;
  bool tie_yaw_to_pitch = false;
  bool sigmas_nominal = true;  // scale the covariance by the reduced chi-square
  /// Initial-state guess at the first sample (a case's initial_state); without one
  /// it comes from the data (InitialFlightGuess).
  bool has_initial_guess = false;
  dynamics::QuaternionState<double> initial_guess;
  /// Segment initial states from the data (position and velocity from the position
  /// channels, attitude by integrating the gyros from the first state, rates from
  /// the gyros). Off: from one integration of the starting model from the first
  /// state (what single shooting would fly).
  bool segment_states_from_data = true;
  /// A strapdown start from the launch rail (aerofit/estimation/flight/strapdown.hpp): each
  /// flight's first state and every segment start are the strapdown trajectory's
  /// (of FlightMeasurements::start_samples, or `samples`), and estimated gyro and
  /// accelerometer biases start at its rest estimates. Overrides `initial_guess` and
  /// `segment_states_from_data`.
  std::optional<StrapdownOptions> strapdown;
  dynamics::RungeKuttaSettings integration = [] {
    dynamics::RungeKuttaSettings s;
    s.relative_tolerance = 1e-8;
    s.absolute_tolerance = 1e-11;
    s.max_steps = 200000;
    return s;
  }();
  double jacobian_relative_tolerance = 1e-6;
  int max_iterations = 50;
  /// Threads evaluating the segments (Ceres' residual blocks; 0: every core). The
  /// result does not depend on it beyond rounding: Ceres sums the blocks in the order
  /// its threads finish them (docs/decisions.md, "Last digits of a fit").
  int threads = 1;
  double function_tolerance = 1e-10, gradient_tolerance = 1e-10, parameter_tolerance = 1e-10;
  bool progress = false;
  /// A first stage with the aero held at its guess (states, biases only).
  bool states_first = false;
  /// Levenberg-Marquardt by default. Dogleg (settings.trust_region) crosses in 13
  /// steps the plateau where Levenberg-Marquardt spends 18 of its 41 on
  /// cases/capsule_descent, but does not converge in 100 on 8 s of the same flight,
  /// which Levenberg-Marquardt reconstructs in 16 (docs/decisions.md, "Dogleg for a
  /// long flight").
  TrustRegion trust_region = TrustRegion::kLevenbergMarquardt;
  /// Holds and Gaussian priors on named parameters (PriorTargets names them; each
  /// name at most once; docs/reconstruct.md, "Priors and holds").
  std::vector<ParameterPrior> priors;
  /// A converged result the verdict finds suspect is reconstructed once more from a
  /// perturbed start (the free terms' starting values 20 % up and down in turn) and
  /// the better kept (docs/reconstruct.md, "Verdict per channel"); false: never.
  bool restart_when_suspect = true;
};

/// The second start of a suspect reconstruction: both ends' costs, and which is kept
/// (the lower data chi-square of the converged ones).
struct ReconstructRestart {
  bool tried = false;
  double first_chi_square = 0, second_chi_square = 0;
  bool first_converged = false, second_converged = false;
  bool first_suspect = false, second_suspect = false;
  bool kept_second = false;
};

/// Per flight: sensor biases, density scale, segment states.
struct FlightEstimate {
  std::string id;
  std::array<double, 3> gyro_bias_rad_s{}, gyro_bias_sigma{};
  std::array<double, 3> accel_bias_m_s2{}, accel_bias_sigma{};
  /// The IMU's scale factors s (reading = (1 + s) true + bias; 0 and sigma 0 when
  /// not estimated) and time offsets (the held value and sigma 0 when held).
  std::array<double, 3> gyro_scale{}, gyro_scale_sigma{};
  std::array<double, 3> accel_scale{}, accel_scale_sigma{};
  double gyro_time_offset_s = 0.0, gyro_time_offset_sigma_s = 0.0;
  double accel_time_offset_s = 0.0, accel_time_offset_sigma_s = 0.0;
  double density_scale = 1.0, density_scale_sigma = 0.0;
  /// The estimated wind profile (empty without ReconstructOptions::wind_altitude_m):
  /// per component (north, east, down) the node values and their 1-sigma (NaN for a
  /// component held, or a node undetermined or without covariance).
  std::vector<double> wind_altitude_m;
  std::array<std::vector<double>, 3> wind_m_s, wind_sigma_m_s;
  /// Per free component and node: 1-sigma > 50 % of |value| (as ParameterEstimate);
  /// per node: outside the flown altitude range, whose free components' values and
  /// sigmas are then NaN (never written as numbers: docs/reconstruct.md, "Verdict
  /// per channel").
  std::array<std::vector<bool>, 3> wind_poorly_determined;
  std::vector<bool> wind_outside_flown_range;
  /// Why the profile's node spacing looks too coarse for the data (coloured
  /// residuals with the wind free); empty when it does not.
  std::string wind_spacing_note;
  /// The 1-sigma corrected for coloured residuals (ReconstructResult::coloured_sigmas;
  /// NaN where there is none): biases, density scale, wind nodes per component.
  std::array<double, 3> gyro_bias_sigma_coloured{}, accel_bias_sigma_coloured{};
  double density_scale_sigma_coloured = 0.0;
  std::array<std::vector<double>, 3> wind_sigma_coloured_m_s;
  /// The static-source K at its Mach nodes (one value without nodes), and 1-sigma
  /// (NaN held, undetermined or without covariance); the GNSS latency likewise.
  std::vector<double> static_k, static_k_sigma;
  double gnss_latency_s = 0.0, gnss_latency_sigma_s = 0.0;
  std::vector<double> segment_start_s;
  std::vector<dynamics::QuaternionState<double>> segment_states;
};

struct FlightResidualRow {
  std::string flight;
  int line;
  int channel;
  double t_s, measured, simulated, residual, sigma;
};

/// One row of the best-estimate trajectory (at every sample time).
struct TrajectoryPoint {
  double t_s;
  dynamics::QuaternionState<double> x;
  double mach, altitude_m, dynamic_pressure_pa, alpha_total_rad;
  double airspeed_m_s;  // of the air-relative velocity (the ground speed without wind)
  /// 1-sigma of altitude, speed, Mach and alpha_T from the covariance.
  double altitude_sigma_m = 0, speed_sigma_m_s = 0, mach_sigma = 0, alpha_total_sigma_rad = 0;
};

struct ReconstructResult {
  bool converged = false;
  bool usable = false;  // converged and the covariance computed
  /// Why there is no covariance (no sigma, no correlation, empty trajectory sigma
  /// cells); empty when usable.
  std::string covariance_not_computed;
  std::string termination;
  int iterations = 0;
  double chi_square = 0;  // data residuals only (no continuity, no regularisation)
  int measurements = 0, parameters = 0, dof = 0;
  double reduced_chi_square = 0;  // NaN when there are no degrees of freedom
  bool sigmas_scaled = false;
  double wall_time_s = 0, jacobian_time_s = 0, residual_time_s = 0, linear_solver_time_s = 0,
         covariance_time_s = 0;
  int jacobian_evaluations = 0, residual_evaluations = 0;

  dynamics::AeroDatabase<double> database;
  std::vector<FreeCoefficient> free;    // as fitted
  std::vector<ParameterEstimate> aero;  // one per free term
  Eigen::MatrixXd aero_correlation;
  std::vector<std::string> undetermined;            // the data cannot see them at all
  std::vector<std::string> held_by_regularisation;  // the data alone cannot; the smoothing does
  std::vector<std::string> held_by_prior;  // the data alone cannot (or hardly); its prior does
  std::vector<std::string> held;           // fixed at their value (ReconstructOptions::priors)
  std::vector<PriorOutcome> priors;        // one per prior that is not a hold, in their order
  std::vector<FlightEstimate> flights;
  std::vector<std::array<ResidualStatistics, kFlightChannels>> statistics;  // per flight
  std::vector<FlightResidualRow> residuals;
  std::vector<std::vector<TrajectoryPoint>> trajectories;  // per flight

  /// The verdict (docs/reconstruct.md, "Verdict per channel"). `converged` stays what
  /// the solver said; `suspect` is a converged result with a warning: a misfit
  /// channel, or residuals coloured enough that the white-noise sigmas mean little.
  bool suspect = false;
  std::vector<std::string> warnings;
  std::vector<std::array<ChannelVerdict, kFlightChannels>> channel_verdicts;  // per flight
  std::vector<ColouredSigma> coloured_sigmas;  // every reported parameter, as the covariance
  std::vector<FlownRange> flown_ranges;        // per flight
  std::vector<OutsideFlownRange> outside_flown_range;
  /// The coloured-residual correction's own time (within covariance_time_s).
  double coloured_sigma_time_s = 0;
  ReconstructRestart restart;
};

/// The parameter's coloured-residual 1-sigma entry, null when there is none.
const ColouredSigma* FindColouredSigma(const ReconstructResult& r, const std::string& name);
/// The reason a parameter is at a node outside the flown range; empty when it is not.
std::string OutsideFlownRangeReason(const ReconstructResult& r, const std::string& name);

/// The initial state at a flight's first sample from its data alone: position and
/// velocity from a quadratic fit of the first position samples (or the velocity
/// channels), attitude from the Euler channels or, without them, the body x axis
/// along the velocity with zero roll, rates from the gyros.
dynamics::QuaternionState<double> InitialFlightGuess(const FlightMeasurements& flight);

/// The states at the segment starts `t_s` (t_s[0] the first sample) from the data,
/// beginning from `x0`: see ReconstructOptions::segment_states_from_data.
std::vector<dynamics::QuaternionState<double>> SegmentGuessesFromData(
    const FlightMeasurements& flight, const dynamics::QuaternionState<double>& x0,
    const std::vector<double>& t_s);

/// The parameters a prior or hold may name in a reconstruction of `flights` with
/// `free` and `o` (its priors aside), in the covariance's order.
std::vector<PriorTarget> PriorTargets(const std::vector<FlightMeasurements>& flights,
                                      const std::vector<FreeCoefficient>& free,
                                      const ReconstructOptions& o);

ReconstructResult Reconstruct(const std::vector<FlightMeasurements>& flights,
                              const dynamics::AeroDatabase<double>& start,
                              const std::vector<FreeCoefficient>& free,
                              const ReconstructOptions& options);

}  // namespace aerofit::estimation

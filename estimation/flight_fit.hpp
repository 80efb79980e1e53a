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
#include <string>
#include <vector>

#include "dynamics/aero_database.hpp"
#include "dynamics/runge_kutta.hpp"
#include "dynamics/state.hpp"
#include "estimation/flight_measurements.hpp"
#include "estimation/free_coefficients.hpp"
#include "estimation/range_fit.hpp"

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
  /// The static port of the p_pa channel (estimation/static_source.hpp,
  /// docs/reconstruct.md "Static pressure"): K's Mach nodes (none: one constant K),
  /// the starting (or held) K at each, free or held (free: a block per flight), and
  /// the lag tau (s, held).
  std::vector<double> static_k_mach_nodes;
  std::vector<double> static_k_initial = {0.0};
  bool static_k_free = false;
  double static_lag_s = 0.0;
  /// The GNSS latency (s) of the gnss_*_m channels (estimation/gnss_fix.hpp): its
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
};

/// Per flight: sensor biases, density scale, segment states.
struct FlightEstimate {
  std::string id;
  std::array<double, 3> gyro_bias_rad_s{}, gyro_bias_sigma{};
  std::array<double, 3> accel_bias_m_s2{}, accel_bias_sigma{};
  double density_scale = 1.0, density_scale_sigma = 0.0;
  /// The estimated wind profile (empty without ReconstructOptions::wind_altitude_m):
  /// per component (north, east, down) the node values and their 1-sigma (NaN for a
  /// component held, or a node undetermined or without covariance).
  std::vector<double> wind_altitude_m;
  std::array<std::vector<double>, 3> wind_m_s, wind_sigma_m_s;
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
  std::vector<FlightEstimate> flights;
  std::vector<std::array<ResidualStatistics, kFlightChannels>> statistics;  // per flight
  std::vector<FlightResidualRow> residuals;
  std::vector<std::vector<TrajectoryPoint>> trajectories;  // per flight
};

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

ReconstructResult Reconstruct(const std::vector<FlightMeasurements>& flights,
                              const dynamics::AeroDatabase<double>& start,
                              const std::vector<FreeCoefficient>& free,
                              const ReconstructOptions& options);

}  // namespace aerofit::estimation

// The stages of the flight reconstruction (estimation/flight/flight_fit.cpp reads as their
// sequence): the flights' start, the solve, the evaluation at the fitted
// parameters, the covariance and estimates, and the best-estimate trajectory with
// its 1-sigma band. Internal to the estimation library.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <array>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "aerofit/estimation/flight/flight_fit.hpp"
#include "estimation/flight/coloured_residuals.hpp"
#include "estimation/flight/segment_cost.hpp"

namespace aerofit::estimation {

inline constexpr int kFlightStateSize = dynamics::kQuaternionStateSize;

/// Parameter blocks of one flight.
struct FlightBlocks {
  std::vector<double> segment_start_s;
  std::vector<std::array<double, kFlightStateSize>> states;
  std::array<double, 3> gyro{}, accel{};
  /// The IMU's scale factors and time offsets (ReconstructOptions::imu).
  std::array<double, 3> gyro_scale{}, accel_scale{};
  double gyro_time_offset_s = 0.0, accel_time_offset_s = 0.0;
  double density = 1.0;
  /// The wind's node values per component (north, east, down): a parameter block
  /// each for the free ones (ReconstructOptions::wind_free).
  std::array<std::vector<double>, 3> wind;
  /// The static-source K (a block when free) and the GNSS latency (when free).
  std::vector<double> static_k;
  double gnss_latency = 0.0;
};

/// A wind node's parameter name: "ID wind north_m_s@12000m".
inline std::string WindNodeName(const std::string& flight, int component, double altitude_m) {
  static const char* const kNames[3] = {"north_m_s", "east_m_s", "down_m_s"};
  char h[32];
  std::snprintf(h, sizeof h, "%.10g", altitude_m);
  return flight + " wind " + kNames[component] + "@" + h + "m";
}

/// How many wind components are free, and the wind's parameter count per flight.
inline int FreeWindComponents(const ReconstructOptions& o) {
  if (o.wind_altitude_m.empty()) return 0;
  return static_cast<int>(o.wind_free[0]) + o.wind_free[1] + o.wind_free[2];
}
inline int WindParameters(const ReconstructOptions& o) {
  return FreeWindComponents(o) * static_cast<int>(o.wind_altitude_m.size());
}

/// The static-source model of the options, and K's free parameters per flight.
inline StaticSourceModel StaticSourceOf(const ReconstructOptions& o) {
  return {o.static_k_mach_nodes, o.static_lag_s};
}
inline int StaticKParameters(const ReconstructOptions& o) {
  return o.static_k_free ? StaticSourceOf(o).KCount() : 0;
}

/// What the reconstruction starts from: the flights flying the starting database,
/// the channels fitted per flight (those present in it), each flight's blocks at
/// their starting values, and the free terms' blocks.
struct FlightStart {
  std::vector<FlightMeasurements> flights;
  std::vector<std::array<bool, kFlightChannels>> fitted;
  std::vector<FlightBlocks> blocks;
  std::vector<std::vector<double>> aero;
  /// The held components of each block (ReconstructOptions::priors), already at their
  /// held values: a whole block held is constant, a part of one on a SubsetManifold.
  std::map<const double*, std::vector<int>> held;
};

/// Segment starts (evenly spaced) and their initial states (docs/reconstruct.md).
FlightStart StartFlights(const std::vector<FlightMeasurements>& flights,
                         const dynamics::AeroDatabase<double>& start,
                         const std::vector<FreeCoefficient>& free, const ReconstructOptions& o);

/// The Ceres problem and its data residual blocks (the segment costs, not the
/// smoothing).
struct FlightProblem {
  std::unique_ptr<ceres::Problem> problem;
  std::vector<ceres::ResidualBlockId> data_blocks;
  std::vector<const SegmentCost*> segments;
  /// Each prior's residual block (ReconstructOptions::priors[prior], not a hold) and
  /// the parameter block it is on.
  struct PriorBlock {
    int prior;
    ceres::ResidualBlockId id;
    double* block;
  };
  std::vector<PriorBlock> prior_blocks;
  int held_count = 0;  // components held
};

/// One stage, everything free at once; optionally first the states and biases with
/// the aero at its guess (ReconstructOptions::states_first). Moves the blocks of `s`
/// to the end point, adds every solve to `res`'s totals; returns the last stage's
/// problem and sets `summary` to its solve.
FlightProblem SolveFlights(const std::vector<FreeCoefficient>& free,
                           const dynamics::AeroDatabase<double>& start, const ReconstructOptions& o,
                           FlightStart* s, ceres::Solver::Summary* summary, ReconstructResult* res);

/// The data residuals at the end point, each flight's channel statistics, the
/// chi-square, and the parameters and degrees of freedom of the equivalent
/// single-shooting problem.
void EvaluateFlightsAtFit(const FlightStart& s, const std::vector<FreeCoefficient>& free,
                          const ReconstructOptions& o, FlightProblem& p, ReconstructResult* res);

/// The covariance of every parameter, in the tangent space, and where each flight's
/// blocks are in it: the free terms first, then per flight its biases, density
/// scale, free wind components (the nodes of each) and segment states.
struct FlightCovariance {
  bool ok = false;  // the reconstruction converged and the Jacobian was analysed
  Eigen::MatrixXd matrix;
  int aero_terms = 0;
  std::vector<int> density_column;                    // per flight; -1 without
  std::vector<std::array<int, 3>> wind_first_column;  // per flight and component; -1 held
  std::vector<std::vector<int>> state_first_column;   // per flight and segment
};

/// The covariance and identifiability analysis (the data alone and with the
/// smoothing), and from them the aero and per-flight estimates.
FlightCovariance FlightEstimates(FlightStart& s, const std::vector<FreeCoefficient>& free,
                                 const ReconstructOptions& o, FlightProblem& p,
                                 ReconstructResult* res);

/// Every fitted channel's residual series of every flight (its Jacobian rows, in time
/// order, the data blocks' rows leading as AnalyseJacobianWithAndWithoutSmoothing
/// keeps them), and its colour; sets `res`'s channel_verdicts' lag-1 autocorrelation
/// and colour ratio (estimation/flight/flight_verdict.cpp).
struct ResidualSeriesSet {
  std::vector<ResidualSeries> series;
  std::vector<int> flight, channel;  // per series
};
ResidualSeriesSet ResidualSeriesOf(const FlightStart& s, const FlightProblem& p,
                                   ReconstructResult* res);

/// The coloured-residual 1-sigma of the covariance's `columns` (named `names`, with
/// the white-noise 1-sigma `white_sigma`, NaN where none): `covariance` is the
/// white-noise one, `scale` times the unscaled pseudo-inverse. Appends to
/// res->coloured_sigmas.
void CorrectForColouredResiduals(const FlightStart& s, const ceres::CRSMatrix& jacobian,
                                 const Eigen::MatrixXd& covariance, double scale,
                                 const std::vector<int>& columns,
                                 const std::vector<std::string>& names,
                                 const std::vector<double>& white_sigma,
                                 const ResidualSeriesSet& series, int threads,
                                 ReconstructResult* res);

/// After the trajectories: the flown ranges, the nodes outside them (wind nodes there
/// lose their numbers), the channels' verdicts, the warnings and `suspect`.
void FlightVerdict(const FlightStart& s, const std::vector<FreeCoefficient>& free,
                   const ReconstructOptions& o, ReconstructResult* res);

/// The best-estimate trajectory at every sample time, segment by segment, with the
/// 1-sigma of altitude, speed, Mach and alpha_T from the covariance.
void BestEstimateTrajectories(const FlightStart& s, const std::vector<FreeCoefficient>& free,
                              const ReconstructOptions& o, const FlightCovariance& covariance,
                              ReconstructResult* res);

}  // namespace aerofit::estimation

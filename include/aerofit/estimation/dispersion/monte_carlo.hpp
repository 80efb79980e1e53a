// The Monte Carlo engine (docs/disperse.md): draws the fitted aero terms from their
// covariance (correlations included) and the stated dispersions of a case (initial
// state, density, mass properties, centre of mass, wind), and flies every sample of
// every trajectory to its times. The `disperse` job (aerofit/jobs/disperse_job.hpp)
// reads its inputs from a fit's or a reconstruction's folder, runs it and writes the
// envelopes and the scatter; a user's program may run it on inputs of its own.
//
// Sample i draws from its own generator, seeded by (seed, i) only
// (estimation::SampleGenerator), in a fixed order: the aero terms, then per shot of
// the case 21 standard normals (position 3, velocity 3, rates 3, attitude 3,
// density, mass, inertia, centre of mass 3, wind 3), each drawn whether or not its
// sigma is zero. So a sample's numbers depend on (seed, i) alone: the same seed gives
// the same result on any number of threads or processes, and changing one sigma
// leaves every other draw where it was.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "aerofit/data/dispersions.hpp"
#include "aerofit/data/fitted_states.hpp"
#include "aerofit/dynamics/simulation_settings.hpp"
#include "aerofit/dynamics/vehicle_model.hpp"
#include "aerofit/estimation/toolkit/free_coefficients.hpp"

namespace aerofit::estimation {

/// One fitted aero term: which coefficient of the database it is, its fitted value
/// and 1-sigma (as the run's summary gives them: scaled as the run said).
struct DispersedTerm {
  std::string name;  // "C_m0_T[1]"
  CurveId curve;
  int term = 0;  // the index FreeCoefficient::terms uses (Mach slopes from kMachSlopeTerm)
  double value = 0.0;
  double sigma = 0.0;
};

/// One trajectory the study flies: a range shot, or a flight.
struct DispersedFlight {
  std::string id;
  /// Its model: the case's vehicle and environment, with a reconstruction's density
  /// scale and wind profile (the database is each sample's own).
  dynamics::VehicleModel<double> model;
  data::FittedShotState start;  // t0 and the 13-state there
  std::vector<double> times_s;  // where it is followed, increasing, the last its end
};

/// What a study draws from and flies.
struct MonteCarloInputs {
  data::Dispersions dispersions;
  bool tie_yaw_to_pitch = false;
  dynamics::SimulationSettings settings;    // as the run integrated (replay's for a fit)
  std::vector<DispersedFlight> flights;     // in the order of the case
  dynamics::AeroDatabase<double> database;  // the fitted one: every sample's mean
  std::vector<DispersedTerm> terms;         // in the order of the summary's parameters
  Eigen::MatrixXd covariance;               // of `terms`: sigma_i sigma_j rho_ij
};

struct MonteCarloOptions {
  int samples = 1000;
  std::uint64_t seed = 1;
  int threads = 0;  // 0: every core
  /// The samples [first_sample, first_sample + count) of the study; count -1: to
  /// `samples`. What one MPI rank (or a user splitting a study) runs.
  int first_sample = 0;
  int count = -1;
  /// The range these options run, clamped to the study: [First(), First() + Count()).
  int First() const { return std::clamp(first_sample, 0, samples); }
  int Count() const { return count < 0 ? samples - First() : std::min(count, samples - First()); }
};

/// The quantities each sample is followed in, in column order.
enum DispersedQuantity {
  kDispersedX,
  kDispersedY,
  kDispersedZ,
  kDispersedAltitude,
  kDispersedAirspeed,
  kDispersedMach,
  kDispersedAlphaTotal,
  kDispersedQuantities
};

/// x_m, y_m, z_m, altitude_m, airspeed_m_s, mach, alpha_t_deg.
const char* DispersedQuantityName(int q);

/// Normal draws per shot and sample after the aero terms'.
inline constexpr int kShotDraws = 21;

/// One shot of every sample, at the shot's station times.
struct DispersedShot {
  std::string shot;
  std::vector<double> times_s;
  /// At the station times, in the units of DispersedQuantityName: the fitted flight
  /// (nominal[g * Q + q]) and sample s (values[(s * G + g) * Q + q]; NaN for a
  /// sample that failed).
  std::vector<double> nominal;
  std::vector<double> values;
  /// Per sample, the largest alpha_T of the flight (sampled 10 times per station
  /// interval: the pitch cycle can be shorter than two stations).
  std::vector<double> alpha_t_max_deg;
  double nominal_alpha_t_max_deg = 0.0;

  int Times() const { return static_cast<int>(times_s.size()); }
  double Value(int sample, int g, int q) const {
    return values[(static_cast<std::size_t>(sample) * times_s.size() + g) * kDispersedQuantities +
                  q];
  }
};

/// What one sample drew, beside the aero terms: the deviations of a shot.
struct ShotDeviation {
  std::array<double, 12> state{};  // the chart's (estimation::StateChart) tangent step
  double density_scale = 1.0, mass_scale = 1.0, inertia_scale = 1.0;
  std::array<double, 3> centre_of_mass_m{}, wind_ned_m_s{};
};

/// The samples drawn and flown.
struct MonteCarloStudy {
  int first_sample = 0;        // the study's index of sample 0 here
  Eigen::MatrixXd aero_draws;  // per sample (row) the drawn terms (columns as inputs' terms)
  std::vector<std::vector<ShotDeviation>> deviations;  // [sample][shot]
  std::vector<DispersedShot> shots;
  std::vector<std::string> failures;  // "sample I shot ID: why", in sample order
  double wall_time_s = 0.0;

  int Samples() const { return static_cast<int>(aero_draws.rows()); }
  int FailedSamples() const;
};

/// Why a study could not run. kCovariance: the covariance is not positive
/// semi-definite (what(): "correlation: ..."); kNominalFlight: the fitted (nominal)
/// flight of a trajectory failed (what(): "ID: the fitted flight: ...").
class MonteCarloError : public std::runtime_error {
 public:
  enum class Kind { kCovariance, kNominalFlight };
  MonteCarloError(Kind kind, const std::string& message)
      : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

/// Draws and flies the samples options.First() .. First() + Count() - 1 (each on
/// the threads of options.threads; the result does not depend on them). A sample
/// that fails is kept as NaN and named in `failures`. Throws MonteCarloError;
/// JobCancelled (estimation/toolkit/job_control.hpp) when the job is cancelled.
MonteCarloStudy FlyMonteCarlo(const MonteCarloInputs& in, const MonteCarloOptions& options);

/// The samples of `study` as numbers, for gathering a study run in parts (MPI
/// ranks): per sample its aero draws, then per shot its 21 deviations, its values at
/// the station times and its largest alpha_T.
std::vector<double> PackedSamples(const MonteCarloStudy& study);

/// Appends to `study` the `count` samples that PackedSamples packed from the run of
/// the next index range of the same study, with that run's `failures`. Afterwards
/// `study` is what one run of the whole range would have given, digit for digit.
/// Throws std::invalid_argument when `packed` does not hold `count` samples of
/// `study`'s trajectories.
void AppendPackedSamples(const std::vector<double>& packed, int count,
                         const std::vector<std::string>& failures, MonteCarloStudy* study);

}  // namespace aerofit::estimation

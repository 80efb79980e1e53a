// A flight case (docs/flight-case.md): one YAML describing a flight-trajectory
// reconstruction — the vehicle, its environment, the starting aero database, which
// coefficients are free, the smoothness regularisation, the sensor biases, the
// density scale and the wind profile to estimate, the multiple-shooting segments,
// the fitted channels with their default sigmas, an optional initial guess, the
// solver settings, and the flights with their flight-data files
// (docs/flight-data.md). ReadFlightCase validates everything and converts to SI
// units and radians, so that estimation/ builds its problem from this struct alone
// (`aerofit reconstruct`).
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/dispersions.hpp"
#include "aerofit/data/fit_case.hpp"
#include "aerofit/data/flight_data.hpp"
#include "aerofit/data/geodetic.hpp"
#include "aerofit/data/imu_mounting.hpp"
#include "aerofit/data/motor.hpp"
#include "aerofit/data/sensor_log.hpp"
#include "aerofit/dynamics/state.hpp"
#include "aerofit/dynamics/vehicle_model.hpp"

namespace aerofit::data {

/// One flight of the case: its data with every fitted channel's sigma resolved.
struct FlightCaseFlight {
  std::string id;         // a plain name, unique in the case
  int line = 0;           // line of the flight's entry in the case
  std::string data_path;  // resolved against the case file's directory (a log: its files, ", ")
  /// A log read through `sensors:` (aerofit/data/sensor_log.hpp): per file, its rows and steps.
  std::vector<SensorLogStats> log_files;
  /// The flight's `window_s` (rows outside it are not read); +-inf when none.
  double window_from_s = -INFINITY, window_to_s = INFINITY;
  /// The flight data as read (all its channels, fitted or not), except that every
  /// present value of a fitted channel has its sigma (SI, > 0): the row's own, or
  /// the case's default. Channels not fitted keep what the file gave (their sigma
  /// may be 0); use FlightCase::fitted to choose.
  FlightData data;
  /// The initial guess at the flight's first sample: the flight's own
  /// `initial_state`, else the case's, else none (the estimator guesses from the
  /// data).
  std::optional<dynamics::QuaternionState<double>> initial_state;
  /// The fitted window begins at this time (s; the flight's own `fit_from_s`, else
  /// the case's `start.fit_from_s`): earlier rows are not fitted, but a strapdown
  /// start reads them. Absent: every row is fitted.
  std::optional<double> fit_from_s;
  /// The file's GNSS fixes (lat_deg, lon_deg rows): how many, and how many were
  /// dropped as stale (the same latitude and longitude as the fix before) or sparse
  /// (fewer satellites than gnss.min_satellites); `used` = fixes - stale - sparse
  /// became gnss_* values (docs/flight-case.md, "gnss").
  struct GnssCounts {
    long fixes = 0, used = 0, stale = 0, sparse = 0;
  } gnss_counts;
  /// The flight's `exclude:` spans (docs/flight-case.md, "exclude"): a fitted
  /// channel's values in [from_s, to_s] not fitted, for the stated reason. In the
  /// kinematic mode an accelerometer's span drops its force rows (the IMU still
  /// drives the path); elsewhere the values are left out.
  struct Exclusion {
    int channel = 0;
    double from_s = 0, to_s = 0;
    std::string why;
    int line = 0;
    long rows = 0;  // the values it takes out
    bool Covers(int ch, double t_s) const { return ch == channel && t_s >= from_s && t_s <= to_s; }
  };
  std::vector<Exclusion> exclusions;
};

/// The strapdown start from the launch rail (docs/flight-case.md, "start"): the
/// rail, SI, and when the vehicle rests on it (aerofit/estimation/flight/strapdown.hpp).
struct StrapdownStart {
  bool given = false;
  int line = 0;  // of the strapdown block
  double rail_elevation_rad = 0.0, rail_heading_rad = 0.0, rail_length_m = 0.0;
  std::optional<double> rest_until_s;  // absent: lift-off detected
  double liftoff_threshold_m_s2 = 2.0;
  bool position_aiding = true;
};

/// The static port of the p_pa channel (docs/flight-case.md, "static_source";
/// aerofit/estimation/flight/static_source.hpp): K's Mach nodes (empty: one constant K), its
/// initial (or held) value at each, free or held, and the lag (s, held).
struct StaticSourceSpec {
  bool given = false;
  int line = 0;
  std::vector<double> mach_nodes;
  std::vector<double> k_initial = {0.0};
  bool k_free = false;
  double lag_s = 0.0;
};

/// GNSS fixes (docs/flight-case.md, "site" and "gnss"): the site whose NED frame is
/// the planet frame (its latitude, longitude and the ellipsoidal height of the
/// frame's origin), the fewest satellites a fix may have, and the latency.
struct GnssSpec {
  bool site_given = false;
  int site_line = 0;
  Geodetic site;
  long min_satellites = 0;
  double latency_initial_s = 0.0;
  bool latency_free = false;
};

/// The wind profile a reconstruction estimates (docs/flight-case.md, "wind_estimate"):
/// node altitudes and which components are free. Absent: the case's wind is held.
struct WindEstimate {
  bool given = false;
  int line = 0;                    // of the block
  std::vector<double> altitude_m;  // nodes, strictly increasing, at least 2
  std::array<bool, 3> free{};      // north, east, down
  double smoothness_m_s = 0.0;     // 1-sigma of a node's second difference; 0: no smoothing
};

/// One item of `priors:` (docs/flight-case.md, "priors"): a named scalar of the
/// reconstruction held at a value, or given a Gaussian prior, converted to SI.
struct ParameterPriorSpec {
  int line = 0;            // of the item
  std::string name;        // as the reconstruction names it, SI ("descent gyro bias q_rad_s")
  std::string given_name;  // as written ("descent gyro bias q_deg_s")
  double to_si = 1.0;      // given unit -> SI (pi/180 for a _deg or _deg_s name)
  bool held = false;
  double value = 0.0;  // SI: the held value, or the prior's mean
  double sigma = 0.0;  // SI: the prior's 1-sigma (> 0, finite); 0 when held
};

/// How `reconstruct` models the flight (docs/kinematic.md): the 6-DOF output-error
/// fit with an aero database's moments, or the kinematic mode with the IMU as its
/// input (aerofit/estimation/flight/kinematic_fit.hpp).
enum class FlightMode { kSixDof, kKinematic };

/// The optional `kinematic:` block (docs/kinematic.md).
struct KinematicSpec {
  int line = 0;
  /// Equation-error rows on the body's side and normal axes too (default: when a
  /// side- or normal-force curve is free).
  bool normal_force = false;
  /// Fly on from the window's end as a point mass to apogee.
  bool predict_apogee = false;
};

struct FlightCase {
  std::string path;  // as given to ReadFlightCase
  std::string name;  // a file-name-safe identifier: [A-Za-z0-9_.-]+
  std::string description;
  /// The vehicle, environment and starting aero database, with every free term at
  /// its initial value (and C_n_r_minus_beta_dot replaced by the tied
  /// C_m_q_plus_alpha_dot when tie_yaw_to_pitch). The density of model.atmosphere is
  /// the model's: the reconstruction multiplies it by the density scale.
  dynamics::VehicleModel<double> model;
  AeroDatabaseMetadata aero_metadata;
  std::string aero_database_path;  // resolved against the case file's directory
  /// The free coefficients, as in a fit case; a table's terms are its node indices.
  std::vector<FreeCoefficientSpec> free;
  /// C_n(r-beta_dot) is the curve C_m(q+alpha_dot), with beta for alpha (an
  /// axisymmetric body); C_n_r_minus_beta_dot is then never itself free.
  bool tie_yaw_to_pitch = false;
  /// Weight of the smoothness penalty: second differences of neighbouring free
  /// table nodes (>= 0; 0 = none).
  double regularisation_weight = 0.0;
  /// Constant sensor biases to estimate: gyros (p, q, r) and accelerometer (ax, ay,
  /// az), body axes. false: the sensors are taken as unbiased.
  bool gyro_bias = false;
  bool accel_bias = false;
  /// The optional `imu:` block: the IMU's mounting (sensor to body axes), lever arm,
  /// and which scale factors and time offsets are estimated (aerofit/data/imu_mounting.hpp).
  /// The gyro and accelerometer channels and their biases are in sensor axes.
  ImuSpec imu;
  /// The density scale k (rho = k rho_model): estimated when free, else held at
  /// density_scale_initial (> 0; 1 = the model atmosphere).
  bool density_scale_free = false;
  double density_scale_initial = 1.0;
  /// Multiple shooting: each flight split into this many segments in time, each with
  /// its own initial state (1 = single shooting).
  int segment_count = 1;
  /// The optional `wind_estimate:` block: the wind profile's nodes and free
  /// components, estimated for every flight (given = false: the wind is held).
  WindEstimate wind_estimate;
  /// `static_source:`, `site:` and `gnss:` (data/flight_case_sensors.cpp).
  StaticSourceSpec static_source;
  GnssSpec gnss;
  /// The channels fitted (those `sigmas:` names) and each one's default 1-sigma, SI
  /// (0 for a channel not fitted). Indexed by FlightChannel.
  std::array<bool, kFlightChannels> fitted{};
  std::array<double, kFlightChannels> default_sigma{};
  /// The case's `initial_state` (at each flight's first sample), if given.
  std::optional<dynamics::QuaternionState<double>> initial_state;
  /// The optional `start:` block: a strapdown start (given = false: the guesses
  /// from the data) and the case's `fit_from_s`.
  StrapdownStart strapdown;
  std::optional<double> fit_from_s;
  FitSettings settings;
  std::vector<FlightCaseFlight> flights;  // in the order of the case
  /// The optional `priors:` list, in its order: the names are checked against the
  /// reconstruction's parameters by jobs::MakeReconstructInputs.
  std::vector<ParameterPriorSpec> priors;
  /// `mode:` (six_dof by default) and its line (0: absent); `kinematic:`.
  FlightMode mode = FlightMode::kSixDof;
  int mode_line = 0;
  KinematicSpec kinematic;
  /// The optional `motor:` block (aerofit/data/motor.hpp; the kinematic mode reads it).
  MotorSpec motor;
  /// The optional `dispersions:` block (docs/fit-case.md, "dispersions"), for
  /// `aerofit disperse`; the reconstruction ignores it.
  Dispersions dispersions;
};

/// The free parameters of the reconstruction, for the "more samples than
/// parameters" check: free terms, 3 per estimated bias, 3 per estimated IMU scale
/// factor and 1 per estimated IMU time offset (per flight), 1 for a free density scale,
/// the free wind components' nodes per flight, 12 (position, velocity, attitude on
/// the manifold, rates) per segment per flight, less one per `held` prior.
long FlightCaseParameterCount(const FlightCase& c);

/// Throws InputError at `mode:` when the case is a kinematic one (docs/kinematic.md):
/// `what` ("the flight validation") reads 6-DOF flight cases only.
void RequireSixDofMode(const FlightCase& c, const std::string& what);

/// Reads, converts and validates a flight case, its aero database and its flight-data
/// files. Throws InputError naming file, line and key (or CSV column) on any bad
/// input.
FlightCase ReadFlightCase(const std::string& path);

}  // namespace aerofit::data

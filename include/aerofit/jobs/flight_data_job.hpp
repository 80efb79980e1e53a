// Flight data from a simulation (`aerofit simulate CASE.yaml --flight-data OUT.csv`):
// the simulated flight as the measurements of a flight-test instrumentation (docs/flight-data.md):
// an IMU (gyros: body rates; accelerometer: body-axis specific force at the CM) at
// one rate, position and radar altitude at others, with constant biases and
// Gaussian white noise. How cases/capsule_descent/descent.csv is made
// (docs/capsule-descent-case.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aerofit/data/case_file.hpp"
#include "aerofit/data/flight_data.hpp"
#include "aerofit/dynamics/simulate.hpp"
#include "aerofit/estimation/flight/imu_model.hpp"

namespace aerofit::jobs {

struct FlightDataOptions {
  std::string path;               // the file written (empty: DIR/flight_data.csv of WriteSimulate)
  double imu_rate_hz = 100.0;     // gyros and accelerometer (0: none)
  double position_rate_hz = 1.0;  // x_m, y_m, z_m (0: none)
  double altitude_rate_hz = 0.0;  // h_m (0: none)
  std::vector<double> gyro_bias_deg_s = {0.0, 0.0, 0.0};  // added to p, q, r
  std::vector<double> accel_bias_m_s2 = {0.0, 0.0, 0.0};  // added to ax, ay, az
  double gyro_noise_deg_s = 0.0;                          // 1-sigma white noise on p, q, r
  double accel_noise_m_s2 = 0.0;                          // on ax, ay, az
  double position_noise_m = 0.0;                          // on x, y, z
  double altitude_noise_m = 0.0;                          // on h
  /// The IMU as mounted (docs/flight-data.md, "The IMU as mounted"): the signed
  /// sensor axis that is the body's x, y, z ("-Y", "X", "Z"), or a unit quaternion
  /// w, x, y, z (sensor to body), not both (neither: body axes); the sensor's
  /// position from the body datum O, m (empty: at the centre of mass); the scale
  /// factors s (reading = (1 + s) true + bias) and the time offsets (the reading at
  /// log time t is the quantity at t + dt).
  std::vector<std::string> imu_axes;
  std::vector<double> imu_quaternion;
  std::vector<double> imu_position_m;
  std::vector<double> gyro_scale = {0.0, 0.0, 0.0};
  std::vector<double> accel_scale = {0.0, 0.0, 0.0};
  double gyro_time_offset_s = 0.0, accel_time_offset_s = 0.0;
  /// The static port (p_pa): rate (0: none), white noise, and its static-source
  /// position error K (the reading is p + K q_c; aerofit/estimation/flight/static_source.hpp).
  double pressure_rate_hz = 0.0;
  double pressure_noise_pa = 0.0;
  double static_source_k = 0.0;
  /// GNSS fixes (lat_deg, lon_deg, gnss_h_m): rate (0: none), white noise on each
  /// of north, east and down (m), and the site whose NED frame is the planet frame
  /// (latitude deg, longitude deg, ellipsoidal height of the origin m; required with
  /// a GNSS rate; the flight case's `site:` must be the same to read them back).
  double gnss_rate_hz = 0.0;
  double gnss_noise_m = 0.0;
  std::vector<double> gnss_site = {};
};

/// The mounted IMU of the options (`r_cm_m`: the vehicle's centre of mass from O):
/// an empty string, or the message of a bad mounting.
std::string ImuOfFlightDataOptions(const FlightDataOptions& options, const Eigen::Vector3d& r_cm_m,
                                   estimation::ImuModel* imu);

/// An empty string if the options are usable (the path is not looked at), else the
/// message for the one-line error ("--imu-rate-hz: must be finite and not negative").
std::string CheckFlightDataOptions(const FlightDataOptions& options);

/// The case's output plan with its sample times replaced by the flight-data sample
/// times: t0 + k / rate for every k >= 0 up to t_end_s, for each rate that is not 0,
/// merged (equal times once). Stations and stop rules stay, so the flight ends as
/// the case's does. Sets `masks` to one bit set per time: 1 IMU, 2 position, 4
/// altitude, 8 static pressure, 16 GNSS. Fails (returns an error message) above
/// kMaxFlightDataRows times. With IMU time offsets, the times t + dt of the IMU's rows
/// are plan times too (bits 32, gyro, and 64, accelerometer; no row of their own).
std::string FlightDataPlan(const data::CaseFile& c, const FlightDataOptions& options,
                           dynamics::OutputPlan* plan, std::vector<unsigned>* masks);

/// More rows than this is a mistake in a rate (and a file of gigabytes).
inline constexpr long kMaxFlightDataRows = 10'000'000;

/// The flight data of a simulation flown with FlightDataPlan: one row per sample of
/// kind `time`, with
///   - IMU rows: p, q, r = body rates + gyro bias + noise; ax, ay, az = aerodynamic
///     force in body axes (dynamics::EvaluateRhs, RhsWorkspace::force_aero_body_n)
///     / mass + accelerometer bias + noise: the specific force at the CM, gravity
///     excluded. A mounted IMU (ImuOfFlightDataOptions) reads instead (1 + s) times
///     estimation::PredictImuReadings (sensor axes, the lever arm) at the sample
///     time + its time offset, exactly (the simulated state there), + bias + noise;
///     an IMU row whose shifted time is outside the flight has no IMU values;
///   - position rows: x, y, z (planet frame, Z down) + noise; altitude rows: h = -z
///     + its own noise;
///   - pressure rows: p_pa = the atmosphere's p(h) + K q_c (static_source.hpp) +
///     noise;
///   - GNSS rows: the planet-frame position + noise (north, east, down), as
///     lat_deg, lon_deg, gnss_h_m at the site (data::NedToGeodetic).
/// Noise: std::normal_distribution<double> draws from std::mt19937_64 seeded with
/// `seed`, row by row in time order, in each row in the order p, q, r, ax, ay, az
/// (IMU rows), x, y, z (position rows), h (altitude rows), p (pressure rows), north,
/// east, down (GNSS rows), each draw times its
/// sigma (drawn also when the sigma is 0, so that one channel's noise does not
/// depend on another's sigma). No sigma columns are written. Throws
/// estimation::JobCancelled between rows when the job is cancelled.
data::FlightData FlightDataFromSimulation(const dynamics::VehicleModel<double>& model,
                                          const dynamics::SimulationResult& result,
                                          const std::vector<unsigned>& masks,
                                          const FlightDataOptions& options, std::uint64_t seed);

/// The comment at the head of the written file: where it comes from, the rates and
/// the noise levels (not the biases: they are what a reconstruction estimates).
std::string FlightDataComment(const data::CaseFile& c, const FlightDataOptions& options,
                              std::uint64_t seed);

}  // namespace aerofit::jobs

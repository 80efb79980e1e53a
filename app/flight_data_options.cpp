#include "app/flight_data_options.hpp"

namespace aerofit::app {

void AddFlightDataOptions(CLI::App* cmd, FlightDataOptions* o) {
  CLI::Option* path =
      cmd->add_option("--flight-data", o->path,
                      "Also write the flight as IMU, position, altitude, static pressure and GNSS "
                      "measurements "
                      "(docs/flight-data.md)")
          ->type_name("OUT.csv");
  auto number = [&](const char* name, double* value, const std::string& help) {
    cmd->add_option(name, *value, help)->type_name("X")->needs(path);
  };
  number("--imu-rate-hz", &o->imu_rate_hz,
         "Rate of the gyro and accelerometer rows, Hz (default 100; 0: none)");
  number("--position-rate-hz", &o->position_rate_hz,
         "Rate of the position (x_m, y_m, z_m) rows, Hz (default 1; 0: none)");
  number("--altitude-rate-hz", &o->altitude_rate_hz,
         "Rate of the altitude (h_m, a radar) rows, Hz (default 0: none)");
  cmd->add_option("--gyro-bias-deg-s", o->gyro_bias_deg_s,
                  "Constant gyro bias on p, q, r, deg/s (default 0,0,0)")
      ->delimiter(',')
      ->type_name("BX,BY,BZ")
      ->needs(path);
  cmd->add_option("--accel-bias-m-s2", o->accel_bias_m_s2,
                  "Constant accelerometer bias on ax, ay, az, m/s^2 (default 0,0,0)")
      ->delimiter(',')
      ->type_name("BX,BY,BZ")
      ->needs(path);
  // The IMU as mounted (docs/flight-data.md, "The IMU as mounted").
  cmd->add_option("--imu-axes", o->imu_axes,
                  "The signed sensor axis that is the body's x, y, z, e.g. -Y,X,Z (default "
                  "X,Y,Z: body axes)")
      ->delimiter(',')
      ->type_name("AX,AY,AZ")
      ->needs(path);
  cmd->add_option("--imu-quaternion", o->imu_quaternion,
                  "The unit quaternion (Hamilton, scalar first) from sensor to body axes, "
                  "instead of --imu-axes")
      ->delimiter(',')
      ->type_name("W,X,Y,Z")
      ->needs(path);
  cmd->add_option("--imu-position-m", o->imu_position_m,
                  "The IMU's position from the body datum O (as vehicle.centre_of_mass_m), m "
                  "(default: at the centre of mass)")
      ->delimiter(',')
      ->type_name("XI,ETA,ZETA")
      ->needs(path);
  cmd->add_option(
         "--gyro-scale", o->gyro_scale,
         "Gyro scale factors s, sensor axes: reading = (1 + s) rate + bias (default 0,0,0)")
      ->delimiter(',')
      ->type_name("SX,SY,SZ")
      ->needs(path);
  cmd->add_option("--accel-scale", o->accel_scale,
                  "Accelerometer scale factors s, sensor axes (default 0,0,0)")
      ->delimiter(',')
      ->type_name("SX,SY,SZ")
      ->needs(path);
  number("--gyro-time-offset-s", &o->gyro_time_offset_s,
         "The gyros read at log time t the rates at t + DT, s (default 0)");
  number("--accel-time-offset-s", &o->accel_time_offset_s,
         "The accelerometer reads at log time t the specific force at t + DT, s (default 0)");
  number("--gyro-noise-deg-s", &o->gyro_noise_deg_s,
         "1-sigma white noise on p, q, r, deg/s (default 0)");
  number("--accel-noise-m-s2", &o->accel_noise_m_s2,
         "1-sigma white noise on ax, ay, az, m/s^2 (default 0)");
  number("--position-noise-m", &o->position_noise_m,
         "1-sigma white noise on x, y, z, m (default 0)");
  number("--altitude-noise-m", &o->altitude_noise_m, "1-sigma white noise on h, m (default 0)");
  number("--pressure-rate-hz", &o->pressure_rate_hz,
         "Rate of the static pressure (p_pa) rows, Hz (default 0: none)");
  number("--pressure-noise-pa", &o->pressure_noise_pa, "1-sigma white noise on p, Pa (default 0)");
  number("--static-source-k", &o->static_source_k,
         "Static-source position error K: the port reads p + K q_c (default 0)");
  number("--gnss-rate-hz", &o->gnss_rate_hz,
         "Rate of the GNSS fixes (lat_deg, lon_deg, gnss_h_m), Hz (default 0: none)");
  number("--gnss-noise-m", &o->gnss_noise_m,
         "1-sigma white noise on each of north, east, down of a fix, m (default 0)");
  cmd->add_option("--gnss-site", o->gnss_site,
                  "The site whose north-east-down frame is the planet frame: latitude deg, "
                  "longitude deg, WGS-84 height of the origin m (required with --gnss-rate-hz)")
      ->delimiter(',')
      ->type_name("LAT,LON,H")
      ->needs(path);
}

}  // namespace aerofit::app

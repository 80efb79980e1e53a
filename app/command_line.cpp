// The command line: every subcommand's options, help and checks (CLI11), in one
// place. The commands' own files (app/*_command.cpp) run them and see no CLI11:
// it is a large header-only library, and each file that included it compiled its
// templates again (docs/performance.md, "The command's files").
#include <CLI/CLI.hpp>

#include "app/disperse_command.hpp"
#include "app/fit_command.hpp"
#include "app/flight_data_options.hpp"
#include "app/lintheory_command.hpp"
#include "app/option_checks.hpp"
#include "app/range_data_command.hpp"
#include "app/reconstruct_command.hpp"
#include "app/replay_command.hpp"
#include "app/report_command.hpp"
#include "app/simulate_command.hpp"
#include "app/validate_command.hpp"

namespace aerofit::app {

namespace {

// --report, the same flag in every command that writes a run's folder.
void AddReportFlag(CLI::App* cmd, bool* report) {
  cmd->add_flag("--report", *report,
                "Then write OUT_DIR/report.html and its figures (as aerofit report OUT_DIR)");
}

}  // namespace

void AddRangeDataOptions(CLI::App* cmd, RangeDataOptions* o) {
  CLI::Option* path =
      cmd->add_option("--range-data", o->path,
                      "Also write the station and time samples as range data (docs/range-data.md)")
          ->type_name("OUT.csv");
  cmd->add_option("--shot-id", o->shot_id, "Shot id in the range data (default: the case name)")
      ->type_name("ID")
      ->needs(path);
  cmd->add_option("--noise-seed", o->noise_seed, "Seed of the noise (std::mt19937_64; default 1)")
      ->type_name("S")
      ->check(UnsignedSeed())
      ->needs(path);
  cmd->add_option("--sigma-position-m", o->sigma_position_m,
                  "1-sigma Gaussian noise on x, y, z, m (default 0)")
      ->type_name("A")
      ->needs(path);
  cmd->add_option("--sigma-angle-deg", o->sigma_angle_deg,
                  "1-sigma Gaussian noise on phi, theta, psi, deg (default 0)")
      ->type_name("B")
      ->needs(path);
  cmd->add_option("--sigma-roll-deg", o->sigma_roll_deg,
                  "1-sigma Gaussian noise on phi alone, deg (default: --sigma-angle-deg)")
      ->type_name("C")
      ->needs(path);
  cmd->add_flag("--no-roll", o->no_roll, "Roll (phi) not measured: empty cells")->needs(path);
}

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

CLI::App* AddSimulateCommand(CLI::App& app, SimulateOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Fly one case: read CASE.yaml, integrate, write the trajectory and a summary");
  cmd->add_option("case", options->case_path, "Case file (YAML, docs/case-format.md)")
      ->required()
      ->type_name("CASE.yaml");
  cmd->add_option("-o,--output", options->out_dir,
                  "Output folder (default: ./out/<case name>/); created only on success")
      ->type_name("OUT_DIR");
  AddRangeDataOptions(cmd, &options->range_data);
  AddFlightDataOptions(cmd, &options->flight_data);
  // --noise-seed seeds the range data's noise and the flight data's: it needs one.
  CLI::Option* seed = cmd->get_option("--noise-seed");
  seed->remove_needs(cmd->get_option("--range-data"));
  cmd->parse_complete_callback([cmd] {
    if (cmd->count("--noise-seed") > 0 && cmd->count("--range-data") == 0 &&
        cmd->count("--flight-data") == 0)
      throw CLI::RequiresError("--noise-seed", "--range-data or --flight-data");
  });
  cmd->footer(
      "Writes OUT_DIR/trajectory.csv and OUT_DIR/simulate_summary.json (and OUT.csv with\n"
      "--range-data or --flight-data).\n"
      "Exit status: 0 ok, 1 integration failed or output not written, 2 bad input.");
  return cmd;
}

CLI::App* AddFitCommand(CLI::App& app, FitCommandOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "fit",
      "Fit aero coefficients to ballistic-range data: read CASE.yaml, fit, write the fitted "
      "database and a summary");
  cmd->add_option("case", options->case_path, "Fit case (YAML, docs/fit-case.md)")
      ->required()
      ->type_name("CASE.yaml");
  cmd->add_option("-o,--output", options->out_dir,
                  "Output folder (default: ./out/<case name>-fit/); created only when written")
      ->type_name("OUT_DIR");
  cmd->add_flag("-q,--quiet", options->quiet, "No progress lines and no report on stdout");
  AddReportFlag(cmd, &options->report);
  cmd->add_option("--threads", options->threads,
                  "Threads evaluating the shots (0: every core; default: the case's "
                  "settings.threads, itself every core); the results do not depend on it beyond "
                  "rounding (the 12th digit)")
      ->type_name("N")
      ->check(CLI::Range(0, 1024));
  cmd->footer(
      "Writes OUT_DIR/fitted.aero.yaml, fitted_states.yaml and fit_trajectory_<shot>.csv,\n"
      "fit_stations_<shot>.csv (only if the fit converged), fit_summary.json and\n"
      "residuals.csv. Exit status: 0 converged, 1 not converged (no database written),\n"
      "output or report not written, 2 bad input.");
  return cmd;
}

CLI::App* AddReplayCommand(CLI::App& app, ReplayOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Re-fly every shot of a fit case with a fitted database from its fitted initial state");
  cmd->add_option("case", options->case_path, "Fit case (YAML, docs/fit-case.md)")
      ->required()
      ->type_name("CASE.yaml");
  cmd->add_option("--aero", options->aero_path, "Aero database to fly (fitted.aero.yaml of a fit)")
      ->required()
      ->type_name("FITTED.yaml");
  cmd->add_option("--states", options->states_path,
                  "Fitted initial states (default: fitted_states.yaml beside FITTED.yaml)")
      ->type_name("FITTED_STATES.yaml");
  cmd->add_option("-o,--output", options->out_dir,
                  "Output folder (default: ./out/<case name>-replay/); created only on success")
      ->type_name("OUT_DIR");
  AddReportFlag(cmd, &options->report);
  cmd->footer(
      "Writes OUT_DIR/replay_<shot>.csv (the trajectory at the station times) for every shot,\n"
      "OUT_DIR/replay_residuals.csv (the format of the fit's residuals.csv), and per shot\n"
      "replay_trajectory_<shot>.csv and replay_stations_<shot>.csv (docs/report.md).\n"
      "Exit status: 0 ok, 1 integration failed or output not written, 2 bad input.");
  return cmd;
}

CLI::App* AddReconstructCommand(CLI::App& app, ReconstructCommandOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "reconstruct",
      "Reconstruct flights from their sensor data (multiple shooting): read CASE.yaml, fit the "
      "segment states, aero tables, biases, write the trajectory, database and a summary");
  cmd->add_option("case", options->case_path, "Flight case (YAML, docs/flight-case.md)")
      ->required()
      ->type_name("CASE.yaml");
  cmd->add_option("-o,--output", options->out_dir,
                  "Output folder (default: ./out/<case name>-reconstruct/)")
      ->type_name("OUT_DIR");
  cmd->add_flag("-q,--quiet", options->quiet, "No progress lines and no report on stdout");
  cmd->add_option("--threads", options->threads,
                  "Threads evaluating the segments (default 0: every core); the results do not "
                  "depend on it beyond rounding")
      ->type_name("N")
      ->check(CLI::Range(0, 1024));
  AddReportFlag(cmd, &options->report);
  cmd->footer(
      "Writes OUT_DIR/reconstructed.aero.yaml (only if converged), trajectory_<flight>.csv,\n"
      "residuals.csv and reconstruct_summary.json. Exit status: 0 converged, 1 not\n"
      "converged (no database written) or output or report not written, 2 bad input.");
  return cmd;
}

CLI::App* AddReportCommand(CLI::App& app, ReportOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write RUN_DIR/report.html and its figures from the output of a fit, a campaign, a "
      "replay, a reconstruction, a validation, a linear-theory reduction or a dispersion "
      "study");
  cmd->add_option("run_dir", options->run_dir,
                  "Output folder of aerofit fit (or a campaign), replay, reconstruct, validate, "
                  "lintheory or disperse (docs/report.md)")
      ->required()
      ->type_name("RUN_DIR");
  cmd->add_flag("-q,--quiet", options->quiet, "No \"wrote\" line on stdout");
  cmd->footer(
      "Writes RUN_DIR/report.html and RUN_DIR/report/*.png, drawn with python3-matplotlib\n"
      "(AEROFIT_PYTHON: the interpreter, default /usr/bin/python3; AEROFIT_REPORT_SCRIPT:\n"
      "the script, default app/report/aerofit_report.py of the source tree).\n"
      "Exit status: 0 written, 1 python3/matplotlib missing or output not written, 2 bad\n"
      "input (RUN_DIR not the output of fit, replay, reconstruct, validate, lintheory or\n"
      "disperse, a needed file missing or malformed).");
  return cmd;
}

CLI::App* AddValidateCommand(CLI::App& app, ValidateOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Check an aero database against a case's data: fit each shot's initial state with the "
      "database held, and judge the residuals against the stated sigmas");
  cmd->add_option("case", options->case_path,
                  "Range fit case (docs/fit-case.md) or flight case (docs/flight-case.md), YAML")
      ->required()
      ->type_name("CASE.yaml");
  cmd->add_option("--aero", options->aero_path, "Aero database to check (docs/aero-database.md)")
      ->required()
      ->type_name("DB.yaml");
  cmd->add_option("--tolerance", options->tolerance_sigma,
                  "N: a shot's channel is consistent when its RMS residual/sigma is <= N "
                  "(default 3)")
      ->type_name("N");
  cmd->add_option("-o,--output", options->out_dir,
                  "Output folder (default: ./out/<case name>-validate/)")
      ->type_name("OUT_DIR");
  AddReportFlag(cmd, &options->report);
  cmd->footer(
      "Writes OUT_DIR/validate_summary.json and validate_residuals.csv (docs/validate.md).\n"
      "Exit status: 0 consistent within the tolerance, 1 not consistent (the worst shots,\n"
      "channels and stations are listed) or output or report not written, 2 bad input.");
  return cmd;
}

CLI::App* AddLintheoryCommand(CLI::App& app, LintheoryOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "lintheory",
      "Linear-theory reduction of each range shot of a fit case: drag, the tricyclic arms, "
      "roll, swerve, C_m_alpha, C_m(q+alpha_dot), C_N_alpha, Magnus and S_g with 1-sigma");
  cmd->add_option("case", options->case_path, "Fit case (YAML, docs/fit-case.md)")
      ->required()
      ->type_name("CASE.yaml");
  cmd->add_option("-o,--out", options->out_dir, "Output folder (default out/<case name>-lintheory)")
      ->type_name("OUT_DIR");
  cmd->add_flag("--quiet", options->quiet, "No table on stdout");
  AddReportFlag(cmd, &options->report);
  return cmd;
}

CLI::App* AddDisperseCommand(CLI::App& app, DisperseCommandOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "disperse",
      "Monte Carlo replays of a fit case: the fitted aero terms drawn from the fit's "
      "covariance, plus the case's stated dispersions");
  cmd->add_option("case", options->case_path,
                  "Fit case (YAML, docs/fit-case.md), with an "
                  "optional dispersions: block")
      ->required()
      ->type_name("CASE.yaml");
  cmd->add_option("--from", options->from_dir,
                  "Folder of a converged aerofit fit of the case (fit_summary.json, "
                  "fitted.aero.yaml, fitted_states.yaml)")
      ->required()
      ->type_name("FIT_DIR");
  cmd->add_option("--samples", options->samples, "Number of samples (default 1000)")
      ->type_name("N");
  cmd->add_option("--seed", options->seed, "Seed of the draws (default 1)")
      ->type_name("S")
      ->check(UnsignedSeed());
  cmd->add_option("--threads", options->threads,
                  "Threads (default 0: every core); the result does not depend on it")
      ->type_name("K")
      ->check(CLI::Range(0, 1024));
  cmd->add_flag("--sample-files", options->sample_files,
                "Also write OUT_DIR/samples/sample_<i>_<shot>.csv for every sample");
  cmd->add_option("-o,--output", options->out_dir,
                  "Output folder (default: ./out/<case name>-disperse/); created only on success")
      ->type_name("OUT_DIR");
  AddReportFlag(cmd, &options->report);
  cmd->footer(
      "Writes per shot OUT_DIR/envelope_<shot>.csv (the 1, 5, 50, 95, 99 % envelopes\n"
      "against time of x, y, z, altitude, airspeed, Mach and alpha_T) and\n"
      "scatter_<shot>.csv (each sample at the last station, with what it drew), and\n"
      "disperse_summary.json (docs/disperse.md).\n"
      "Exit status: 0 ok, 1 the study could not run or be written, 2 bad input.");
  return cmd;
}

}  // namespace aerofit::app

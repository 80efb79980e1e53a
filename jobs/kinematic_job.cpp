#include "aerofit/jobs/kinematic_job.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/data/result_manifest.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/reconstruct_inputs.hpp"
#include "aerofit/jobs/reconstruct_job.hpp"
#include "aerofit/jobs/summaries/fit_summary.hpp"
#include "aerofit/jobs/summaries/json.hpp"
#include "data/created_directories.hpp"
#include "data/input_record.hpp"
#include "data/yaml_map.hpp"
#include "jobs/summaries/sensor_summary.hpp"

namespace aerofit::jobs {

namespace fs = std::filesystem;

KinematicInputs MakeKinematicInputs(const data::FlightCase& c, bool progress) {
  // The flights, free terms and sensor settings as the 6-DOF reconstruction reads
  // them; then what the kinematic mode takes of them.
  // The priors are checked against the kinematic mode's own names below.
  data::FlightCase no_priors = c;
  no_priors.priors.clear();
  ReconstructInputs r = MakeReconstructInputs(no_priors, progress);
  KinematicInputs in;
  in.flight = std::move(r.flights.at(0));
  in.free = std::move(r.free);
  estimation::KinematicOptions& o = in.options;
  const estimation::ReconstructOptions& ro = r.options;
  o.mounting.body_from_sensor = ro.imu.body_from_sensor;
  o.mounting.lever_arm_body_m = ro.imu.lever_arm_body_m;
  o.gyro_bias = ro.gyro_bias;
  o.accel_bias = ro.accel_bias;
  o.gyro_scale = ro.imu.gyro_scale_free;
  o.accel_scale = ro.imu.accel_scale_free;
  o.misalignment = c.imu.misalignment_free;
  o.time_offset_free = ro.imu.accel_time_offset.free;
  o.time_offset_initial_s = ro.imu.accel_time_offset.value_s;
  o.static_source.mach_nodes = ro.static_k_mach_nodes;
  o.static_source.lag_s = ro.static_lag_s;
  o.static_k_initial = ro.static_k_initial;
  o.static_k_free = ro.static_k_free;
  o.gnss_latency_s = ro.gnss_latency_initial_s;
  o.gnss_latency_free = ro.gnss_latency_free;
  o.normal_force_rows = c.kinematic.normal_force;
  o.strapdown = ro.strapdown;
  o.has_initial_guess = ro.has_initial_guess;
  o.initial_guess = ro.initial_guess;
  o.max_iterations = ro.max_iterations;
  o.function_tolerance = ro.function_tolerance;
  o.gradient_tolerance = ro.gradient_tolerance;
  o.parameter_tolerance = ro.parameter_tolerance;
  o.progress = progress;
  o.predict_apogee = c.kinematic.predict_apogee;
  if (c.motor.given) {
    o.motor = data::MotorOf(c.motor);
    o.ignition_s = c.motor.ignition_initial_s;
    o.ignition_free = c.motor.ignition_free;
    o.thrust_scale = c.motor.thrust_scale_initial;
    o.thrust_scale_free = c.motor.thrust_scale_free;
    o.power_on_c_a = c.motor.power_on_c_a_initial;
    o.power_on_c_a_free = c.motor.power_on_c_a_free;
  }
  const std::vector<std::string> names =
      estimation::KinematicParameterNames(in.flight.id, in.free, o);
  for (std::size_t i = 0; i < c.priors.size(); ++i) {
    const data::ParameterPriorSpec& p = c.priors[i];
    if (std::find(names.begin(), names.end(), p.name) == names.end()) {
      std::string some;
      for (std::size_t k = 0; k < std::min<std::size_t>(4, names.size()); ++k)
        some += (k ? ", '" : "'") + names[k] + "'";
      throw data::InputError(c.path, p.line, "priors[" + std::to_string(i) + "].parameter",
                             "'" + p.given_name +
                                 "' is no parameter of this kinematic reconstruction "
                                 "(docs/kinematic.md, \"Priors and holds\"), e.g. " +
                                 some);
    }
    o.priors.push_back({p.name, p.held, p.value, p.sigma});
  }
  return in;
}

KinematicRun ReconstructKinematic(const data::FlightCase& c, KinematicInputs in) {
  KinematicRun run;
  run.flight_case = c;
  run.time_utc = NowUtc();
  try {
    run.result = estimation::ReconstructKinematic(in.flight, c.model.aero, in.free, in.options);
  } catch (const std::exception& e) {
    throw JobError(JobError::Kind::kFailed,
                   c.path + ": the kinematic reconstruction failed: " + std::string(e.what()));
  }
  run.inputs = std::move(in);
  return run;
}

bool IsKinematicCaseFile(const std::string& path) {
  const YAML::Node root = data::LoadYamlFile(path);
  return root.IsMap() && root["mode"] && root["mode"].IsScalar() &&
         root["mode"].Scalar() == "kinematic";
}

KinematicRun ReconstructKinematicCaseAt(const std::string& case_path, bool progress) {
  data::InputRecord record;
  const data::FlightCase c = data::ReadFlightCase(case_path);
  if (c.mode != data::FlightMode::kKinematic)
    throw data::InputError(case_path, c.mode_line, "mode",
                           "the kinematic reconstruction reads a case with `mode: kinematic`");
  KinematicRun run = ReconstructKinematic(c, MakeKinematicInputs(c, progress));
  run.input_files = record.files();
  return run;
}

namespace {

Json EstimateJson(const estimation::KinematicResult& r, std::size_t i) {
  const estimation::ParameterEstimate& e = r.estimates[i];
  Json j = Json::Object();
  j.Set("name", Json::String(e.name));
  std::string outside;
  for (const auto& o : r.outside_flown_range)
    if (o.name == e.name) outside = o.reason;
  const bool reported = e.determined && outside.empty();
  // A number the data did not determine is never written as a result.
  j.Set("value", reported ? Json::Number(e.value) : Json::Null());
  j.Set("sigma", reported ? Json::Number(e.sigma) : Json::Null());
  j.Set("sigma_coloured", reported ? Json::Number(r.coloured_sigmas[i].coloured) : Json::Null());
  j.Set("dominant_channel", Json::String(r.coloured_sigmas[i].dominant_channel));
  if (i < r.thrust_scale_correlation.size())
    j.Set("thrust_scale_correlation", Json::Number(r.thrust_scale_correlation[i]));
  j.Set("determined", Json::Bool(e.determined));
  j.Set("poorly_determined", Json::Bool(e.poorly_determined));
  if (!e.why_undetermined.empty()) j.Set("why_undetermined", Json::String(e.why_undetermined));
  if (!outside.empty()) j.Set("outside_flown_range", Json::String(outside));
  return j;
}

}  // namespace

std::string KinematicRun::SummaryJson() const {
  const estimation::KinematicResult& r = result;
  const data::FlightCase& c = flight_case;
  Json j = Json::Object();
  j.Set("case", Json::String(c.path));
  j.Set("name", Json::String(c.name));
  j.Set("mode", Json::String("kinematic"));
  j.Set("time_utc", Json::String(time_utc));
  j.Set("flight", Json::String(inputs.flight.id));
  j.Set("converged", Json::Bool(r.converged));
  j.Set("suspect", Json::Bool(r.suspect));
  j.Set("usable", Json::Bool(r.usable));
  j.Set("termination", Json::String(r.termination));
  if (!r.covariance_not_computed.empty())
    j.Set("covariance_not_computed", Json::String(r.covariance_not_computed));
  j.Set("iterations", Json::Integer(r.iterations));
  j.Set("chi_square", Json::Number(r.chi_square));
  j.Set("rows", Json::Integer(r.measurements));
  j.Set("parameters", Json::Integer(r.parameters));
  j.Set("dof", Json::Integer(r.dof));
  j.Set("reduced_chi_square", Json::Number(r.reduced_chi_square));
  j.Set("sigmas_scaled_by_reduced_chi_square", Json::Bool(true));
  j.Set("wall_time_s", Json::Number(r.wall_time_s));
  j.Set("start_from", Json::String(r.start_from));
  if (r.rail.on_rail) {
    Json rail = Json::Object();
    rail.Set("length_m", Json::Number(r.rail.length_m));
    rail.Set("liftoff_s", Json::Number(r.rail.liftoff_s));
    rail.Set("liftoff_from", Json::String("the log (the strapdown's lift-off detection)"));
    rail.Set("exit_s", Json::Number(r.rail.exit_s));
    rail.Set("exit_speed_m_s", Json::Number(r.rail.exit_speed_m_s));
    j.Set("rail", std::move(rail));
  }
  Json settings = Json::Object();
  settings.Set("reference_area_m2", Json::Number(c.model.aero.reference_area_m2));
  settings.Set("reference_length_m", Json::Number(c.model.aero.reference_length_m));
  settings.Set("mass_kg", Json::Number(c.model.body.properties.mass_kg));
  settings.Set("force_rows", Json::String(inputs.options.normal_force_rows
                                              ? "axial, side and normal specific force"
                                              : "axial specific force"));
  settings.Set("c_a_definition",
               Json::String("C_A = -m f_x / (q S), f_x the corrected body-axis specific force"));
  j.Set("settings", settings);
  Json range = Json::Object();
  range.Set("mach_min", Json::Number(r.flown_range.mach_min));
  range.Set("mach_max", Json::Number(r.flown_range.mach_max));
  range.Set("altitude_min_m", Json::Number(r.flown_range.altitude_min_m));
  range.Set("altitude_max_m", Json::Number(r.flown_range.altitude_max_m));
  j.Set("flown_range", range);
  Json channels = Json::Array();
  for (const auto& ch : r.channels) {
    Json o = Json::Object();
    o.Set("channel", Json::String(ch.name));
    o.Set("rows", Json::Integer(ch.statistics.count));
    o.Set("rms_normalized", Json::Number(ch.statistics.rms_normalized));
    o.Set("rms", Json::Number(ch.statistics.rms));
    o.Set("lag1_autocorrelation", Json::Number(ch.verdict.lag1_autocorrelation));
    o.Set("colour_sigma_ratio", Json::Number(ch.verdict.colour_sigma_ratio));
    o.Set("verdict", Json::String(ch.verdict.verdict));
    channels.Push(o);
  }
  j.Set("channels", channels);
  Json est = Json::Array();
  for (std::size_t i = 0; i < r.estimates.size(); ++i) est.Push(EstimateJson(r, i));
  j.Set("estimates", est);
  j.Set("undetermined", Json::Strings(r.undetermined));
  j.Set("held", Json::Strings(r.held));
  j.Set("degenerate_with_thrust_scale", Json::Strings(r.degenerate_with_thrust_scale));
  if (c.motor.given) {
    Json m = Json::Object();
    m.Set("thrust_file", Json::String(c.motor.thrust_path));
    m.Set("propellant_mass_kg", Json::Number(c.motor.propellant_mass_kg));
    m.Set("burn", Json::String(c.motor.constant_flow ? "constant_flow" : "impulse"));
    if (c.motor.burn_time_s > 0) m.Set("burn_time_s", Json::Number(c.motor.burn_time_s));
    m.Set("thrust_sigma_fraction", Json::Number(c.motor.thrust_sigma_fraction));
    m.Set("centre_of_mass_shift_m", Json::Number(r.centre_of_mass_shift_m));
    m.Set("burnout_mass_kg", Json::Number(c.model.body.properties.mass_kg));
    j.Set("motor", m);
  }
  if (!c.flights.empty() && !c.flights[0].exclusions.empty())
    j.Set("exclusions", ExclusionsJson(c, c.flights[0]));
  j.Set("held_by_prior", Json::Strings(r.held_by_prior));
  Json priors = Json::Array();
  for (const auto& p : r.priors) {
    Json o = Json::Object();
    o.Set("name", Json::String(p.name));
    o.Set("prior_value", Json::Number(p.prior_value));
    o.Set("prior_sigma", Json::Number(p.prior_sigma));
    o.Set("value", Json::Number(p.value));
    o.Set("sigma", Json::Number(p.sigma));
    o.Set("sigma_ratio", Json::Number(p.sigma_ratio));
    o.Set("determined_by", Json::String(p.determined_by));
    priors.Push(o);
  }
  j.Set("priors", priors);
  j.Set("channels_not_read", Json::Strings(r.channels_not_read));
  j.Set("warnings", Json::Strings(r.warnings));
  if (r.apogee.computed) {
    Json a = Json::Object();
    a.Set("from_t_s", Json::Number(r.apogee.from_t_s));
    a.Set("t_s", Json::Number(r.apogee.t_s));
    a.Set("altitude_m", Json::Number(r.apogee.altitude_m));
    a.Set("altitude_sigma_m", Json::Number(r.apogee.altitude_sigma_m));
    a.Set("note", Json::String(r.apogee.note));
    j.Set("apogee_prediction", a);
  }
  return j.Text() + "\n";
}

std::string KinematicRun::ResidualsCsv() const {
  std::string t = "flight,line,t_s,channel,measured,predicted,residual,sigma\n";
  for (const auto& row : result.residuals)
    t += inputs.flight.id + "," + std::to_string(row.line) + "," + data::CsvCell(row.t_s) + "," +
         row.channel + "," + data::CsvCell(row.measured) + "," + data::CsvCell(row.predicted) +
         "," + data::CsvCell(row.residual) + "," + data::CsvCell(row.sigma) + "\n";
  return t;
}

std::string KinematicRun::TrajectoryCsv() const {
  std::string t =
      "t_s,x_m,y_m,z_m,v_north_m_s,v_east_m_s,v_down_m_s,phi_deg,theta_deg,psi_deg,altitude_m,"
      "airspeed_m_s,mach,dynamic_pressure_pa,alpha_total_deg,C_A_measured,C_A_model,"
      "C_N_measured,C_N_model\n";
  const double deg = 180.0 / M_PI;
  for (const auto& p : result.trajectory) {
    // Cell by cell (operator+ chains of temporaries trip GCC 12's -Wrestrict).
    const double cells[] = {p.t_s,
                            p.r_planet_m[0],
                            p.r_planet_m[1],
                            p.r_planet_m[2],
                            p.v_planet_m_s[0],
                            p.v_planet_m_s[1],
                            p.v_planet_m_s[2],
                            p.phi_rad * deg,
                            p.theta_rad * deg,
                            p.psi_rad * deg,
                            p.altitude_m,
                            p.airspeed_m_s,
                            p.mach,
                            p.dynamic_pressure_pa,
                            p.alpha_total_rad * deg,
                            p.c_a_measured,
                            p.c_a_model,
                            p.c_n_measured,
                            p.c_n_model};
    for (std::size_t i = 0; i < std::size(cells); ++i) {
      if (i > 0) t += ',';
      t += data::CsvCell(cells[i]);
    }
    t += '\n';
  }
  return t;
}

void WriteKinematicChecked(const KinematicRun& run, const fs::path& dir) {
  const data::FlightCase& c = run.flight_case;
  data::OutputGuard guard(run.input_files);
  // The 6-DOF reconstruction's names (its manifest among them): a kinematic run into
  // a folder replaces a 6-DOF one's set as a whole, never beside it.
  for (const fs::path& p : ReconstructOutputPaths(dir, c)) guard.AddFile(p, "dir");
  guard.Check();
  const std::string trajectory = "trajectory_" + run.inputs.flight.id + ".csv";
  data::CreatedDirectories created(dir);
  data::AtomicFileSet files;
  files.Write((dir / kReconstructResidualsFile).string(), run.ResidualsCsv());
  files.Write((dir / trajectory).string(), run.TrajectoryCsv());
  files.Write((dir / kReconstructSummaryFile).string(), run.SummaryJson());
  if (run.result.converged) {
    data::AeroDatabaseMetadata meta;
    meta.name = c.name + "-kinematic";
    meta.description =
        "force terms reconstructed by aerofit reconstruct (kinematic mode) from case " + c.name +
        " (" + c.path + "), starting from " + c.aero_database_path + ", " + run.time_utc +
        "; the moments are the start's";
    meta.source = "aerofit reconstruct " + c.path + " (reconstruct_summary.json beside this file)";
    meta.centre_of_mass_m = c.aero_metadata.centre_of_mass_m;
    data::WriteAeroDatabase((dir / kReconstructedDatabaseFile).string(), run.result.database, meta,
                            &files);
  } else if (!guard.IsInput(dir / kReconstructedDatabaseFile)) {
    files.Remove((dir / kReconstructedDatabaseFile).string());
  }
  files.Seal(dir / data::ManifestFileName("reconstruct"), "reconstruct");
  files.Commit();
  created.Keep();
}

}  // namespace aerofit::jobs

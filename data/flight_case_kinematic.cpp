#include "data/flight_case_kinematic.hpp"

#include <string>

#include "aerofit/data/input_error.hpp"
#include "aerofit/dynamics/measured_channels.hpp"

namespace aerofit::data::flight_case_kinematic {

void ReadKinematicMode(const YamlMap& root, FlightCase* c) {
  if (root.Has("mode")) {
    c->mode_line = root.KeyLine("mode");
    c->mode = root.Choice<FlightMode>(
        "mode", {{"six_dof", FlightMode::kSixDof}, {"kinematic", FlightMode::kKinematic}});
  }
  c->motor = ReadMotorSpec(root, c->path);
  if (c->imu.misalignment_free && c->mode != FlightMode::kKinematic)
    throw InputError(c->path, c->imu.misalignment_line, "imu.misalignment",
                     "a free misalignment is fitted by the kinematic mode only (`mode: "
                     "kinematic`) yet");
  if (c->motor.given && c->mode == FlightMode::kSixDof) {
    // The 6-DOF mode flies the motor held: its ignition and thrust scale come from
    // the kinematic mode's fit of the same log (docs/kinematic.md, "The boost"),
    // where the accelerometers see the thrust directly.
    FlyMotorHeld(root, c->motor,
                 "the 6-DOF mode holds the motor's ignition and thrust scale: fit them in the "
                 "kinematic mode (`mode: kinematic`) and give the values here",
                 &c->model);
  }
  const std::optional<YamlMap> k = root.OptionalMap("kinematic");
  if (k && c->mode != FlightMode::kKinematic)
    root.Fail("kinematic", "the kinematic block needs `mode: kinematic`");
  if (c->mode != FlightMode::kKinematic) return;
  // The gyros drive the attitude: none of their readings can be left out.
  for (const FlightCaseFlight& f : c->flights)
    for (const FlightCaseFlight::Exclusion& x : f.exclusions)
      if (x.channel >= dynamics::kFlightP && x.channel <= dynamics::kFlightR)
        throw InputError(c->path, x.line, "exclude",
                         std::string(kFlightChannelSiNames[x.channel]) +
                             ": in the kinematic mode the gyros are the input and drive the "
                             "attitude; none of their readings can be excluded (an "
                             "accelerometer's span drops its force rows only)");
  // A side- or normal-force curve free: its rows are wanted.
  bool lateral_free = false;
  for (const FreeCoefficientSpec& f : c->free) {
    const std::string& key = f.coefficient;
    lateral_free =
        lateral_free || key == "C_N" || key == "C_Y" || key == "C_N_T" || key == "C_Y_p_alpha";
  }
  c->kinematic.normal_force = lateral_free;
  for (const FreeCoefficientSpec& f : c->free) {
    const std::string& key = f.coefficient;
    if (key != "C_A" && key != "C_Y" && key != "C_N" && key != "C_A_T" && key != "C_N_T" &&
        key != "C_Y_p_alpha")
      throw InputError(c->path, f.line, "free",
                       key +
                           " acts on the moments, which the kinematic mode does not model: free "
                           "force terms only (C_A, C_Y, C_N, C_A_T, C_N_T, C_Y_p_alpha)");
  }
  if (k) {
    k->CheckKeys({"normal_force", "predict_apogee"});
    c->kinematic.line = root.KeyLine("kinematic");
    c->kinematic.normal_force = k->Bool("normal_force", lateral_free);
    c->kinematic.predict_apogee = k->Bool("predict_apogee", false);
  }
  auto refuse = [&](const char* key, const std::string& why) {
    root.Fail(key, why + " (the kinematic mode, docs/kinematic.md)");
  };
  if (c->flights.size() != 1) refuse("flights", "give exactly one flight");
  if (c->wind_estimate.given) refuse("wind_estimate", "the wind is held in the kinematic mode");
  if (c->density_scale_free)
    refuse("density_scale", "the density scale is held in the kinematic mode");
  if (c->static_source.lag_s != 0.0)
    refuse("static_source", "a static-port lag is not modelled in the kinematic mode yet");
  if (c->imu.gyro_time_offset.free != c->imu.accel_time_offset.free ||
      c->imu.gyro_time_offset.value_s != c->imu.accel_time_offset.value_s)
    refuse("imu", "the gyros and the accelerometer share one time offset here: give the same");
  for (int ch = dynamics::kFlightP; ch <= dynamics::kFlightAz; ++ch)
    if (!c->fitted[ch])
      refuse("sigmas", std::string("the IMU is the input: ") + dynamics::kFlightChannelSiNames[ch] +
                           " must be read (give its sigma; the accelerometer's is that of "
                           "the force rows)");
}

}  // namespace aerofit::data::flight_case_kinematic

namespace aerofit::data {

void RequireSixDofMode(const FlightCase& c, const std::string& what) {
  if (c.mode != FlightMode::kKinematic) return;
  throw InputError(c.path, c.mode_line, "mode",
                   "a kinematic case (docs/kinematic.md): " + what +
                       " reads 6-DOF flight cases only; `aerofit reconstruct` (or "
                       "jobs::ReconstructKinematicCaseAt) reduces this one");
}

}  // namespace aerofit::data

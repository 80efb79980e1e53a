// A rocket motor as the flight case gives it (docs/flight-case.md, "motor"): a thrust
// table (a CSV of time and thrust, or RASP's .eng format that rocketry uses), the
// propellant it burns and how (in proportion to the impulse delivered, RASP's and
// OpenRocket's assumption for a solid grain, or at constant flow, a pressure-fed
// liquid), the log's time of the table's zero (the ignition, free or held) and a
// thrust scale (free or held). The kinematic mode's force rows read it
// (estimation/flight/kinematic_model.hpp, KinematicMotor).
#pragma once

#include <string>
#include <vector>

#include "aerofit/dynamics/motor.hpp"

namespace aerofit::dynamics {
template <typename T>
struct VehicleModel;
}

namespace aerofit::data {

class YamlMap;  // data/yaml_map.hpp (internal: the installed headers carry no yaml-cpp)

struct MotorSpec {
  bool given = false;
  int line = 0;
  std::string thrust_path;        // resolved against the case file's folder
  std::vector<double> time_s;     // the table's own time, strictly increasing
  std::vector<double> thrust_n;   // >= 0
  double propellant_mass_kg = 0;  // > 0: burned between the table's first and last time
  bool constant_flow = false;     // else in proportion to the impulse delivered
  double ignition_initial_s = 0;  // the log's time of the table's t = 0
  bool ignition_free = false;
  double thrust_scale_initial = 1.0;  // > 0
  bool thrust_scale_free = false;
  /// An offset of C_A while the motor burns (power-on against power-off drag: the
  /// base drag the jet fills), free or held at `power_on_c_a_initial`.
  bool power_on_c_a_free = false;
  double power_on_c_a_initial = 0.0;
  /// The burn over which a constant flow empties the tanks (s, from the table's
  /// first time; 0: the table's span). Not longer than the table.
  double burn_time_s = 0.0;
  /// The thrust table's 1-sigma as a fraction of its thrust (0: exact): added in
  /// quadrature to the axial force rows' sigma while it burns, at the initial
  /// ignition and scale (a table's shape error, which a scale cannot take up).
  double thrust_sigma_fraction = 0.0;
  /// Where the propellant is (docs/kinematic.md, "The boost"): a solid grain's centre
  /// (burning in place), or liquid tanks at stated positions draining at stated flows
  /// (their masses add up to propellant_mass_kg). Positions along body x from the
  /// datum O of vehicle.centre_of_mass_m. Neither: the centre of mass does not move.
  struct Tank {
    double xi_m = 0, mass_kg = 0, flow_kg_s = 0;
  };
  std::vector<Tank> tanks;
  bool grain_given = false;
  double grain_xi_m = 0;
  /// The grain's own moments of inertia about its centre at full load
  /// (`propellant_inertia_kg_m2: {ixx, iyy}`), in proportion to the mass left as it
  /// burns; the 6-DOF mode's (0: a point mass).
  double propellant_ixx_kg_m2 = 0, propellant_iyy_kg_m2 = 0;
  /// Where the thrust acts (`nozzle_xi_m`, along body x from O) and its
  /// misalignment off body x (`misalignment_deg: {pitch, yaw}`, held): the 6-DOF
  /// mode's thrust moment. No nozzle: the thrust line passes through the centre of mass.
  bool nozzle_given = false;
  double nozzle_xi_m = 0;
  double misalignment_pitch_deg = 0, misalignment_yaw_deg = 0;
};

/// Reads the optional `motor:` block of a flight case at `case_path` (given = false
/// when absent). Throws InputError at the key, or at the thrust file's line and
/// column: a file not readable, fewer than 2 rows, a time negative or not
/// increasing, a negative or non-finite thrust, a propellant mass or thrust scale
/// not positive, a .eng file's total mass below its propellant, a burn time longer
/// than the table, a thrust sigma not in [0, 1).
MotorSpec ReadMotorSpec(const YamlMap& root, const std::string& case_path);

/// The forward model's motor (aerofit/dynamics/motor.hpp) of a case's block, Prepare()d.
dynamics::Motor MotorOf(const MotorSpec& spec);

/// Puts the motor of `spec` (if given) into `model`, held at its initial ignition
/// and thrust scale, for the forward model (simulate, the 6-DOF reconstruction).
/// Refuses, at the key, what only the kinematic mode's fit reads: a free ignition or
/// thrust scale (`free_why` says why), power_on_c_a, thrust_sigma_fraction.
void FlyMotorHeld(const YamlMap& root, const MotorSpec& spec, const std::string& free_why,
                  dynamics::VehicleModel<double>* model);

/// A RASP .eng file's rows (time s, thrust N) and the propellant mass of its header
/// (kg); throws InputError at the line.
void ReadRaspEngine(const std::string& path, std::vector<double>* time_s,
                    std::vector<double>* thrust_n, double* propellant_mass_kg);

}  // namespace aerofit::data

// The constant model of one vehicle in its environment (Pinocchio's "Model"): mass
// properties, centre-of-mass offset, gravity, atmosphere, wind and aero database.
// Only the aero database, the wind and the density scale are templated, because only
// they are ever fitted; the rest is double and mixes with any scalar.
#pragma once

#include <memory>
#include <string>

#include "aerofit/dynamics/aero_database.hpp"
#include "aerofit/dynamics/atmosphere.hpp"
#include "aerofit/dynamics/gravity.hpp"
#include "aerofit/dynamics/mass_properties.hpp"
#include "aerofit/dynamics/motor.hpp"
#include "aerofit/dynamics/wind.hpp"

namespace aerofit::dynamics {

template <typename T>
struct VehicleModel {
  RigidBody body;
  /// r_CM: from the aero model origin O to the centre of mass, model axes parallel
  /// to body axes (lecture, example model, eqs 82-87), m.
  Eigen::Vector3d r_cm_m = Eigen::Vector3d::Zero();
  Gravity gravity;
  Atmosphere atmosphere;
  Wind<T> wind;  // none by default
  AeroDatabase<T> aero;
  /// rho = density_scale * rho(h) when scale_density is set: a flight
  /// reconstruction may estimate how far the day's atmosphere is from the model's.
  bool scale_density = false;
  T density_scale = T(1.0);
  /// A motor (aerofit/dynamics/motor.hpp), or none. With one, `body` and `r_cm_m` are the
  /// burnout body's, the propellant left is added at each instant (MassAt), and the
  /// right-hand side needs the time (EvaluateRhsAt). The ignition (the time of the
  /// table's zero) and the thrust scale are templated: a fit may estimate them.
  std::shared_ptr<const Motor> motor;
  T ignition_s = T(0.0);
  T thrust_scale = T(1.0);

  template <typename U>
  VehicleModel<U> cast() const {
    VehicleModel<U> m;
    m.body = body;
    m.r_cm_m = r_cm_m;
    m.gravity = gravity;
    m.atmosphere = atmosphere;
    m.wind = wind.template cast<U>();
    m.aero = aero.template cast<U>();
    m.scale_density = scale_density;
    m.density_scale = U(density_scale);
    m.motor = motor;
    m.ignition_s = U(ignition_s);
    m.thrust_scale = U(thrust_scale);
    return m;
  }

  bool IsValid(std::string* error) const {
    if (!body.properties.IsValid(error)) return false;
    if (!(gravity.g_m_s2 >= 0.0)) {
      if (error) *error = "gravity must be non-negative";
      return false;
    }
    if (!atmosphere.IsValid(error)) return false;
    if (motor &&
        (motor->time_s.size() < 2 || motor->time_s.size() != motor->thrust_n.size() ||
         motor->impulse_ns.size() != motor->time_s.size() || !(motor->propellant_mass_kg > 0))) {
      if (error)
        *error =
            "the motor needs a thrust table of 2 rows or more (Prepare()d) and a propellant mass";
      return false;
    }
    if (!wind.IsValid(error)) return false;
    return aero.IsValid(error);
  }
};

}  // namespace aerofit::dynamics

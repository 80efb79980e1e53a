// A rocket motor in the forward model (docs/model.md, "The motor"; the case's
// `motor:` block, docs/flight-case.md): a thrust table T(tau) with tau the time since
// the table's zero (the ignition), linear between its points and 0 outside them; the
// propellant it burns, in proportion to the impulse delivered (a solid grain, RASP's
// and OpenRocket's assumption), at a constant flow, or from tanks at stated positions
// draining at stated flows; and, for the 6-DOF equations, the propellant's own
// inertia, where the thrust acts and its misalignment.
//
// The vehicle's own mass properties (VehicleModel::body, r_cm_m) are the burnout
// body's; the propellant left is added to them (MassAt): mass, centre of mass
// (the mass-weighted mean) and the inertia about the moving centre (the parallel-axis
// theorem, [A] = sum of [A_i] + m_i (|d_i|^2 I - d_i d_i^T), the form of eq (90)).
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "aerofit/dynamics/scalar.hpp"

namespace aerofit::dynamics {

struct Motor {
  std::vector<double> time_s, thrust_n;
  double propellant_mass_kg = 0;
  bool constant_flow = false;
  /// A constant flow's burn (s from the table's first time; 0: the table's span).
  double burn_time_s = 0;
  /// The table's 1-sigma over its thrust, for the kinematic force rows' sigma (0: exact).
  double thrust_sigma_fraction = 0;
  /// Where the propellant is, along body x from the datum O of r_cm_m: tanks
  /// draining at their flows from the table's first time, or a grain in place (NaN:
  /// not given; the centre of mass then does not move).
  struct Tank {
    double x_m = 0, mass_kg = 0, flow_kg_s = 0;
  };
  std::vector<Tank> tanks;
  double grain_x_m = std::numeric_limits<double>::quiet_NaN();
  /// The propellant's own moments of inertia about its centre when full (axial and
  /// transverse, kg m^2), scaled by the fraction left: a grain that keeps its radius
  /// of gyration as it burns (a stated assumption; a tank's liquid is a point mass).
  double propellant_ixx_full_kg_m2 = 0, propellant_iyy_full_kg_m2 = 0;
  /// Where the thrust acts (the nozzle exit, along body x from O) and its direction
  /// off body x (small rotations about body y, pitch, and z, yaw; rad): the thrust
  /// direction is (cos e, ...) with e the misalignment, and its moment about the
  /// centre of mass (r_nozzle - r_cm) x F. NaN nozzle: the thrust line through the
  /// centre of mass (no moment whatever the misalignment).
  double nozzle_x_m = std::numeric_limits<double>::quiet_NaN();
  double misalignment_pitch_rad = 0, misalignment_yaw_rad = 0;

  bool HasPlace() const { return !tanks.empty() || std::isfinite(grain_x_m); }
  /// The propellant left and its centre along body x at the table's time tau.
  void PropellantAt(double tau, double* mass_kg, double* x_m) const {
    if (!tanks.empty()) {
      double m = 0, mx = 0;
      for (const Tank& t : tanks) {
        const double left =
            std::max(0.0, t.mass_kg - t.flow_kg_s * std::max(0.0, tau - time_s.front()));
        m += left;
        mx += left * t.x_m;
      }
      *mass_kg = m;
      *x_m = m > 0 ? mx / m : 0.0;
      return;
    }
    double thrust = 0, burned = 0;
    At(tau, &thrust, &burned);
    *mass_kg = propellant_mass_kg * (1 - burned);
    *x_m = grain_x_m;
  }
  /// The impulse delivered from the table's first time to each point (N s).
  std::vector<double> impulse_ns;
  void Prepare() {
    impulse_ns.assign(time_s.size(), 0.0);
    for (std::size_t i = 1; i < time_s.size(); ++i)
      impulse_ns[i] =
          impulse_ns[i - 1] + 0.5 * (thrust_n[i] + thrust_n[i - 1]) * (time_s[i] - time_s[i - 1]);
  }
  /// Thrust (N, unscaled) and the burned fraction at the table's time tau.
  template <typename T>
  void At(const T& tau, T* thrust, T* burned) const {
    const double t = ScalarPart(tau);
    if (t <= time_s.front() || t >= time_s.back()) {
      *thrust = T(0);
      *burned = T(t >= time_s.back() ? 1.0 : 0.0);
      return;
    }
    std::size_t i = 0;
    while (i + 2 < time_s.size() && t >= time_s[i + 1]) ++i;
    const double h = time_s[i + 1] - time_s[i];
    const T s = (tau - time_s[i]) / h;
    *thrust = thrust_n[i] + s * (thrust_n[i + 1] - thrust_n[i]);
    if (!tanks.empty()) {
      // The tanks, each at its own flow: the burned fraction of their total.
      T left = T(0);
      for (const Tank& k : tanks) {
        T l = k.mass_kg - k.flow_kg_s * (tau - time_s.front());
        if (ScalarPart(l) < 0) l = T(0);
        left += l;
      }
      *burned = 1.0 - left / propellant_mass_kg;
    } else if (constant_flow) {
      const double burn = burn_time_s > 0 ? burn_time_s : time_s.back() - time_s.front();
      *burned = (tau - time_s.front()) / burn;
      if (ScalarPart(*burned) > 1.0) *burned = T(1.0);
    } else {
      // The impulse to tau: the trapezoid of the linear thrust over [t_i, tau].
      const T delivered = impulse_ns[i] + 0.5 * (T(thrust_n[i]) + *thrust) * (s * h);
      *burned = delivered / impulse_ns.back();
    }
  }
  /// Burning between the table's first and last time.
  bool Burning(double tau) const { return tau > time_s.front() && tau < time_s.back(); }
  /// The propellant's burn rate m' (kg/s, >= 0) at the table's time tau: m_p T / I
  /// for the impulse burn (the unscaled table, as the burned fraction), m_p / t_burn
  /// at a constant flow, the flows of the tanks not yet empty.
  /// `thrust_n` is the unscaled table's thrust at tau (At's), which the impulse burn needs.
  double BurnRateAt(double tau, double thrust_n) const {
    if (!Burning(tau)) return 0.0;
    if (!tanks.empty()) {
      double rate = 0;
      for (const Tank& k : tanks)
        if (k.mass_kg - k.flow_kg_s * (tau - time_s.front()) > 0) rate += k.flow_kg_s;
      return rate;
    }
    if (constant_flow) {
      const double burn = burn_time_s > 0 ? burn_time_s : time_s.back() - time_s.front();
      return tau - time_s.front() < burn ? propellant_mass_kg / burn : 0.0;
    }
    return propellant_mass_kg * thrust_n / impulse_ns.back();
  }
  /// The thrust's unit direction in body axes: body x turned by the pitch
  /// misalignment about y, then by the yaw about z, R_z(yaw) R_y(pitch) (1, 0, 0).
  Eigen::Vector3d ThrustDirectionBody() const {
    const double cp = std::cos(misalignment_pitch_rad), sp = std::sin(misalignment_pitch_rad);
    const double cy = std::cos(misalignment_yaw_rad), sy = std::sin(misalignment_yaw_rad);
    return Eigen::Vector3d(cp * cy, cp * sy, -sp);
  }
};

/// The whole body's mass properties at one instant of the burn (MassAt), in double:
/// a fitted ignition moves them by a derivative the fit does not need (the mass,
/// which it does need, the right-hand side takes through Motor::At).
struct MassNow {
  double mass_kg = 0;
  Eigen::Vector3d r_cm_m;   // from O, as VehicleModel::r_cm_m
  Eigen::Matrix3d inertia;  // [A] about the moving centre, eq (90)
  Eigen::Matrix3d inertia_inverse;
  Eigen::Matrix<double, 3, 6> gyroscopic;  // [B] of eq (91) for this [A]
};

/// [B] of eq (91) from a symmetric [A] (its products of inertia are -[A]'s
/// off-diagonal terms, eq 90).
inline Eigen::Matrix<double, 3, 6> GyroscopicOf(const Eigen::Matrix3d& a) {
  const double ixx = a(0, 0), iyy = a(1, 1), izz = a(2, 2);
  const double ixy = -a(0, 1), ixz = -a(0, 2), iyz = -a(1, 2);
  Eigen::Matrix<double, 3, 6> b;
  b << 0, -iyz, iyz, -ixz, ixy, (izz - iyy),  //
      ixz, 0, -ixz, iyz, (ixx - izz), -ixy,   //
      -ixy, ixy, 0, (iyy - ixx), -iyz, ixz;
  return b;
}

/// The point-mass term of the parallel-axis theorem in [A]'s form: m (|d|^2 I - d d^T).
inline Eigen::Matrix3d ParallelAxis(double m, const Eigen::Vector3d& d) {
  return m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

/// The burnout body (mass m_b, centre r_b from O, [A_b] about r_b) with the
/// propellant left at the table's time tau, `burned` its burned fraction there
/// (Motor::At's, which the caller has): tanks as point masses each at its place, a
/// grain at its centre with its own inertia in proportion to the mass left, or (no
/// place given) the propellant at the burnout centre.
inline MassNow MassAt(const Motor& motor, double burnout_mass_kg, const Eigen::Vector3d& r_b,
                      const Eigen::Matrix3d& inertia_b, double tau, double burned) {
  const double m_p = motor.propellant_mass_kg * (1.0 - burned);
  MassNow out;
  out.mass_kg = burnout_mass_kg + m_p;
  if (!motor.HasPlace()) {
    out.r_cm_m = r_b;
    out.inertia = inertia_b;
  } else if (!motor.tanks.empty()) {
    auto left_of = [&](const Motor::Tank& k) {
      return std::max(0.0, k.mass_kg - k.flow_kg_s * std::max(0.0, tau - motor.time_s.front()));
    };
    Eigen::Vector3d moment = burnout_mass_kg * r_b;
    for (const Motor::Tank& k : motor.tanks) moment += left_of(k) * Eigen::Vector3d(k.x_m, 0, 0);
    out.r_cm_m = moment / out.mass_kg;
    out.inertia = inertia_b + ParallelAxis(burnout_mass_kg, r_b - out.r_cm_m);
    for (const Motor::Tank& k : motor.tanks)
      out.inertia += ParallelAxis(left_of(k), Eigen::Vector3d(k.x_m, 0, 0) - out.r_cm_m);
  } else {
    const Eigen::Vector3d r_p(motor.grain_x_m, 0, 0);
    out.r_cm_m = (burnout_mass_kg * r_b + m_p * r_p) / out.mass_kg;
    out.inertia = inertia_b + ParallelAxis(burnout_mass_kg, r_b - out.r_cm_m) +
                  ParallelAxis(m_p, r_p - out.r_cm_m);
  }
  const double fraction = 1.0 - burned;
  out.inertia(0, 0) += fraction * motor.propellant_ixx_full_kg_m2;
  out.inertia(1, 1) += fraction * motor.propellant_iyy_full_kg_m2;
  out.inertia(2, 2) += fraction * motor.propellant_iyy_full_kg_m2;
  out.inertia_inverse = out.inertia.inverse();
  out.gyroscopic = GyroscopicOf(out.inertia);
  return out;
}

/// MassAt with the burned fraction looked up.
inline MassNow MassAt(const Motor& motor, double burnout_mass_kg, const Eigen::Vector3d& r_b,
                      const Eigen::Matrix3d& inertia_b, double tau) {
  double thrust = 0, burned = 0;
  motor.At(tau, &thrust, &burned);
  return MassAt(motor, burnout_mass_kg, r_b, inertia_b, tau, burned);
}

}  // namespace aerofit::dynamics

// A spin-stabilised shell and a rolling finned-like body, built in code for the
// spin and Magnus tests, with the complex yaw measured in the fixed (non-rolling)
// frame from a simulated state: the independent path the linear-theory tests read.
#pragma once

#include <cmath>
#include <complex>
#include <vector>

#include "aerofit/dynamics/simulate.hpp"
#include "aerofit/estimation/linear/epicyclic.hpp"
#include "tests/test_models.hpp"

namespace aerofit::testing {

/// A 155 mm-class spin-stabilised shell (mass and inertia of the M107 class; d =
/// 0.155 m, 43 kg, I_x 0.144, I_y 1.17 kg m^2) at 530 m/s, sea-level density,
/// statically unstable (C_m_alpha > 0 about the CM). Rates per p D / V (McCoy's
/// non-dimensionalisation), so C_m(q+alpha_dot) = -34 is his C_Mq + C_Ma_dot.
/// `c_m_alpha` sets the gyroscopic stability (S_g ~ 10 / c_m_alpha at 1,070 rad/s).
inline dynamics::VehicleModel<double> ShellModel(double c_m_alpha, double c_n_p_alpha,
                                                 double c_y_p_alpha = 0.0) {
  using dynamics::Curve;
  using dynamics::CurveArgument;
  dynamics::VehicleModel<double> m;
  dynamics::MassProperties p;
  p.mass_kg = 43.0;
  p.ixx_kg_m2 = 0.144;
  p.iyy_kg_m2 = 1.17;
  p.izz_kg_m2 = 1.17;
  m.body = dynamics::RigidBody(p);
  m.gravity.g_m_s2 = 0.0;
  m.atmosphere = dynamics::Atmosphere::Constant(1.225, 340.3);
  auto& a = m.aero;
  a.reference_length_m = a.roll_length_m = a.pitch_length_m = a.yaw_length_m = 0.155;
  a.reference_area_m2 = M_PI * 0.155 * 0.155 / 4.0;
  a.rate_nondim = dynamics::RateNondim::kLengthOverSpeed;
  a.static_model = dynamics::StaticModel::kAxisymmetric;
  a.c_a_t = Curve<double>::Constant(0.30);
  a.c_n_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.0, 2.0});
  a.c_m0_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.0, c_m_alpha});
  a.c_lp = Curve<double>::Constant(-0.012);
  a.c_m_q_plus_alpha_dot = Curve<double>::Constant(-34.0);
  a.c_n_r_minus_beta_dot = Curve<double>::Constant(-34.0);
  a.c_n_p_alpha = Curve<double>::Constant(c_n_p_alpha);
  a.c_y_p_alpha = Curve<double>::Constant(c_y_p_alpha);
  return m;
}

/// The linear-theory description of a vehicle whose curves are constants or
/// polynomials with the slope in their alpha_T term.
inline estimation::EpicyclicBody EpicyclicBodyOf(const dynamics::VehicleModel<double>& m) {
  estimation::EpicyclicBody b;
  b.density_kg_m3 = m.atmosphere.density_kg_m3;
  b.area_m2 = m.aero.reference_area_m2;
  b.length_m = m.aero.reference_length_m;
  b.mass_kg = m.body.properties.mass_kg;
  b.ixx_kg_m2 = m.body.properties.ixx_kg_m2;
  b.iyy_kg_m2 = m.body.properties.iyy_kg_m2;
  b.rate_divisor = m.aero.RateDivisor();
  return b;
}

inline double SlopeOf(const dynamics::Curve<double>& c) {
  return c.coefficients.size() > 1 ? c.coefficients[1] : 0.0;
}

inline estimation::EpicyclicCoefficients EpicyclicCoefficientsOf(
    const dynamics::VehicleModel<double>& m) {
  estimation::EpicyclicCoefficients c;
  c.c_drag = m.aero.c_a_t.coefficients[0];
  c.c_n_alpha = SlopeOf(m.aero.c_n_t);
  c.c_m_alpha = SlopeOf(m.aero.c_m0_t);
  c.c_mq_alpha_dot = m.aero.c_m_q_plus_alpha_dot.coefficients[0];
  c.c_y_p_alpha = m.aero.c_y_p_alpha.coefficients[0];
  c.c_n_p_alpha = m.aero.c_n_p_alpha.coefficients[0];
  return c;
}

/// Launch level along X_P at `speed` with spin p and the axis yawed `yaw_deg` to
/// the right of the velocity (beta = -yaw), q = r = 0.
inline dynamics::QuaternionState<double> YawedLaunch(double speed, double p, double yaw_deg) {
  const double y = yaw_deg * M_PI / 180;
  auto x = InitialState(speed * std::cos(y), -speed * std::sin(y), 0.0, p, 0.0, 0.0, y, 0.0, 0.0);
  x[0] = x[1] = 0.0;
  x[2] = -1000.0;
  return x;
}

/// The complex yaw of the axis relative to the velocity in the fixed frame,
/// xi = -(psi_axis - psi_velocity) + i (theta_axis - theta_velocity) (= beta + i alpha
/// at zero roll): the non-rolling frame's xi for small theta.
inline std::complex<double> FixedFrameYaw(const dynamics::QuaternionState<double>& x) {
  const Eigen::Matrix3d t_bp = dynamics::BodyToPlanet<double, 13>(x);
  const Eigen::Vector3d axis = t_bp.col(0);
  const Eigen::Vector3d vel = t_bp * x.segment<3>(3);
  auto heading = [](const Eigen::Vector3d& d) { return std::atan2(d[1], d[0]); };
  auto elevation = [](const Eigen::Vector3d& d) {
    return std::atan2(-d[2], std::hypot(d[0], d[1]));
  };
  return {-(heading(axis) - heading(vel)), elevation(axis) - elevation(vel)};
}

/// A flight sampled every `ds` metres of X_P out to `range_m`, by Verner 9(8) at
/// rtol 1e-11.
inline dynamics::SimulationResult FlyStations(const dynamics::VehicleModel<double>& m,
                                              const dynamics::QuaternionState<double>& x0,
                                              double ds, double range_m) {
  dynamics::OutputPlan plan;
  plan.t_end_s = 60.0;
  plan.stop_at_ground = false;
  plan.stop_after_last_station = true;
  for (double s = ds; s <= range_m + 1e-9; s += ds) plan.stations_x_m.push_back(s);
  dynamics::SimulationSettings set;
  set.integrator = dynamics::IntegratorKind::kVerner98;
  set.relative_tolerance = 1e-11;
  set.absolute_tolerance = 1e-13;
  return dynamics::Simulate(m, 0.0, x0, plan, set);
}

}  // namespace aerofit::testing

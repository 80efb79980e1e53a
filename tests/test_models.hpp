// Vehicles shared by the physics tests, built in code (independent of data/).
#pragma once

#include <cmath>

#include "dynamics/equations_of_motion.hpp"
#include "dynamics/propagate.hpp"

namespace aerofit::testing {

using dynamics::VehicleModel;

/// An asymmetric rigid body with non-zero products of inertia, no aero, no gravity.
inline VehicleModel<double> TorqueFreeBody() {
  VehicleModel<double> m;
  dynamics::MassProperties p;
  p.mass_kg = 2.0;
  p.ixx_kg_m2 = 0.30;
  p.iyy_kg_m2 = 0.50;
  p.izz_kg_m2 = 0.65;
  p.ixy_kg_m2 = 0.02;
  p.ixz_kg_m2 = -0.03;
  p.iyz_kg_m2 = 0.015;
  m.body = dynamics::RigidBody(p);
  m.gravity.g_m_s2 = 0.0;
  m.atmosphere = dynamics::Atmosphere::Constant(1e-30, 340.0);  // effectively vacuum
  m.aero.static_model = dynamics::StaticModel::kBodyAxes;       // all coefficients zero
  return m;
}

/// The default case's capsule (cases/capsule/): a 70-degree sphere-cone, D = 25 mm,
/// in a reduced-pressure range. Synthetic, physically plausible coefficients; see
/// docs/capsule-case.md. Kept here in code so that tests and benches do not depend
/// on the YAML reader; tests/case_files_test.cpp checks the YAML says the same.
inline VehicleModel<double> CapsuleModel() {
  using dynamics::Curve;
  using dynamics::CurveArgument;
  VehicleModel<double> m;
  dynamics::MassProperties p;
  p.mass_kg = 0.092;
  p.ixx_kg_m2 = 2.4e-6;
  p.iyy_kg_m2 = 1.9e-6;
  p.izz_kg_m2 = 1.9e-6;
  m.body = dynamics::RigidBody(p);
  m.r_cm_m = Eigen::Vector3d(0.0, 0.0, 0.25e-3);  // 1 % of D below the axis: trim
  m.gravity = dynamics::Gravity::Earth();
  m.atmosphere = dynamics::Atmosphere::Constant(0.5, 343.0);
  auto& a = m.aero;
  a.reference_length_m = a.roll_length_m = a.pitch_length_m = a.yaw_length_m = 0.025;
  a.reference_area_m2 = M_PI * 0.025 * 0.025 / 4.0;
  a.static_model = dynamics::StaticModel::kAxisymmetric;
  a.c_a_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {1.50, 0.0, -0.35});
  a.c_n_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.0, 0.10});
  a.c_m0_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.0, -0.40, 0.0, 0.50});
  a.c_lp = Curve<double>::Constant(-0.01);
  a.c_m_q_plus_alpha_dot = Curve<double>::Polynomial(CurveArgument::kAlpha, {0.30, 0.0, -25.0});
  a.c_n_r_minus_beta_dot = Curve<double>::Polynomial(CurveArgument::kBeta, {0.30, 0.0, -25.0});
  return m;
}

/// A 13-state initial condition.
inline dynamics::QuaternionState<double> InitialState(double u, double v, double w, double p,
                                                      double q, double r, double psi, double theta,
                                                      double phi) {
  dynamics::QuaternionState<double> x;
  x.setZero();
  x[2] = -1000.0;
  x[3] = u;
  x[4] = v;
  x[5] = w;
  x[6] = p;
  x[7] = q;
  x[8] = r;
  x.segment<4>(9) = dynamics::QuaternionFromBodyToPlanet<double>(
      dynamics::BodyToPlanetFromEuler<double>(psi, theta, phi));
  return x;
}

/// Right-hand side functor for the integrators.
template <typename T, int N>
struct RhsOf {
  const VehicleModel<T>* model;
  bool operator()(double, const Eigen::Matrix<T, N, 1>& x, Eigen::Matrix<T, N, 1>* xd) const {
    return dynamics::EvaluateRhs<T, N>(*model, x, xd);
  }
};

}  // namespace aerofit::testing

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
  m.aero.static_model = dynamics::StaticModel::kBodyAxes;        // all coefficients zero
  return m;
}

/// A 13-state initial condition.
inline dynamics::QuaternionState<double> InitialState(double u, double v, double w, double p,
                                                      double q, double r, double psi,
                                                      double theta, double phi) {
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

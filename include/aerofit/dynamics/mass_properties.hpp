// Constant mass properties of the rigid vehicle about its centre of mass (lecture
// eqs 11-13, 89-91). Held in double: they are model constants, never fitted here.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <string>

namespace aerofit::dynamics {

struct MassProperties {
  double mass_kg = 1.0;
  // Moments of inertia, eq (11), and products of inertia as positive integrals,
  // eq (12) (x_m y_m dm etc.); they enter [A] with minus signs, eq (90).
  double ixx_kg_m2 = 1.0, iyy_kg_m2 = 1.0, izz_kg_m2 = 1.0;
  double ixy_kg_m2 = 0.0, ixz_kg_m2 = 0.0, iyz_kg_m2 = 0.0;

  /// [A], the inertia matrix of eq (90): L = [A] Omega, eq (13).
  Eigen::Matrix3d InertiaMatrix() const {
    Eigen::Matrix3d a;
    a << ixx_kg_m2, -ixy_kg_m2, -ixz_kg_m2,  //
        -ixy_kg_m2, iyy_kg_m2, -iyz_kg_m2,   //
        -ixz_kg_m2, -iyz_kg_m2, izz_kg_m2;
    return a;
  }

  /// [B] of eq (91): [A] dOmega/dt = M - [B] (p^2, q^2, r^2, pq, pr, qr)^T, eq (89).
  Eigen::Matrix<double, 3, 6> GyroscopicMatrix() const {
    const double ixx = ixx_kg_m2, iyy = iyy_kg_m2, izz = izz_kg_m2;
    const double ixy = ixy_kg_m2, ixz = ixz_kg_m2, iyz = iyz_kg_m2;
    Eigen::Matrix<double, 3, 6> b;
    b << 0, -iyz, iyz, -ixz, ixy, (izz - iyy),  //
        ixz, 0, -ixz, iyz, (ixx - izz), -ixy,   //
        -ixy, ixy, 0, (iyy - ixx), -iyz, ixz;
    return b;
  }

  /// Checks mass > 0 and [A] symmetric positive definite (which also implies the
  /// triangle inequalities of a real body only loosely; a non-physical but positive
  /// definite tensor is accepted).
  bool IsValid(std::string* error) const {
    if (!(mass_kg > 0.0)) {
      if (error) *error = "mass must be positive";
      return false;
    }
    Eigen::LLT<Eigen::Matrix3d> llt(InertiaMatrix());
    if (llt.info() != Eigen::Success || !(InertiaMatrix().allFinite())) {
      if (error) *error = "inertia tensor is not positive definite";
      return false;
    }
    return true;
  }
};

/// Mass properties with [A]^-1 and [B] precomputed, for the right-hand side.
struct RigidBody {
  MassProperties properties;
  Eigen::Matrix3d inertia;                 // [A], eq (90)
  Eigen::Matrix3d inertia_inverse;         // [A]^-1, eq (89)
  Eigen::Matrix<double, 3, 6> gyroscopic;  // [B], eq (91)

  RigidBody() : RigidBody(MassProperties{}) {}
  explicit RigidBody(const MassProperties& p)
      : properties(p),
        inertia(p.InertiaMatrix()),
        inertia_inverse(p.InertiaMatrix().inverse()),
        gyroscopic(p.GyroscopicMatrix()) {}
};

}  // namespace aerofit::dynamics

// Linear (epicyclic, with spin "tricyclic") theory of the angular motion of an
// axisymmetric body at small yaw, in the conventions of dynamics/ (docs/model.md):
// the lecture's body axes, the non-rolling damping rates, McCoy's Magnus signs, the
// database's rate divisor k. Derivation in docs/linear-theory.md.
//
// With distance s (m) as the variable, the complex yaw xi = beta + i alpha (v/V + i
// w/V) and the transverse rate w~ = (q + i r)/V (rad/m) obey, in body axes and for
// constant density, spin per metre nu = p/V and coefficients,
//   xi_s  = a11 xi + i w~,
//   w~_s  = (b1 + b3 a11) xi + (b2 + i b3) w~,
// a 2x2 complex linear system whose two eigenvalues are the fast and slow arms. In
// the non-rolling (fixed-plane) frame, where range data see the motion, each
// eigenvalue is shifted by +i nu. This is exact for the linearised equations (no
// further approximation of McCoy's kind), and the inverse problem is linear in the
// moment coefficients (EstimateMomentCoefficients).
#pragma once

#include <Eigen/Dense>
#include <complex>

namespace aerofit::estimation {

using Complex = std::complex<double>;

/// The constant physical parameters of one shot for linear theory (SI).
struct EpicyclicBody {
  double density_kg_m3 = 1.225;
  double area_m2 = 1.0;   // S
  double length_m = 1.0;  // D (the axisymmetric model's reference length)
  double mass_kg = 1.0;
  double ixx_kg_m2 = 1.0;     // axial moment of inertia
  double iyy_kg_m2 = 1.0;     // transverse moment of inertia (I_yy = I_zz)
  double rate_divisor = 2.0;  // k: 2 for D/2V, 1 for D/V
};

/// The aerodynamic coefficients linear theory involves (per rad; the dynamic ones per
/// unit rate l/(kV) as in the database).
struct EpicyclicCoefficients {
  double c_drag = 0.0;          // C_A ~ C_D at small yaw
  double c_n_alpha = 0.0;       // normal-force slope C_N_alpha (C_N_T = C_N_alpha alpha_T)
  double c_m_alpha = 0.0;       // pitching-moment slope about the CM (C_m0_T = c_m_alpha alpha_T)
  double c_mq_alpha_dot = 0.0;  // C_m(q+alpha_dot) = C_mq + C_m_alpha_dot (tied yaw)
  double c_y_p_alpha = 0.0;     // Magnus force
  double c_n_p_alpha = 0.0;     // Magnus moment
  /// The lecture's body-axis damping rates (DampingRates::kBodyAxes) instead of the
  /// non-rolling ones: the damping term then lacks its K_q nu xi part.
  bool body_axes_damping_rates = false;
};

/// One arm of the motion, xi_NR(s) = K exp((lambda + i omega) s): damping exponent
/// lambda (1/m) and turning rate omega (rad/m), in the non-rolling frame.
struct Arm {
  double damping_per_m = 0.0;
  double turning_rate_rad_per_m = 0.0;
  Complex Exponent() const { return {damping_per_m, turning_rate_rad_per_m}; }
};

struct EpicyclicArms {
  Arm fast, slow;  // fast: the larger |turning rate|
  /// Gyroscopic stability factor S_g = P^2 / (4 M) (McCoy), with P = (I_x/I) nu and
  /// M = rho S D C_m_alpha / (2 I); infinite for C_m_alpha = 0, negative for a
  /// statically stable body.
  double gyroscopic_stability = 0.0;
};

/// The body-axis system matrix A (see the header comment).
Eigen::Matrix2cd EpicyclicMatrix(const EpicyclicBody& b, const EpicyclicCoefficients& c,
                                 double spin_per_m);

/// The arms predicted by linear theory for a spin nu = p/V (rad/m).
EpicyclicArms PredictArms(const EpicyclicBody& b, const EpicyclicCoefficients& c,
                          double spin_per_m);

/// Which moment coefficients the inverse problem solves for; the rest are taken from
/// `known` (drag and normal force, usually from the velocity decay and the swerve).
struct MomentUnknowns {
  bool magnus_moment = true;  // false: c_n_p_alpha held (unobservable without spin)
};

/// C_m_alpha, C_m(q+alpha_dot) and (with spin) C_n_p_alpha from the two measured
/// arm exponents (non-rolling frame), given the drag, normal force and Magnus force
/// in `known`. The trace and determinant of A are affine in these three, so this is
/// one linear least-squares solve of 4 real equations (the fourth, Im trace, only
/// checks the spin). Returns false where the system is singular.
bool EstimateMomentCoefficients(const EpicyclicBody& b, const EpicyclicCoefficients& known,
                                double spin_per_m, Complex exponent_1, Complex exponent_2,
                                const MomentUnknowns& unknowns, EpicyclicCoefficients* out);

}  // namespace aerofit::estimation

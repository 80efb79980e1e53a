// The steps of a shot's linear-theory reduction (ReduceShot, linear_reduction.cpp,
// reads as their sequence): 1. the velocity decay, 2. the attitude and its tricyclic
// fit, 3. the spin and the spin the moment solve uses, 4. the swerve, 5. the moment
// coefficients, 6. the yaw over the arc, 7. the initial state at the first station.
// Each step records its estimates and notes in the LinearReduction and hands the
// later ones what they need. Internal to the estimation library.
// Only small_fit.cpp sees the whole of Ceres (its autodiff); the steps see its
// problem and solver only.
#pragma once

#include <ceres/problem.h>
#include <ceres/solver.h>

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "aerofit/estimation/linear/linear_reduction.hpp"

namespace aerofit::estimation {

/// What the steps read of a shot besides its stations: the air at the shot's mean
/// altitude and the body's scales.
struct ShotConstants {
  double density_kg_m3 = 0.0;  // the model's density scale applied
  double speed_of_sound_m_s = 0.0;
  double mass_kg = 0.0;
  double area_m2 = 0.0, length_m = 0.0;  // the database's reference area and length
  double k_per_cd_per_m = 0.0;           // rho S / (2 m): the drag's k per unit C_D
};

// The small fits (the velocity decay, the roll): small_fit.cpp.

/// Ceres' options for a small fit: dense QR, tight tolerances, silent.
ceres::Solver::Options QuietOptions();

/// The covariance of a small problem's single parameter block, scaled by the reduced
/// chi-square (sigmas nominal). Empty when singular.
Eigen::MatrixXd SmallCovariance(ceres::Problem* problem, int n, double* chi2, int* dof);

/// Adds a station's x at tau = t - t0 to the velocity decay's fit of p = (x0, V0,
/// C_D); k_per_cd = rho S / (2m).
void AddDragResidual(ceres::Problem* problem, double tau_s, double x_m, double sigma_m,
                     double k_per_cd, double* p);

/// Adds a station's unwrapped phi at s (from the first station that measures phi) to
/// the roll fit of p = (phi0, nu0, c).
void AddRollResidual(ceres::Problem* problem, double s_m, double phi_rad, double sigma_rad,
                     double* p);

/// The slope of a curve at small alpha_T (C_N_T = slope alpha_T), numerically.
inline double SlopeAtZero(const dynamics::Curve<double>& c, double mach) {
  const double h = 1e-4;
  const dynamics::CurvePoint<double> plus{h, 0.0, h, mach}, zero{0.0, 0.0, 0.0, mach};
  return (c.Evaluate(plus) - c.Evaluate(zero)) / h;
}

inline double ValueAtZero(const dynamics::Curve<double>& c, double mach) {
  return c.Evaluate(dynamics::CurvePoint<double>{0.0, 0.0, 0.0, mach});
}

/// 1. The velocity decay x(t) = x0 + ln(1 + k V0 tau) / k, k = rho S C_D / (2m):
/// constant drag, no gravity along the range (velocity_decay.cpp).
struct VelocityDecay {
  bool ok = false;
  std::string failure;                               // why not ok: the solver's message
  double t0_s = 0.0;                                 // the first station's time: tau = t - t0
  double x0_m = 0.0, speed_m_s = 0.0, c_drag = 0.0;  // x0, V0 (first station), C_D
  Eigen::MatrixXd covariance;                        // of (x0, V0, C_D)
  double k_drag_per_m = 0.0;                         // k = rho S C_D / (2m)

  /// s(t) from the first station's x.
  double DistanceAt(double t_s) const;
  /// V(s) = V0 exp(-k s).
  double SpeedAt(double s_m) const;
  /// tau(s), the inverse of DistanceAt.
  double TimeAt(double s_m) const;
};

/// Fits the velocity decay to the `with_x` stations that measure x, from
/// out->t0_s; records x0, V0, C_D and the Mach number at the first station in `out`.
VelocityDecay FitVelocityDecay(const std::vector<StationMeasurement>& stations, int with_x,
                               const ShotConstants& constants, LinearReduction* out);

/// 2. The attitude along the arc, for the tricyclic fit in s (shot_attitude.cpp).
struct AttitudeTrace {
  std::vector<AttitudeSample> samples;  // one per station, at s(t)
  double angle_sigma_rad = 0.0;         // the largest sigma of theta
};

/// Every station's theta and psi at its distance s(t), psi unwrapped into one
/// continuous trace.
AttitudeTrace TraceAttitude(const std::vector<StationMeasurement>& stations,
                            const VelocityDecay& decay);

/// Whether out->tricyclic's arms stand above the angle noise (out->epicyclic), and
/// which of them grow; the notes that say so.
void CheckEpicyclicMotion(double angle_sigma_rad, const LinearReductionOptions& o,
                          LinearReduction* out);

/// 3. The spin nu = p/V along the arc (shot_spin.cpp), rad/m.
struct SpinEstimate {
  double ix_over_i = 0.0;  // I_x / I
  /// The arms' own: (omega_F + omega_S) / (I_x/I), the arc's mean.
  double nu_arms = 0.0, nu_arms_sigma = 0.0;
  /// The arms turn the same way on a body the database makes statically stable:
  /// their spin is not the body's.
  bool arms_suspect = false;
  double s_mid_m = 0.0;  // the arc's mid-point
  // nu at the first station, at mid-arc and its mean over the arc, with sigmas.
  double nu0 = 0.0, nu0_sigma = 0.0, nu_mid = 0.0, nu_mid_sigma = 0.0;
  double nu_mean = 0.0, nu_mean_sigma = 0.0;
  double phi0_rad = 0.0;       // the roll at the first station, where measured
  bool roll_measured = false;  // nu from the roll fit (nu V is then phi_dot)
};

/// The spin from the roll where phi is measured, else from the twist or a stated
/// p0, else from the arms; records it (spin_source, spin_check, C_lp, the spin at
/// the first station and at mid-arc) and its notes in `out`.
SpinEstimate EstimateSpin(const ShotMeasurements& shot, const ShotConstants& constants,
                          const VelocityDecay& decay, const std::vector<AttitudeSample>& att,
                          LinearReduction* out);

/// The spin the moment coefficients are solved with (moment_solve.cpp): the arms'
/// own (w_arms 1) or the external one (w_arms 0), as the arc's mean p/V.
struct MomentSpin {
  double w_arms = 0.0;
  double nu = 0.0;            // w_arms nu_arms + (1 - w_arms) nu_mean, rad/m
  double external_var = 0.0;  // the external nu_mean's variance
};
MomentSpin ChooseMomentSpin(const SpinEstimate& spin, const LinearReduction& out);

/// 4. The swerve: C_L_alpha from the lateral positions (swerve_fit.cpp).
struct SwerveFit {
  bool fitted = false;  // C_L_alpha from the swerve; else from the database
  double c_l_alpha = 0.0, c_l_alpha_sigma = 0.0;
  /// k_L, then Re and Im of a, b, c of the lateral positions' y + i z = k_L swerve +
  /// a + b s + c s^2 + i g tau^2 / 2; zero where no lateral fit ran.
  Eigen::Matrix<double, 7, 1> lateral = Eigen::Matrix<double, 7, 1>::Zero();
  double g_m_s2 = 0.0;
};

/// Fits the swerve to the stations that measure y and z; records C_N_alpha (or the
/// database's, held) and the positions' RMS in `out`.
SwerveFit FitSwerve(const ShotMeasurements& shot, const ShotConstants& constants,
                    const VelocityDecay& decay, const std::vector<AttitudeSample>& att,
                    LinearReduction* out);

/// The yaw arm of an arm K of the axis with exponent E, for k_L = rho S C_L_alpha /
/// (2m).
inline Complex YawArm(Complex k_axis, Complex e, double k_l) { return k_axis / (1.0 + k_l / e); }

/// 5. The moment coefficients from the arms, with sigmas by first-order propagation
/// (moment_solve.cpp): C_m_alpha, C_m(q+alpha_dot), C_n_p_alpha, S_g, S_d and the
/// dynamic margin, recorded in `out`.
void SolveMomentCoefficients(const ShotMeasurements& shot, const ShotConstants& constants,
                             const VelocityDecay& decay, const SpinEstimate& spin_estimate,
                             const MomentSpin& moment_spin, const SwerveFit& swerve,
                             const LinearReductionOptions& o, LinearReduction* out);

/// The arms of the yaw (yaw_and_initial_state.cpp): xi(s) = K_F' exp(E_F s) + K_S'
/// exp(E_S s), K' the YawArm of the tricyclic fit's K.
struct YawArms {
  Complex e_fast, e_slow;  // the arms' exponents lambda + i omega, 1/m
  double k_l = 0.0;        // rho S C_L_alpha / (2m), 1/m
  Complex k_fast, k_slow;
};
YawArms YawArmsOf(const TricyclicResult& tri, const ShotConstants& constants, double c_l_alpha);

/// 6. The mean squared yaw, the largest yaw and the yaw of repose over the arc.
void ReduceYaw(const YawArms& arms, const VelocityDecay& decay, const SwerveFit& swerve,
               double s_mid_m, LinearReduction* out);

/// 7. The initial state at the first station (out->initial_state).
void InitialStateAtFirstStation(const ShotMeasurements& shot,
                                const std::vector<AttitudeSample>& att, const YawArms& arms,
                                const VelocityDecay& decay, const SwerveFit& swerve,
                                const SpinEstimate& spin, LinearReduction* out);

}  // namespace aerofit::estimation

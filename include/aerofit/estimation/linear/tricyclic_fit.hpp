// The tricyclic fit of one shot's measured attitude: the complex angle of the axis
// in the fixed frame, D(s) = -psi + i theta, as two damped rotating arms plus a
// straight line (the mean flight direction and its slow turn, where the yaw of
// repose and gravity's curving of the path sit):
//
//   D(s) = K_F exp(E_F s~) + K_S exp(E_S s~) + c0 + c1 s~,   s~ = s - s_0,
//
// E = lambda + i omega (damping 1/m, turning rate rad/m). Started by a grid search
// over the two turning rates (for each pair the model is linear in K_F, K_S, c0,
// c1), so that sparse stations (4-5 per cycle) and any spin find the global
// minimum, then refined with the damping by Ceres. docs/linear-theory.md.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "aerofit/estimation/linear/epicyclic.hpp"

namespace aerofit::estimation {

/// One station's attitude, for the tricyclic fit.
struct AttitudeSample {
  double s_m = 0.0;  // distance flown from the first station, m
  double theta_rad = 0.0, psi_rad = 0.0;
  double sigma_theta_rad = 1.0, sigma_psi_rad = 1.0;
  bool has_theta = false, has_psi = false;
};

struct TricyclicOptions {
  /// Grid of the turning-rate search, in units of pi / (the arc's length): finer
  /// than the width of the cost's valleys (2 pi / length).
  double grid_step_fraction = 0.25;
  int max_iterations = 100;
  /// Turning rates searched up to this fraction of the Nyquist rate pi / (median
  /// station spacing).
  double nyquist_fraction = 0.98;
  /// The grid search runs on this many first stations (then the fit extends to all).
  std::size_t grid_stations = 32;
};

/// Parameter order of the fit (and of `covariance`): Re, Im of K_F, K_S, c0, c1,
/// then lambda_F, omega_F, lambda_S, omega_S.
enum TricyclicParameter {
  kReKFast = 0,
  kImKFast,
  kReKSlow,
  kImKSlow,
  kReC0,
  kImC0,
  kReC1,
  kImC1,
  kLambdaFast,
  kOmegaFast,
  kLambdaSlow,
  kOmegaSlow,
  kTricyclicParameters
};

struct TricyclicResult {
  bool ok = false;
  std::string why;  // when !ok
  double s0_m = 0.0;
  Complex k_fast, k_slow, c0, c1;
  Arm fast, slow;  // fast: the larger |turning rate|
  /// Covariance of the 12 parameters, scaled by the reduced chi-square when the
  /// sigmas are nominal.
  Eigen::Matrix<double, kTricyclicParameters, kTricyclicParameters> covariance;
  double chi_square = 0.0;
  int measurements = 0, dof = 0;
  double rms_rad = 0.0;  // of the angle residuals

  /// The fitted D(s) and its arms alone (the epicyclic part).
  Complex At(double s_m) const;
  Complex ArmsAt(double s_m) const;
  double Sigma(TricyclicParameter p) const { return std::sqrt(covariance(p, p)); }
};

/// Fits the samples (at least 7 stations with theta and psi). `sigmas_nominal`:
/// scale the covariance by the reduced chi-square.
TricyclicResult FitTricyclic(const std::vector<AttitudeSample>& samples,
                             const TricyclicOptions& options = {}, bool sigmas_nominal = true);

}  // namespace aerofit::estimation

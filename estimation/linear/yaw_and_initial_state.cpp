// Steps 6 and 7 of a shot's reduction: the yaw over the arc (its mean square, its
// largest value and the yaw of repose) and the initial state at the first station,
// both from the arms, the swerve and the velocity's direction.
#include <algorithm>
#include <cmath>
#include <limits>

#include "aerofit/dynamics/rotation.hpp"
#include "estimation/linear/linear_steps.hpp"

namespace aerofit::estimation {
namespace {

const Complex kI(0.0, 1.0);

// The velocity's direction D_vel(s) = -(d/ds)(y + i z): its slow part (the lateral
// polynomial and gravity) and its swerve arms.
Complex VelocityTrend(double s, const VelocityDecay& decay, const SwerveFit& swerve) {
  const auto& lateral = swerve.lateral;
  const Complex poly_s =
      Complex(lateral[3], lateral[4]) + 2.0 * s * Complex(lateral[5], lateral[6]);
  return -(poly_s + kI * swerve.g_m_s2 * decay.TimeAt(s) / decay.SpeedAt(s));
}

Complex VelocityDirection(double s, const YawArms& arms, const VelocityDecay& decay,
                          const SwerveFit& swerve) {
  const double k_l = arms.k_l;
  const Complex e_f = arms.e_fast, e_s = arms.e_slow, kf = arms.k_fast, ks = arms.k_slow;
  const Complex swerve_s = -k_l * (kf * std::exp(e_f * s) / e_f + ks * std::exp(e_s * s) / e_s);
  return VelocityTrend(s, decay, swerve) - swerve_s;
}

}  // namespace

YawArms YawArmsOf(const TricyclicResult& tri, const ShotConstants& constants, double c_l_alpha) {
  const double rho = constants.density_kg_m3, area = constants.area_m2, mass = constants.mass_kg;
  YawArms arms;
  arms.e_fast = tri.fast.Exponent();
  arms.e_slow = tri.slow.Exponent();
  arms.k_l = rho * area * c_l_alpha / (2 * mass);
  arms.k_fast = YawArm(tri.k_fast, arms.e_fast, arms.k_l);
  arms.k_slow = YawArm(tri.k_slow, arms.e_slow, arms.k_l);
  return arms;
}

void ReduceYaw(const YawArms& arms, const VelocityDecay& decay, const SwerveFit& swerve,
               double s_mid, LinearReduction* out) {
  const Complex e_f = arms.e_fast, e_s = arms.e_slow, kf = arms.k_fast, ks = arms.k_slow;
  const TricyclicResult& tri = out->tricyclic;
  double sum = 0, max2 = 0;
  const int n_grid = 400;
  for (int i = 0; i <= n_grid; ++i) {
    const double s = out->arc_m * i / n_grid;
    const double yaw2 = std::norm(kf * std::exp(e_f * s) + ks * std::exp(e_s * s));
    sum += yaw2;
    max2 = std::max(max2, yaw2);
  }
  out->mean_squared_yaw_rad2 = sum / (n_grid + 1);
  out->max_yaw_rad = std::sqrt(max2);
  if (swerve.lateral.squaredNorm() > 0) {
    // Axis = yaw + velocity direction: the trends' difference is the yaw of repose.
    const Complex repose = tri.c0 + tri.c1 * s_mid - VelocityTrend(s_mid, decay, swerve);
    out->repose_yaw_rad = {std::abs(repose), std::numeric_limits<double>::quiet_NaN(),
                           "axis trend minus the velocity's direction at mid-arc"};
  }
}

void InitialStateAtFirstStation(const ShotMeasurements& shot,
                                const std::vector<AttitudeSample>& att, const YawArms& arms,
                                const VelocityDecay& decay, const SwerveFit& swerve,
                                const SpinEstimate& spin, LinearReduction* out) {
  const auto& st = shot.stations;
  const TricyclicResult& tri = out->tricyclic;
  const auto& lateral = swerve.lateral;
  const double k_l = arms.k_l, v0 = decay.speed_m_s, nu0 = spin.nu0;
  const Complex e_f = arms.e_fast, e_s = arms.e_slow, kf = arms.k_fast, ks = arms.k_slow;
  const double s = att.front().s_m - tri.s0_m;  // 0
  const Complex d_axis = tri.At(tri.s0_m + s);
  const Complex d_axis_s =
      tri.k_fast * e_f * std::exp(e_f * s) + tri.k_slow * e_s * std::exp(e_s * s) + tri.c1;
  const Complex dvel = VelocityDirection(0.0, arms, decay, swerve);
  const double psi = -d_axis.real(), theta = d_axis.imag(), phi = spin.phi0_rad;
  const double dpsi = -d_axis_s.real() * v0, dtheta = d_axis_s.imag() * v0;
  // Euler rates to body rates, inverse of eqs (19)-(21): p = phi_dot - psi_dot sin
  // theta. The roll fit measures phi_dot (nu V); the arms measure p/V itself.
  const double p = spin.roll_measured ? nu0 * v0 - dpsi * std::sin(theta) : nu0 * v0;
  const double q = dtheta * std::cos(phi) + dpsi * std::cos(theta) * std::sin(phi);
  const double r = -dtheta * std::sin(phi) + dpsi * std::cos(theta) * std::cos(phi);
  const Eigen::Matrix3d t_bp = dynamics::BodyToPlanetFromEuler<double>(psi, theta, phi);
  const double psi_v = -dvel.real(), theta_v = dvel.imag();
  const Eigen::Vector3d v_planet =
      v0 * Eigen::Vector3d(std::cos(theta_v) * std::cos(psi_v), std::cos(theta_v) * std::sin(psi_v),
                           -std::sin(theta_v));
  const Eigen::Vector3d v_body = t_bp.transpose() * v_planet;
  const Complex lat =
      Complex(lateral[1], lateral[2]) + (-k_l) * (kf / (e_f * e_f) + ks / (e_s * e_s));
  auto& x = out->initial_state;
  x << decay.x0_m, lat.real(), lat.imag(), v_body[0], v_body[1], v_body[2], p, q, r, 0, 0, 0, 1;
  if (lateral.squaredNorm() == 0) {  // no lateral fit: the first station's position
    x[1] = st.front().present[kRangeY] ? st.front().value[kRangeY] : 0.0;
    x[2] = st.front().present[kRangeZ] ? st.front().value[kRangeZ] : 0.0;
  }
  x.segment<4>(dynamics::kAttitudeIndex) = dynamics::QuaternionFromBodyToPlanet<double>(t_bp);
  out->has_initial_state = x.allFinite();
}

}  // namespace aerofit::estimation

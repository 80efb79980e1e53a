// Step 5 of a shot's reduction: the moment coefficients from the arms, with sigmas by
// first-order propagation, solved with the spin ChooseMomentSpin picks.
#include <algorithm>
#include <cmath>

#include "estimation/linear/linear_steps.hpp"

namespace aerofit::estimation {

MomentSpin ChooseMomentSpin(const SpinEstimate& spin, const LinearReduction& out) {
  // The spin the moment coefficients are solved with. For a gyroscopic body the
  // inverse problem is ill-conditioned in nu: the body-axis determinant carries nu^2
  // terms that cancel down to M, so 0.4 % on nu moved a .50 calibre shell's C_m_alpha
  // by 30 % (cases/m33_50cal). The arms' own sum, omega_F + omega_S = (I_x/I) nu (the
  // trace's imaginary part), is the nu consistent with them, and sits 0.4 % from the
  // flight's true mid-arc p/V there (a constant-coefficient arc's model error). So
  // where the spin matters to the arms, P^2 above kGyroscopic |M| (|S_g| > 1/4 with
  // P from the external spin and M = omega_F omega_S), the arms' nu is used and the
  // external one (roll, twist, p0) is the check; elsewhere (a slowly rolling finner,
  // whose arms' sum is the noise divided by I_x/I ~ 0.02, and whose moment solve
  // hardly sees nu) the external one is used.
  constexpr double kGyroscopic = 1.0;
  const double omega_f = out.tricyclic.fast.turning_rate_rad_per_m,
               omega_s = out.tricyclic.slow.turning_rate_rad_per_m;
  const double nu_arms = spin.nu_arms, nu_mean = spin.nu_mean, nu_mean_sigma = spin.nu_mean_sigma;
  const bool external =
      out.spin_source != SpinSource::kArms && out.spin_source != SpinSource::kNone;
  const bool arms_usable = out.epicyclic && !spin.arms_suspect && spin.nu_arms_sigma > 0;
  const double p_external = spin.ix_over_i * nu_mean;
  const bool gyroscopic = p_external * p_external > kGyroscopic * std::abs(omega_f * omega_s);
  MomentSpin m;
  m.external_var = nu_mean_sigma * nu_mean_sigma;
  m.w_arms = arms_usable && (!external || gyroscopic) ? 1.0 : 0.0;
  m.nu = m.w_arms * nu_arms + (1 - m.w_arms) * nu_mean;  // the moment coefficients' spin
  return m;
}

void SolveMomentCoefficients(const ShotMeasurements& shot, const ShotConstants& constants,
                             const VelocityDecay& decay, const SpinEstimate& spin_estimate,
                             const MomentSpin& moment_spin, const SwerveFit& swerve,
                             const LinearReductionOptions& o, LinearReduction* out) {
  const auto& model = shot.model;
  const auto& db = model.aero;
  const TricyclicResult& tri = out->tricyclic;
  const double rho = constants.density_kg_m3, area = constants.area_m2, d = constants.length_m,
               mass = constants.mass_kg;
  const double ix_over_i = spin_estimate.ix_over_i, w_arms = moment_spin.w_arms;
  const double omega_f = tri.fast.turning_rate_rad_per_m, omega_s = tri.slow.turning_rate_rad_per_m;
  const bool swerve_fitted = swerve.fitted;
  EpicyclicBody body;
  body.density_kg_m3 = rho;
  body.area_m2 = area;
  body.length_m = d;
  body.mass_kg = mass;
  body.ixx_kg_m2 = model.body.properties.ixx_kg_m2;
  body.iyy_kg_m2 = model.body.properties.iyy_kg_m2;
  body.rate_divisor = db.RateDivisor();
  EpicyclicCoefficients known;
  known.c_y_p_alpha = ValueAtZero(db.c_y_p_alpha, out->mach);
  known.c_n_p_alpha = ValueAtZero(db.c_n_p_alpha, out->mach);
  known.body_axes_damping_rates = db.damping_rates == dynamics::DampingRates::kBodyAxes;
  MomentUnknowns unknowns;
  unknowns.magnus_moment = std::abs(moment_spin.nu) * out->arc_m > o.min_roll_for_magnus_rad;
  // u = lambda_F, omega_F, lambda_S, omega_S, C_D, C_N_alpha, nu (the external one at
  // mid-arc). The arms' share of the solve's nu is a function of omega_F and omega_S,
  // not a number beside them: it moves with them in the propagation (held fixed, with
  // variance 0, it made the sigmas of C_m_alpha and S_g 9-17 times too large).
  Eigen::Matrix<double, 7, 1> u;
  u << tri.fast.damping_per_m, omega_f, tri.slow.damping_per_m, omega_s, decay.c_drag,
      out->c_n_alpha.value, spin_estimate.nu_mean;
  Eigen::Matrix<double, 7, 7> cov_u = Eigen::Matrix<double, 7, 7>::Zero();
  const int idx[4] = {kLambdaFast, kOmegaFast, kLambdaSlow, kOmegaSlow};
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) cov_u(a, b) = tri.covariance(idx[a], idx[b]);
  cov_u(4, 4) = std::pow(out->c_drag.sigma, 2);
  cov_u(5, 5) = swerve_fitted ? std::pow(out->c_n_alpha.sigma, 2) : 0.0;
  cov_u(6, 6) = w_arms < 1.0 ? moment_spin.external_var : 0.0;
  // McCoy's S_d takes his rates per p D/V: ours are per p D/(kV).
  const double k_rate = db.RateDivisor();
  const double kx2_inv = mass * d * d / model.body.properties.ixx_kg_m2;
  const double ky2_inv = mass * d * d / model.body.properties.iyy_kg_m2;
  using Outputs = Eigen::Matrix<double, 6, 1>;
  auto solve = [&](const Eigen::Matrix<double, 7, 1>& v, Outputs* y) {
    EpicyclicCoefficients k = known, c;
    k.c_drag = v[4];
    k.c_n_alpha = v[5];
    const double spin = w_arms * (v[1] + v[3]) / ix_over_i + (1 - w_arms) * v[6];
    if (!EstimateMomentCoefficients(body, k, spin, {v[0], v[1]}, {v[2], v[3]}, unknowns, &c))
      return false;
    const double p_gyro = ix_over_i * spin;
    const double m_static = rho * area * d * c.c_m_alpha / (2 * body.iyy_kg_m2);
    const double s_g = p_gyro * p_gyro / (4 * m_static);
    const double c_l_a = v[5] - v[4];
    const double s_d = 2 * (c_l_a + kx2_inv * c.c_n_p_alpha / k_rate) /
                       (c_l_a - v[4] - ky2_inv * c.c_mq_alpha_dot / k_rate);
    *y << c.c_m_alpha, c.c_mq_alpha_dot, c.c_n_p_alpha, s_g, s_d, s_d * (2 - s_d) - 1 / s_g;
    return true;
  };
  Outputs y0;
  const bool spin_known = out->spin_source != SpinSource::kNone;
  if (out->epicyclic && spin_known && solve(u, &y0)) {
    Eigen::Matrix<double, 6, 7> jac = Eigen::Matrix<double, 6, 7>::Zero();
    for (int j = 0; j < 7; ++j) {
      const double h = 1e-6 * std::max(std::abs(u[j]), 1e-3);
      Eigen::Matrix<double, 7, 1> up = u, dn = u;
      up[j] += h;
      dn[j] -= h;
      Outputs yp, yn;
      if (solve(up, &yp) && solve(dn, &yn)) jac.col(j) = (yp - yn) / (2 * h);
    }
    const Eigen::Matrix<double, 6, 6> cov_y = jac * cov_u * jac.transpose();
    auto sigma = [&](int i) { return std::sqrt(std::max(0.0, cov_y(i, i))); };
    out->c_m_alpha = {y0[0], sigma(0), ""};
    out->c_mq_alpha_dot = {y0[1], sigma(1), ""};
    if (unknowns.magnus_moment) {
      out->c_n_p_alpha = {y0[2], sigma(2), ""};
    } else {
      out->c_n_p_alpha.note = "not determined: too little roll over the arc for the Magnus moment";
    }
    out->gyroscopic_stability = {y0[3], sigma(3), ""};
    if (!swerve_fitted || !unknowns.magnus_moment) {
      const char* why = !swerve_fitted ? "not determined: C_N_alpha held (no swerve fit)"
                                       : "not determined: the Magnus moment is not";
      out->dynamic_stability.note = out->dynamic_margin.note = why;
    } else {
      out->dynamic_stability = {y0[4], sigma(4), ""};
      out->dynamic_margin = {y0[5], sigma(5), ""};
    }
  } else {
    const char* why = !out->epicyclic ? "not determined: no epicyclic motion"
                      : !spin_known   ? "not determined: the spin is not"
                                      : "not determined: the arms give a singular system";
    out->c_m_alpha.note = out->c_mq_alpha_dot.note = out->c_n_p_alpha.note = why;
    out->gyroscopic_stability.note = out->dynamic_stability.note = out->dynamic_margin.note = why;
  }
}

}  // namespace aerofit::estimation

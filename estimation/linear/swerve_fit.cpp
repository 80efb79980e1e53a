// Step 4 of a shot's reduction: the swerve, C_L_alpha from the lateral positions, with
// the arms' covariance propagated into its sigma.
#include <algorithm>
#include <cmath>
#include <limits>

#include "estimation/linear/linear_steps.hpp"

namespace aerofit::estimation {
namespace {

// The stations that measure both y and z (rows), and what the swerve's design reads
// of them.
struct SwerveDesign {
  const std::vector<StationMeasurement>& st;
  const std::vector<AttitudeSample>& att;
  std::vector<int> rows;
  double t0_s = 0.0;
  double g = 0.0;
};

// The swerve fit for the arms `t`: k_L and its variance from the lateral positions
// alone (the arms held); false where the design is rank-deficient. Where `lateral`
// is given, the fitted k_L, a, b, c go there and the positions' RMS to
// `position_rms_m`.
bool SolveSwerve(const SwerveDesign& design, const TricyclicResult& t, double k_l, double* k_l_out,
                 double* var_out, Eigen::Matrix<double, 7, 1>* lateral, double* position_rms_m) {
  const auto& st = design.st;
  const auto& rows = design.rows;
  const double g = design.g;
  bool solved = false;
  for (int iteration = 0; iteration < 3; ++iteration) {
    const Complex e_f = t.fast.Exponent(), e_s = t.slow.Exponent();
    const Complex kf = YawArm(t.k_fast, e_f, k_l), ks = YawArm(t.k_slow, e_s, k_l);
    Eigen::MatrixXd a(2 * rows.size(), 7);
    Eigen::VectorXd b(2 * rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& m = st[rows[i]];
      const double s = design.att[rows[i]].s_m - t.s0_m;
      const double tau = m.t_s - design.t0_s;
      const Complex swerve =
          -(kf * std::exp(e_f * s) / (e_f * e_f) + ks * std::exp(e_s * s) / (e_s * e_s));
      const double w = 1.0 / m.sigma[kRangeY];
      // y + i z = k_L swerve + a + b s + c s^2 + i g tau^2 / 2
      const Complex basis[3] = {1.0, s, s * s};
      a(2 * i, 0) = swerve.real() * w;
      a(2 * i + 1, 0) = swerve.imag() * w;
      for (int j = 0; j < 3; ++j) {
        a(2 * i, 1 + 2 * j) = basis[j].real() * w;
        a(2 * i, 2 + 2 * j) = 0.0;
        a(2 * i + 1, 1 + 2 * j) = 0.0;
        a(2 * i + 1, 2 + 2 * j) = basis[j].real() * w;
      }
      b[2 * i] = m.value[kRangeY] * w;
      b[2 * i + 1] = (m.value[kRangeZ] - 0.5 * g * tau * tau) * w;
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
    if (qr.rank() < 7) break;
    const Eigen::Matrix<double, 7, 1> x = qr.solve(b);
    const Eigen::VectorXd res = a * x - b;
    const double s2 = res.squaredNorm() / std::max<Eigen::Index>(1, a.rows() - 7);
    const Eigen::MatrixXd cov = (a.transpose() * a).inverse() * s2;
    if (lateral) {
      *lateral = x;
      double pos_sq = 0;
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const double w = st[rows[i]].sigma[kRangeY];
        pos_sq += (res[2 * i] * res[2 * i] + res[2 * i + 1] * res[2 * i + 1]) * w * w;
      }
      *position_rms_m = std::sqrt(pos_sq / (2 * rows.size()));
    }
    k_l = x[0];
    *var_out = cov(0, 0);
    solved = true;
  }
  *k_l_out = k_l;
  return solved;
}

// The arms are estimates too: the swerve's amplitude goes as K / lambda^2, so
// their covariance (the tricyclic fit's) enters k_L to first order, J C J^T by
// central differences. Held fixed, the sigma of C_N_alpha covered 38 % of the
// scatter over 50 seeds of a shell (RMS z 1.8). Each moved fit starts from `k_l`.
double ArmsVariance(const SwerveDesign& design, const TricyclicResult& tri, double k_l) {
  const int kArmParameters[8] = {kReKFast,    kImKFast,   kReKSlow,    kImKSlow,
                                 kLambdaFast, kOmegaFast, kLambdaSlow, kOmegaSlow};
  Eigen::Matrix<double, 1, 8> jac = Eigen::Matrix<double, 1, 8>::Zero();
  for (int j = 0; j < 8; ++j) {
    auto moved = [&](double step) {
      TricyclicResult t = tri;
      switch (kArmParameters[j]) {
        case kReKFast:
          t.k_fast += step;
          break;
        case kImKFast:
          t.k_fast += Complex(0, step);
          break;
        case kReKSlow:
          t.k_slow += step;
          break;
        case kImKSlow:
          t.k_slow += Complex(0, step);
          break;
        case kLambdaFast:
          t.fast.damping_per_m += step;
          break;
        case kOmegaFast:
          t.fast.turning_rate_rad_per_m += step;
          break;
        case kLambdaSlow:
          t.slow.damping_per_m += step;
          break;
        default:
          t.slow.turning_rate_rad_per_m += step;
          break;
      }
      double k = 0, v = 0;
      return SolveSwerve(design, t, k_l, &k, &v, nullptr, nullptr) ? k : std::nan("");
    };
    const double h =
        1e-4 * std::max(std::sqrt(tri.covariance(kArmParameters[j], kArmParameters[j])), 1e-12);
    const double up = moved(h), dn = moved(-h);
    if (std::isfinite(up) && std::isfinite(dn)) jac[j] = (up - dn) / (2 * h);
  }
  Eigen::Matrix<double, 8, 8> c_arms;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) c_arms(i, j) = tri.covariance(kArmParameters[i], kArmParameters[j]);
  return (jac * c_arms * jac.transpose())(0, 0);
}

// k_L from the lateral positions (at least 8 stations with y and z), with the
// variances the positions and the arms give it; `solved` false where the design is
// rank-deficient or too small.
struct SwerveGain {
  bool solved = false;
  double k_l = 0.0, var_k_l = 0.0, var_arms = 0.0;
};

SwerveGain FitSwerveGain(const std::vector<StationMeasurement>& st,
                         const std::vector<AttitudeSample>& att, const TricyclicResult& tri,
                         double t0_s, double g, double k_l_start, SwerveFit* fit,
                         LinearReduction* out) {
  SwerveDesign design{st, att, {}, t0_s, g};
  for (std::size_t k = 0; k < st.size(); ++k)
    if (st[k].present[kRangeY] && st[k].present[kRangeZ])
      design.rows.push_back(static_cast<int>(k));
  SwerveGain gain;
  double k_l = k_l_start, var_k_l = 0;
  if (design.rows.size() >= 8 &&
      SolveSwerve(design, tri, k_l, &k_l, &var_k_l, &fit->lateral, &out->position_rms_m)) {
    gain.var_arms = ArmsVariance(design, tri, k_l);
    gain.solved = true;
  }
  gain.k_l = k_l;
  gain.var_k_l = var_k_l;
  return gain;
}

}  // namespace

SwerveFit FitSwerve(const ShotMeasurements& shot, const ShotConstants& constants,
                    const VelocityDecay& decay, const std::vector<AttitudeSample>& att,
                    LinearReduction* out) {
  const auto& db = shot.model.aero;
  const double rho = constants.density_kg_m3, area = constants.area_m2, mass = constants.mass_kg;
  SwerveFit fit;
  double& c_l_alpha = fit.c_l_alpha;
  c_l_alpha = SlopeAtZero(db.c_n_t, out->mach) - ValueAtZero(db.c_a_t, out->mach);
  fit.g_m_s2 = shot.model.gravity.g_m_s2;
  const SwerveGain gain = FitSwerveGain(shot.stations, att, out->tricyclic, out->t0_s, fit.g_m_s2,
                                        rho * area * c_l_alpha / (2 * mass), &fit, out);
  if (gain.solved) {
    c_l_alpha = 2 * mass * gain.k_l / (rho * area);
    fit.c_l_alpha_sigma =
        2 * mass * std::sqrt(gain.var_k_l + std::max(0.0, gain.var_arms)) / (rho * area);
    fit.fitted = out->epicyclic;
  }
  if (fit.fitted) {
    out->c_n_alpha = {c_l_alpha + decay.c_drag, std::hypot(fit.c_l_alpha_sigma, out->c_drag.sigma),
                      "from the swerve"};
  } else {
    c_l_alpha = SlopeAtZero(db.c_n_t, out->mach) - decay.c_drag;
    out->c_n_alpha = {c_l_alpha + decay.c_drag, std::numeric_limits<double>::quiet_NaN(),
                      "held at the database's value (no swerve fit)"};
    out->c_n_alpha.held = true;
  }
  return fit;
}

}  // namespace aerofit::estimation

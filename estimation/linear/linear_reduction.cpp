#include "aerofit/estimation/linear/linear_reduction.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "aerofit/dynamics/rotation.hpp"
#include "estimation/toolkit/angle_wrap.hpp"

namespace aerofit::estimation {
namespace {

const Complex kI(0.0, 1.0);

// x(t) = x0 + ln(1 + k V0 tau) / k with k = rho S C_D / (2m): constant drag, no
// gravity along the range.
struct DragResidual {
  double tau_s, x_m, sigma_m, k_per_cd;

  template <typename T>
  bool operator()(const T* const p, T* r) const {  // p = x0, V0, C_D
    const T k = T(k_per_cd) * p[2];
    const T kv = k * p[1] * tau_s;
    // ln(1 + kv)/k -> V0 tau as k -> 0, written to keep the derivative finite.
    const T dist = abs(kv) < T(1e-9) ? p[1] * tau_s * (T(1) - kv / T(2)) : log(T(1) + kv) / k;
    r[0] = (p[0] + dist - x_m) / sigma_m;
    return true;
  }
};

// phi(s) = phi0 + nu0 (exp(c s) - 1)/c: the spin per metre decays (or grows) with
// exponent c = K_lp + k_a.
struct RollResidual {
  double s_m, phi_rad, sigma_rad;

  template <typename T>
  bool operator()(const T* const p, T* r) const {  // p = phi0, nu0, c
    const T cs = p[2] * s_m;
    const T grow =
        abs(cs) < T(1e-6) ? T(s_m) * (T(1) + cs / T(2) + cs * cs / T(6)) : (exp(cs) - T(1)) / p[2];
    r[0] = (p[0] + p[1] * grow - phi_rad) / sigma_rad;
    return true;
  }
};

ceres::Solver::Options QuietOptions() {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 100;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  so.logging_type = ceres::SILENT;
  return so;
}

// The covariance of a small problem's single parameter block, scaled by the reduced
// chi-square (sigmas nominal). Empty when singular.
Eigen::MatrixXd SmallCovariance(ceres::Problem* problem, int n, double* chi2, int* dof) {
  double cost = 0;
  ceres::CRSMatrix crs;
  *chi2 = 0;
  *dof = 0;
  // A failed evaluation (a non-finite residual: a corrupt station) has no covariance.
  if (!problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, &crs) ||
      crs.num_rows == 0 || crs.num_cols != n || !std::isfinite(cost))
    return {};
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int row = 0; row < crs.num_rows; ++row)
    for (int k = crs.rows[row]; k < crs.rows[row + 1]; ++k) j(row, crs.cols[k]) = crs.values[k];
  if (!j.allFinite()) return {};
  *chi2 = 2 * cost;
  *dof = crs.num_rows - n;
  const Eigen::MatrixXd info = j.transpose() * j;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(info);
  if (*dof <= 0 || !lu.isInvertible()) return {};
  return lu.inverse() * (*chi2 / *dof);
}

// The slope of a curve at small alpha_T (C_N_T = slope alpha_T), numerically.
double SlopeAtZero(const dynamics::Curve<double>& c, double mach) {
  const double h = 1e-4;
  const dynamics::CurvePoint<double> plus{h, 0.0, h, mach}, zero{0.0, 0.0, 0.0, mach};
  return (c.Evaluate(plus) - c.Evaluate(zero)) / h;
}

double ValueAtZero(const dynamics::Curve<double>& c, double mach) {
  return c.Evaluate(dynamics::CurvePoint<double>{0.0, 0.0, 0.0, mach});
}

}  // namespace

const char* SpinSourceName(SpinSource s) {
  switch (s) {
    case SpinSource::kRoll:
      return "roll";
    case SpinSource::kTwist:
      return "twist";
    case SpinSource::kP0:
      return "p0";
    case SpinSource::kArms:
      return "arms";
    default:
      return "none";
  }
}

const char* SpinCheckName(SpinCheck c) {
  switch (c) {
    case SpinCheck::kArmsSameWayOnStableBody:
      return "arms_same_way_stable";
    case SpinCheck::kArmsContradictSpin:
      return "arms_contradict_spin";
    case SpinCheck::kRollContradictsTwist:
      return "roll_contradicts_twist";
    default:
      return "ok";
  }
}

LinearReduction ReduceShot(const ShotMeasurements& shot, const LinearReductionOptions& o) {
  LinearReduction out;
  out.shot = shot.id;
  const auto& st = shot.stations;
  const auto& model = shot.model;
  const auto& db = model.aero;
  if (db.static_model != dynamics::StaticModel::kAxisymmetric) {
    out.notes.push_back("linear theory needs an axisymmetric database");
    return out;
  }
  int with_x = 0;
  double mean_z = 0.0;
  int with_z = 0;
  for (const auto& m : st) {
    with_x += m.present[kRangeX] ? 1 : 0;
    if (m.present[kRangeZ]) {
      mean_z += m.value[kRangeZ];
      ++with_z;
    }
  }
  if (with_x < 4) {
    out.notes.push_back("fewer than 4 stations measure x: no velocity decay");
    return out;
  }
  mean_z = with_z ? mean_z / with_z : 0.0;
  const auto air = model.atmosphere.Evaluate(-mean_z);
  const double rho = air.density_kg_m3 * (model.scale_density ? model.density_scale : 1.0);
  out.density_kg_m3 = rho;
  const double mass = model.body.properties.mass_kg;
  const double area = db.reference_area_m2, d = db.reference_length_m;
  const double k_per_cd = rho * area / (2 * mass);
  out.t0_s = st.front().t_s;

  // 1. Velocity decay: x(t), started from a quadratic.
  double p_drag[3];
  {
    Eigen::MatrixXd a(with_x, 3);
    Eigen::VectorXd b(with_x);
    int r = 0;
    for (const auto& m : st)
      if (m.present[kRangeX]) {
        const double tau = m.t_s - out.t0_s;
        a.row(r) << 1.0, tau, tau * tau;
        b[r++] = m.value[kRangeX];
      }
    const Eigen::Vector3d c = a.colPivHouseholderQr().solve(b);
    p_drag[0] = c[0];
    p_drag[1] = c[1];
    p_drag[2] = c[1] > 0 ? std::max(0.0, -2 * c[2] / (c[1] * c[1] * k_per_cd)) : 0.0;
  }
  ceres::Problem drag_problem;
  for (const auto& m : st)
    if (m.present[kRangeX])
      drag_problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<DragResidual, 1, 3>(
              new DragResidual{m.t_s - out.t0_s, m.value[kRangeX], m.sigma[kRangeX], k_per_cd}),
          nullptr, p_drag);
  ceres::Solver::Summary summary;
  ceres::Solve(QuietOptions(), &drag_problem, &summary);
  double chi2 = 0;
  int dof = 0;
  const Eigen::MatrixXd drag_cov = SmallCovariance(&drag_problem, 3, &chi2, &dof);
  if (!summary.IsSolutionUsable() || drag_cov.size() == 0 || !(p_drag[1] > 0)) {
    out.notes.push_back("the velocity-decay fit failed: " + summary.message);
    return out;
  }
  out.x0_m = p_drag[0];
  out.speed_m_s = {p_drag[1], std::sqrt(drag_cov(1, 1)), ""};
  out.c_drag = {p_drag[2], std::sqrt(drag_cov(2, 2)), ""};
  out.mach = p_drag[1] / air.speed_of_sound_m_s;
  const double k_drag = k_per_cd * p_drag[2];
  auto distance = [&](double t) {  // s(t) from the first station's x
    const double kv = k_drag * p_drag[1] * (t - out.t0_s);
    return std::abs(kv) < 1e-12 ? p_drag[1] * (t - out.t0_s) : std::log1p(kv) / k_drag;
  };
  auto speed_at = [&](double s) { return p_drag[1] * std::exp(-k_drag * s); };

  // 2. Attitude: the tricyclic fit in s. psi unwrapped into one continuous trace.
  std::vector<AttitudeSample> att;
  double angle_sigma = 0.0;
  {
    double prev_psi = 0.0;
    bool first = true;
    for (const auto& m : st) {
      AttitudeSample a;
      a.s_m = distance(m.t_s);
      a.has_theta = m.present[kRangeTheta];
      a.has_psi = m.present[kRangePsi];
      a.theta_rad = m.value[kRangeTheta];
      a.sigma_theta_rad = a.has_theta ? m.sigma[kRangeTheta] : 1.0;
      a.sigma_psi_rad = a.has_psi ? m.sigma[kRangePsi] : 1.0;
      if (a.has_psi) {
        double v = m.value[kRangePsi];
        v = first ? WrappedAngleDifference(v) : prev_psi + WrappedAngleDifference(v - prev_psi);
        a.psi_rad = prev_psi = v;
        first = false;
      }
      if (a.has_theta) angle_sigma = std::max(angle_sigma, a.sigma_theta_rad);
      att.push_back(a);
    }
  }
  out.arc_m = att.back().s_m - att.front().s_m;
  out.tricyclic = FitTricyclic(att, o.tricyclic);
  const TricyclicResult& tri = out.tricyclic;
  out.ok = true;
  if (!tri.ok) {
    out.notes.push_back("no tricyclic fit: " + tri.why);
    return out;
  }
  const double arm_max = std::max(std::abs(tri.k_fast), std::abs(tri.k_slow));
  out.epicyclic = arm_max > o.min_arm_to_noise * angle_sigma;
  if (!out.epicyclic) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "no epicyclic motion: the arms (%.3g deg) are below %.3g times the angle noise "
                  "(%.3g deg); moment coefficients not determined",
                  arm_max * 180 / M_PI, o.min_arm_to_noise, angle_sigma * 180 / M_PI);
    out.notes.push_back(line);
  }

  // A growing arm (McCoy's dynamic instability: 1/S_g > S_d (2 - S_d)) is what the
  // data show before any coefficient says so: named where its growth is 3 sigma.
  if (out.epicyclic)
    for (const auto& [name, lambda, index] :
         {std::tuple{"fast", tri.fast.damping_per_m, kLambdaFast},
          std::tuple{"slow", tri.slow.damping_per_m, kLambdaSlow}})
      if (lambda > 3 * tri.Sigma(index)) {
        char line[200];
        std::snprintf(line, sizeof line,
                      "the %s arm grows (lambda %.3g +- %.2g per m): dynamically unstable over "
                      "this arc",
                      name, lambda, tri.Sigma(index));
        out.notes.push_back(line);
      }

  // 3. Spin: from the roll where phi is measured, else from the twist or a stated p0,
  // else from the arms (docs/linear-theory.md, "Spin"). nu = p/V changes along the
  // arc (p decays by C_lp, V by drag: d ln nu/ds = k_a + C_lp/roll_gain), and the
  // arms and the velocity decay average over the arc, so the moment coefficients
  // are solved with nu at the arc's mid-point; the first station's p is reported too.
  const double ix_over_i = model.body.properties.ixx_kg_m2 / model.body.properties.iyy_kg_m2;
  const double omega_f = tri.fast.turning_rate_rad_per_m, omega_s = tri.slow.turning_rate_rad_per_m;
  const double nu_arms = (omega_f + omega_s) / ix_over_i;  // P = phi'_F + phi'_S = (I_x/I) nu
  const double nu_arms_sigma =
      std::sqrt(tri.covariance(kOmegaFast, kOmegaFast) + tri.covariance(kOmegaSlow, kOmegaSlow) +
                2 * tri.covariance(kOmegaFast, kOmegaSlow)) /
      ix_over_i;
  // phi'_F phi'_S = M (M = kappa_m C_m_alpha, < 0 statically stable): on a statically
  // stable body the arms turn opposite ways; both the same way there is a fit that
  // took noise for an arm.
  const bool arms_suspect =
      out.epicyclic && omega_f * omega_s > 0.0 && SlopeAtZero(db.c_m0_t, out.mach) < 0.0;
  const GivenSpin& given = shot.spin;
  const double v0 = p_drag[1];
  const double nu_given = given.Given() ? given.P0(v0) / v0 : 0.0;
  double nu_given_sigma = std::abs(nu_given) * given.sigma_fraction;
  if (given.source == GivenSpin::Source::kP0)  // p0 / V0: the speed's sigma too
    nu_given_sigma = std::hypot(nu_given_sigma, nu_given * out.speed_m_s.sigma / v0);
  const double k_a = k_per_cd * p_drag[2];
  const double roll_gain =
      2 * db.RateDivisor() * model.body.properties.ixx_kg_m2 / (rho * area * d * d);
  const double nu_growth_db = k_a + ValueAtZero(db.c_lp, out.mach) / roll_gain;
  const double s_mid = 0.5 * out.arc_m;
  // nu at the first station, at mid-arc and its mean over the arc, with sigmas.
  double nu0 = 0.0, nu0_sigma = 0.0, nu_mid = 0.0, nu_mid_sigma = 0.0;
  double nu_mean = 0.0, nu_mean_sigma = 0.0;
  double phi0 = 0.0;
  bool roll_measured = false;
  int with_phi = 0;
  for (const auto& m : st) with_phi += m.present[kRangePhi] ? 1 : 0;
  if (arms_suspect) {
    char line[300];
    std::snprintf(line, sizeof line,
                  "the arms turn the same way (%.4g and %.4g rad/m) on a body the database makes "
                  "statically stable (C_m_alpha < 0): the spin they imply (%.4g rad/s) is not "
                  "the body's and is not used",
                  omega_f, omega_s, nu_arms * v0);
    out.notes.push_back(line);
    out.spin_check = SpinCheck::kArmsSameWayOnStableBody;
  }
  if (with_phi >= 4) {
    std::vector<std::pair<double, double>> trace;  // (s, unwrapped phi)
    // The rate that predicts the next station's roll, to unwrap a fast roll.
    const double nu_predict = given.Given() ? nu_given : (arms_suspect ? 0.0 : nu_arms);
    const bool fast_roll =
        std::abs(nu_predict) * (out.arc_m / std::max(1, with_phi - 1)) > M_PI / 2;
    for (std::size_t k = 0; k < st.size(); ++k) {
      if (!st[k].present[kRangePhi]) continue;
      const double s = att[k].s_m;
      double v = st[k].value[kRangePhi];
      if (trace.empty()) {
        v = WrappedAngleDifference(v);
      } else {
        const double predicted =
            trace.back().second + (fast_roll ? nu_predict * (s - trace.back().first) : 0.0);
        v = predicted + WrappedAngleDifference(v - predicted);
      }
      trace.push_back({s, v});
    }
    const double s_first = trace.front().first;
    Eigen::MatrixXd a(trace.size(), 3);
    Eigen::VectorXd b(trace.size());
    for (std::size_t k = 0; k < trace.size(); ++k) {
      const double s = trace[k].first - s_first;
      a.row(k) << 1.0, s, s * s;
      b[k] = trace[k].second;
    }
    const Eigen::Vector3d c = a.colPivHouseholderQr().solve(b);
    double pr[3] = {c[0], c[1], std::abs(c[1]) > 0 ? 2 * c[2] / c[1] : 0.0};
    if (pr[2] == 0.0) pr[2] = 1e-9;
    ceres::Problem roll_problem;
    std::size_t i = 0;
    for (std::size_t k = 0; k < st.size(); ++k) {
      if (!st[k].present[kRangePhi]) continue;
      roll_problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<RollResidual, 1, 3>(
              new RollResidual{trace[i].first - s_first, trace[i].second, st[k].sigma[kRangePhi]}),
          nullptr, pr);
      ++i;
    }
    ceres::Solve(QuietOptions(), &roll_problem, &summary);
    const Eigen::MatrixXd roll_cov = SmallCovariance(&roll_problem, 3, &chi2, &dof);
    if (summary.IsSolutionUsable() && roll_cov.size() > 0) {
      // nu(s) = pr1 exp(pr2 (s - s_first)), at the first station and at mid-arc, each
      // with its sigma from the roll fit's covariance.
      auto nu_at = [&](double s, Eigen::Vector3d* j) {
        const double value = pr[1] * std::exp(pr[2] * (s - s_first));
        *j = Eigen::Vector3d(0.0, value / pr[1], value * (s - s_first));
        return value;
      };
      auto sigma_of = [&](const Eigen::Vector3d& j) {
        return std::sqrt(std::max(0.0, j.dot(roll_cov * j)));
      };
      Eigen::Vector3d j;
      nu0 = nu_at(0.0, &j);
      nu0_sigma = sigma_of(j);
      nu_mid = nu_at(s_mid, &j);
      nu_mid_sigma = sigma_of(j);
      // The arc's mean (the arms average over the arc), by the trapezoidal rule.
      Eigen::Vector3d j_mean = Eigen::Vector3d::Zero();
      nu_mean = 0.0;
      const int n = 40;
      for (int k = 0; k <= n; ++k) {
        const double w = (k == 0 || k == n) ? 0.5 / n : 1.0 / n;
        nu_mean += w * nu_at(out.arc_m * k / n, &j);
        j_mean += w * j;
      }
      nu_mean_sigma = sigma_of(j_mean);
      out.spin_decay_per_m = {pr[2], std::sqrt(roll_cov(2, 2)), ""};
      out.c_lp = {(pr[2] - k_a) * roll_gain,
                  std::sqrt(roll_cov(2, 2) + std::pow(k_per_cd * out.c_drag.sigma, 2)) * roll_gain,
                  ""};
      phi0 = pr[0] + pr[1] * std::expm1(-pr[2] * s_first) / pr[2];  // at s = 0
      roll_measured = true;
      out.spin_source = SpinSource::kRoll;
      if (given.Given() &&
          (nu0 * nu_given <= 0.0 ||
           std::abs(nu0 - nu_given) >
               std::max(3 * std::hypot(nu0_sigma, nu_given_sigma), 0.05 * std::abs(nu_given)))) {
        char line[300];
        std::snprintf(line, sizeof line,
                      "the measured roll (p %.5g rad/s at the first station) contradicts the %s "
                      "(%.5g rad/s); the roll's spin is used",
                      nu0 * v0, given.source == GivenSpin::Source::kTwist ? "twist" : "stated p0",
                      nu_given * v0);
        out.notes.push_back(line);
        if (out.spin_check == SpinCheck::kOk) out.spin_check = SpinCheck::kRollContradictsTwist;
      }
    } else {
      out.notes.push_back("the roll fit failed");
    }
  } else {
    out.c_lp.note = "not determined: roll not measured";
  }
  if (!roll_measured) {
    if (given.Given()) {
      nu0 = nu_given;
      nu0_sigma = nu_given_sigma;
      out.spin_source =
          given.source == GivenSpin::Source::kTwist ? SpinSource::kTwist : SpinSource::kP0;
      out.notes.push_back(std::string("roll not measured: the spin is the ") +
                          (given.source == GivenSpin::Source::kTwist ? "twist's" : "stated p0's") +
                          ", carried to mid-arc with the database's C_lp");
    } else if (!arms_suspect) {
      // The arms see the arc's mean spin: nu_arms is the mid-point's.
      nu0 = nu_arms * std::exp(-nu_growth_db * s_mid);
      nu0_sigma = std::abs(nu_arms_sigma * std::exp(-nu_growth_db * s_mid));
      out.spin_source = SpinSource::kArms;
      out.notes.push_back("roll not measured: the spin is taken from the arms (P = (I_x/I) nu)");
    } else {
      out.notes.push_back(
          "roll not measured and no twist or p0 given: the spin, and with it the moment "
          "coefficients, not determined");
    }
    if (out.spin_source == SpinSource::kArms) {
      nu_mid = nu_mean = nu_arms;
      nu_mid_sigma = nu_mean_sigma = nu_arms_sigma;
    } else {
      nu_mid = nu0 * std::exp(nu_growth_db * s_mid);
      nu_mid_sigma = nu0_sigma * std::exp(nu_growth_db * s_mid);
      const double g_l = nu_growth_db * out.arc_m;  // mean of exp(g s) over the arc
      const double mean_factor = std::abs(g_l) < 1e-9 ? 1.0 : std::expm1(g_l) / g_l;
      nu_mean = nu0 * mean_factor;
      nu_mean_sigma = nu0_sigma * mean_factor;
    }
  }
  // The arms' own spin against the external one (the roll's, the twist's or p0's),
  // both as the arc's mean p/V.
  if (out.epicyclic && !arms_suspect && out.spin_source != SpinSource::kArms &&
      out.spin_source != SpinSource::kNone &&
      std::abs(nu_arms - nu_mean) >
          std::max(3 * std::hypot(nu_arms_sigma, nu_mean_sigma), 0.1 * std::abs(nu_mean))) {
    char line[300];
    std::snprintf(line, sizeof line,
                  "the spin the arms imply (p/V %.5g rad/m over the arc) contradicts the %s's "
                  "(%.5g rad/m)",
                  nu_arms, SpinSourceName(out.spin_source), nu_mean);
    out.notes.push_back(line);
    if (out.spin_check == SpinCheck::kOk) out.spin_check = SpinCheck::kArmsContradictSpin;
  }
  out.mid_speed_m_s = speed_at(s_mid);
  out.mid_mach = out.mid_speed_m_s / air.speed_of_sound_m_s;
  if (out.spin_source != SpinSource::kNone) {
    out.spin_rad_s = {nu0 * v0, std::abs(nu0_sigma * v0), ""};
    out.mid_spin_rad_s = {nu_mid * out.mid_speed_m_s, std::abs(nu_mid_sigma * out.mid_speed_m_s),
                          ""};
  } else {
    out.spin_rad_s.note = out.mid_spin_rad_s.note = "not determined: see the notes";
  }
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
  const bool external =
      out.spin_source != SpinSource::kArms && out.spin_source != SpinSource::kNone;
  const bool arms_usable = out.epicyclic && !arms_suspect && nu_arms_sigma > 0;
  const double p_external = ix_over_i * nu_mean;
  const bool gyroscopic = p_external * p_external > kGyroscopic * std::abs(omega_f * omega_s);
  const double external_var = nu_mean_sigma * nu_mean_sigma;
  const double w_arms = arms_usable && (!external || gyroscopic) ? 1.0 : 0.0;
  const double nu = w_arms * nu_arms + (1 - w_arms) * nu_mean;  // the moment coefficients' spin

  // 4. Swerve: C_L_alpha from the lateral positions.
  double c_l_alpha = SlopeAtZero(db.c_n_t, out.mach) - ValueAtZero(db.c_a_t, out.mach);
  double c_l_alpha_sigma = 0.0;
  bool swerve_fitted = false;
  const double g = model.gravity.g_m_s2;
  Eigen::Matrix<double, 7, 1> lateral = Eigen::Matrix<double, 7, 1>::Zero();  // k_L, a, b, c
  auto yaw_arm = [&](Complex k_axis, Complex e, double k_l) { return k_axis / (1.0 + k_l / e); };
  {
    std::vector<int> rows;
    for (std::size_t k = 0; k < st.size(); ++k)
      if (st[k].present[kRangeY] && st[k].present[kRangeZ]) rows.push_back(static_cast<int>(k));
    // The swerve fit for the arms `t`: k_L and its variance from the lateral positions
    // alone (the arms held); false where the design is rank-deficient.
    auto solve_swerve = [&](const TricyclicResult& t, double k_l, bool record, double* k_l_out,
                            double* var_out) {
      bool solved = false;
      for (int iteration = 0; iteration < 3; ++iteration) {
        const Complex e_f = t.fast.Exponent(), e_s = t.slow.Exponent();
        const Complex kf = yaw_arm(t.k_fast, e_f, k_l), ks = yaw_arm(t.k_slow, e_s, k_l);
        Eigen::MatrixXd a(2 * rows.size(), 7);
        Eigen::VectorXd b(2 * rows.size());
        for (std::size_t i = 0; i < rows.size(); ++i) {
          const auto& m = st[rows[i]];
          const double s = att[rows[i]].s_m - t.s0_m;
          const double tau = m.t_s - out.t0_s;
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
        if (record) {
          lateral = x;
          double pos_sq = 0;
          for (std::size_t i = 0; i < rows.size(); ++i) {
            const double w = st[rows[i]].sigma[kRangeY];
            pos_sq += (res[2 * i] * res[2 * i] + res[2 * i + 1] * res[2 * i + 1]) * w * w;
          }
          out.position_rms_m = std::sqrt(pos_sq / (2 * rows.size()));
        }
        k_l = x[0];
        *var_out = cov(0, 0);
        solved = true;
      }
      *k_l_out = k_l;
      return solved;
    };
    double k_l = rho * area * c_l_alpha / (2 * mass), var_k_l = 0;
    if (rows.size() >= 8 && solve_swerve(tri, k_l, true, &k_l, &var_k_l)) {
      // The arms are estimates too: the swerve's amplitude goes as K / lambda^2, so
      // their covariance (the tricyclic fit's) enters k_L to first order, J C J^T by
      // central differences. Held fixed, the sigma of C_N_alpha covered 38 % of the
      // scatter over 50 seeds of a shell (RMS z 1.8).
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
          return solve_swerve(t, k_l, false, &k, &v) ? k : std::nan("");
        };
        const double h =
            1e-4 * std::max(std::sqrt(tri.covariance(kArmParameters[j], kArmParameters[j])), 1e-12);
        const double up = moved(h), dn = moved(-h);
        if (std::isfinite(up) && std::isfinite(dn)) jac[j] = (up - dn) / (2 * h);
      }
      Eigen::Matrix<double, 8, 8> c_arms;
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j)
          c_arms(i, j) = tri.covariance(kArmParameters[i], kArmParameters[j]);
      const double var_arms = (jac * c_arms * jac.transpose())(0, 0);
      c_l_alpha = 2 * mass * k_l / (rho * area);
      c_l_alpha_sigma = 2 * mass * std::sqrt(var_k_l + std::max(0.0, var_arms)) / (rho * area);
      swerve_fitted = out.epicyclic;
    }
  }
  if (swerve_fitted) {
    out.c_n_alpha = {c_l_alpha + p_drag[2], std::hypot(c_l_alpha_sigma, out.c_drag.sigma),
                     "from the swerve"};
  } else {
    c_l_alpha = SlopeAtZero(db.c_n_t, out.mach) - p_drag[2];
    out.c_n_alpha = {c_l_alpha + p_drag[2], std::numeric_limits<double>::quiet_NaN(),
                     "held at the database's value (no swerve fit)"};
    out.c_n_alpha.held = true;
  }

  // 5. The moment coefficients from the arms, with sigmas by first-order propagation.
  EpicyclicBody body;
  body.density_kg_m3 = rho;
  body.area_m2 = area;
  body.length_m = d;
  body.mass_kg = mass;
  body.ixx_kg_m2 = model.body.properties.ixx_kg_m2;
  body.iyy_kg_m2 = model.body.properties.iyy_kg_m2;
  body.rate_divisor = db.RateDivisor();
  EpicyclicCoefficients known;
  known.c_y_p_alpha = ValueAtZero(db.c_y_p_alpha, out.mach);
  known.c_n_p_alpha = ValueAtZero(db.c_n_p_alpha, out.mach);
  known.body_axes_damping_rates = db.damping_rates == dynamics::DampingRates::kBodyAxes;
  MomentUnknowns unknowns;
  unknowns.magnus_moment = std::abs(nu) * out.arc_m > o.min_roll_for_magnus_rad;
  // u = lambda_F, omega_F, lambda_S, omega_S, C_D, C_N_alpha, nu (the external one at
  // mid-arc). The arms' share of the solve's nu is a function of omega_F and omega_S,
  // not a number beside them: it moves with them in the propagation (held fixed, with
  // variance 0, it made the sigmas of C_m_alpha and S_g 9-17 times too large).
  Eigen::Matrix<double, 7, 1> u;
  u << tri.fast.damping_per_m, omega_f, tri.slow.damping_per_m, omega_s, p_drag[2],
      out.c_n_alpha.value, nu_mean;
  Eigen::Matrix<double, 7, 7> cov_u = Eigen::Matrix<double, 7, 7>::Zero();
  const int idx[4] = {kLambdaFast, kOmegaFast, kLambdaSlow, kOmegaSlow};
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) cov_u(a, b) = tri.covariance(idx[a], idx[b]);
  cov_u(4, 4) = std::pow(out.c_drag.sigma, 2);
  cov_u(5, 5) = swerve_fitted ? std::pow(out.c_n_alpha.sigma, 2) : 0.0;
  cov_u(6, 6) = w_arms < 1.0 ? external_var : 0.0;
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
  const bool spin_known = out.spin_source != SpinSource::kNone;
  if (out.epicyclic && spin_known && solve(u, &y0)) {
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
    out.c_m_alpha = {y0[0], sigma(0), ""};
    out.c_mq_alpha_dot = {y0[1], sigma(1), ""};
    if (unknowns.magnus_moment) {
      out.c_n_p_alpha = {y0[2], sigma(2), ""};
    } else {
      out.c_n_p_alpha.note = "not determined: too little roll over the arc for the Magnus moment";
    }
    out.gyroscopic_stability = {y0[3], sigma(3), ""};
    if (!swerve_fitted || !unknowns.magnus_moment) {
      const char* why = !swerve_fitted ? "not determined: C_N_alpha held (no swerve fit)"
                                       : "not determined: the Magnus moment is not";
      out.dynamic_stability.note = out.dynamic_margin.note = why;
    } else {
      out.dynamic_stability = {y0[4], sigma(4), ""};
      out.dynamic_margin = {y0[5], sigma(5), ""};
    }
  } else {
    const char* why = !out.epicyclic ? "not determined: no epicyclic motion"
                      : !spin_known  ? "not determined: the spin is not"
                                     : "not determined: the arms give a singular system";
    out.c_m_alpha.note = out.c_mq_alpha_dot.note = out.c_n_p_alpha.note = why;
    out.gyroscopic_stability.note = out.dynamic_stability.note = out.dynamic_margin.note = why;
  }

  // 6. Mean squared yaw and the yaw of repose.
  const Complex e_f = tri.fast.Exponent(), e_s = tri.slow.Exponent();
  const double k_l = rho * area * c_l_alpha / (2 * mass);
  const Complex kf = yaw_arm(tri.k_fast, e_f, k_l), ks = yaw_arm(tri.k_slow, e_s, k_l);
  double sum = 0, max2 = 0;
  const int n_grid = 400;
  for (int i = 0; i <= n_grid; ++i) {
    const double s = out.arc_m * i / n_grid;
    const double yaw2 = std::norm(kf * std::exp(e_f * s) + ks * std::exp(e_s * s));
    sum += yaw2;
    max2 = std::max(max2, yaw2);
  }
  out.mean_squared_yaw_rad2 = sum / (n_grid + 1);
  out.max_yaw_rad = std::sqrt(max2);
  // The velocity's direction D_vel(s) = -(d/ds)(y + i z): its slow part (the lateral
  // polynomial and gravity) and its swerve arms.
  auto tau_at = [&](double s) {
    return std::abs(k_drag * s) < 1e-12 ? s / p_drag[1]
                                        : std::expm1(k_drag * s) / (k_drag * p_drag[1]);
  };
  auto velocity_trend = [&](double s) {
    const Complex poly_s =
        Complex(lateral[3], lateral[4]) + 2.0 * s * Complex(lateral[5], lateral[6]);
    return -(poly_s + kI * g * tau_at(s) / speed_at(s));
  };
  auto velocity_direction = [&](double s) {
    const Complex swerve_s = -k_l * (kf * std::exp(e_f * s) / e_f + ks * std::exp(e_s * s) / e_s);
    return velocity_trend(s) - swerve_s;
  };
  if (lateral.squaredNorm() > 0) {
    // Axis = yaw + velocity direction: the trends' difference is the yaw of repose.
    const Complex repose = tri.c0 + tri.c1 * s_mid - velocity_trend(s_mid);
    out.repose_yaw_rad = {std::abs(repose), std::numeric_limits<double>::quiet_NaN(),
                          "axis trend minus the velocity's direction at mid-arc"};
  }

  // 7. The initial state at the first station.
  {
    const double s = att.front().s_m - tri.s0_m;  // 0
    const Complex d_axis = tri.At(tri.s0_m + s);
    const Complex d_axis_s =
        tri.k_fast * e_f * std::exp(e_f * s) + tri.k_slow * e_s * std::exp(e_s * s) + tri.c1;
    const Complex dvel = velocity_direction(0.0);
    const double psi = -d_axis.real(), theta = d_axis.imag(), phi = phi0;
    const double dpsi = -d_axis_s.real() * v0, dtheta = d_axis_s.imag() * v0;
    // Euler rates to body rates, inverse of eqs (19)-(21): p = phi_dot - psi_dot sin
    // theta. The roll fit measures phi_dot (nu V); the arms measure p/V itself.
    const double p = roll_measured ? nu0 * v0 - dpsi * std::sin(theta) : nu0 * v0;
    const double q = dtheta * std::cos(phi) + dpsi * std::cos(theta) * std::sin(phi);
    const double r = -dtheta * std::sin(phi) + dpsi * std::cos(theta) * std::cos(phi);
    const Eigen::Matrix3d t_bp = dynamics::BodyToPlanetFromEuler<double>(psi, theta, phi);
    const double psi_v = -dvel.real(), theta_v = dvel.imag();
    const Eigen::Vector3d v_planet =
        v0 * Eigen::Vector3d(std::cos(theta_v) * std::cos(psi_v),
                             std::cos(theta_v) * std::sin(psi_v), -std::sin(theta_v));
    const Eigen::Vector3d v_body = t_bp.transpose() * v_planet;
    const Complex lat =
        Complex(lateral[1], lateral[2]) + (-k_l) * (kf / (e_f * e_f) + ks / (e_s * e_s));
    auto& x = out.initial_state;
    x << p_drag[0], lat.real(), lat.imag(), v_body[0], v_body[1], v_body[2], p, q, r, 0, 0, 0, 1;
    if (lateral.squaredNorm() == 0) {  // no lateral fit: the first station's position
      x[1] = st.front().present[kRangeY] ? st.front().value[kRangeY] : 0.0;
      x[2] = st.front().present[kRangeZ] ? st.front().value[kRangeZ] : 0.0;
    }
    x.segment<4>(dynamics::kAttitudeIndex) = dynamics::QuaternionFromBodyToPlanet<double>(t_bp);
    out.has_initial_state = x.allFinite();
  }
  return out;
}

}  // namespace aerofit::estimation

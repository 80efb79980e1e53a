// Step 3 of a shot's reduction: the spin nu = p/V along the arc, from the roll where
// phi is measured, else from the twist or a stated p0, else from the arms
// (docs/linear-theory.md, "Spin"), and its checks against the arms.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "estimation/linear/linear_steps.hpp"
#include "estimation/toolkit/angle_wrap.hpp"

namespace aerofit::estimation {
namespace {

// What every source of the spin reads: the given spin as p/V at the first station,
// and nu's growth along the arc by the database, d ln nu/ds = k_a + C_lp/roll_gain.
struct SpinInputs {
  double v0 = 0.0;  // V at the first station
  double nu_given = 0.0, nu_given_sigma = 0.0;
  double k_a = 0.0, roll_gain = 0.0, nu_growth_db = 0.0;
};

// The roll fit, where at least 4 stations measure phi: nu at the first station, at
// mid-arc and its mean over the arc, C_lp and phi0; checked against a given spin.
void FitRoll(const ShotMeasurements& shot, const std::vector<AttitudeSample>& att, int with_phi,
             const ShotConstants& constants, const SpinInputs& in, SpinEstimate* spin,
             LinearReduction* out) {
  const auto& st = shot.stations;
  const GivenSpin& given = shot.spin;
  const double k_per_cd = constants.k_per_cd_per_m;
  const double v0 = in.v0, nu_given = in.nu_given, nu_given_sigma = in.nu_given_sigma;
  const double k_a = in.k_a, roll_gain = in.roll_gain;
  const double s_mid = spin->s_mid_m;
  double &nu0 = spin->nu0, &nu0_sigma = spin->nu0_sigma;
  std::vector<std::pair<double, double>> trace;  // (s, unwrapped phi)
  // The rate that predicts the next station's roll, to unwrap a fast roll.
  const double nu_predict = given.Given() ? nu_given : (spin->arms_suspect ? 0.0 : spin->nu_arms);
  const bool fast_roll = std::abs(nu_predict) * (out->arc_m / std::max(1, with_phi - 1)) > M_PI / 2;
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
  const Eigen::Vector3d quad = a.colPivHouseholderQr().solve(b);
  double pr[3] = {quad[0], quad[1], std::abs(quad[1]) > 0 ? 2 * quad[2] / quad[1] : 0.0};
  if (pr[2] == 0.0) pr[2] = 1e-9;
  ceres::Problem roll_problem;
  std::size_t i = 0;
  for (std::size_t k = 0; k < st.size(); ++k) {
    if (!st[k].present[kRangePhi]) continue;
    AddRollResidual(&roll_problem, trace[i].first - s_first, trace[i].second,
                    st[k].sigma[kRangePhi], pr);
    ++i;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(QuietOptions(), &roll_problem, &summary);
  double chi2 = 0;
  int dof = 0;
  const Eigen::MatrixXd roll_cov = SmallCovariance(&roll_problem, 3, &chi2, &dof);
  if (!(summary.IsSolutionUsable() && roll_cov.size() > 0)) {
    out->notes.push_back("the roll fit failed");
    return;
  }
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
  spin->nu_mid = nu_at(s_mid, &j);
  spin->nu_mid_sigma = sigma_of(j);
  // The arc's mean (the arms average over the arc), by the trapezoidal rule.
  Eigen::Vector3d j_mean = Eigen::Vector3d::Zero();
  spin->nu_mean = 0.0;
  const int n = 40;
  for (int k = 0; k <= n; ++k) {
    const double w = (k == 0 || k == n) ? 0.5 / n : 1.0 / n;
    spin->nu_mean += w * nu_at(out->arc_m * k / n, &j);
    j_mean += w * j;
  }
  spin->nu_mean_sigma = sigma_of(j_mean);
  out->spin_decay_per_m = {pr[2], std::sqrt(roll_cov(2, 2)), ""};
  out->c_lp = {(pr[2] - k_a) * roll_gain,
               std::sqrt(roll_cov(2, 2) + std::pow(k_per_cd * out->c_drag.sigma, 2)) * roll_gain,
               ""};
  spin->phi0_rad = pr[0] + pr[1] * std::expm1(-pr[2] * s_first) / pr[2];  // at s = 0
  spin->roll_measured = true;
  out->spin_source = SpinSource::kRoll;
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
    out->notes.push_back(line);
    if (out->spin_check == SpinCheck::kOk) out->spin_check = SpinCheck::kRollContradictsTwist;
  }
}

// Where the roll is not measured (or its fit failed): the twist's or p0's spin, else
// the arms', carried along the arc with the database's C_lp.
void SpinWithoutRoll(const GivenSpin& given, const SpinInputs& in, SpinEstimate* spin,
                     LinearReduction* out) {
  const double nu_growth_db = in.nu_growth_db, s_mid = spin->s_mid_m;
  double &nu0 = spin->nu0, &nu0_sigma = spin->nu0_sigma;
  if (given.Given()) {
    nu0 = in.nu_given;
    nu0_sigma = in.nu_given_sigma;
    out->spin_source =
        given.source == GivenSpin::Source::kTwist ? SpinSource::kTwist : SpinSource::kP0;
    out->notes.push_back(std::string("roll not measured: the spin is the ") +
                         (given.source == GivenSpin::Source::kTwist ? "twist's" : "stated p0's") +
                         ", carried to mid-arc with the database's C_lp");
  } else if (!spin->arms_suspect) {
    // The arms see the arc's mean spin: nu_arms is the mid-point's.
    nu0 = spin->nu_arms * std::exp(-nu_growth_db * s_mid);
    nu0_sigma = std::abs(spin->nu_arms_sigma * std::exp(-nu_growth_db * s_mid));
    out->spin_source = SpinSource::kArms;
    out->notes.push_back("roll not measured: the spin is taken from the arms (P = (I_x/I) nu)");
  } else {
    out->notes.push_back(
        "roll not measured and no twist or p0 given: the spin, and with it the moment "
        "coefficients, not determined");
  }
  if (out->spin_source == SpinSource::kArms) {
    spin->nu_mid = spin->nu_mean = spin->nu_arms;
    spin->nu_mid_sigma = spin->nu_mean_sigma = spin->nu_arms_sigma;
  } else {
    spin->nu_mid = nu0 * std::exp(nu_growth_db * s_mid);
    spin->nu_mid_sigma = nu0_sigma * std::exp(nu_growth_db * s_mid);
    const double g_l = nu_growth_db * out->arc_m;  // mean of exp(g s) over the arc
    const double mean_factor = std::abs(g_l) < 1e-9 ? 1.0 : std::expm1(g_l) / g_l;
    spin->nu_mean = nu0 * mean_factor;
    spin->nu_mean_sigma = nu0_sigma * mean_factor;
  }
}

// The arms' own spin against the external one (the roll's, the twist's or p0's),
// both as the arc's mean p/V.
void CheckArmsAgainstExternalSpin(const SpinEstimate& spin, LinearReduction* out) {
  const double nu_arms = spin.nu_arms, nu_mean = spin.nu_mean;
  if (out->epicyclic && !spin.arms_suspect && out->spin_source != SpinSource::kArms &&
      out->spin_source != SpinSource::kNone &&
      std::abs(nu_arms - nu_mean) > std::max(3 * std::hypot(spin.nu_arms_sigma, spin.nu_mean_sigma),
                                             0.1 * std::abs(nu_mean))) {
    char line[300];
    std::snprintf(line, sizeof line,
                  "the spin the arms imply (p/V %.5g rad/m over the arc) contradicts the %s's "
                  "(%.5g rad/m)",
                  nu_arms, SpinSourceName(out->spin_source), nu_mean);
    out->notes.push_back(line);
    if (out->spin_check == SpinCheck::kOk) out->spin_check = SpinCheck::kArmsContradictSpin;
  }
}

}  // namespace

SpinEstimate EstimateSpin(const ShotMeasurements& shot, const ShotConstants& constants,
                          const VelocityDecay& decay, const std::vector<AttitudeSample>& att,
                          LinearReduction* out) {
  // 3. Spin: from the roll where phi is measured, else from the twist or a stated p0,
  // else from the arms (docs/linear-theory.md, "Spin"). nu = p/V changes along the
  // arc (p decays by C_lp, V by drag: d ln nu/ds = k_a + C_lp/roll_gain), and the
  // arms and the velocity decay average over the arc, so the moment coefficients
  // are solved with nu at the arc's mid-point; the first station's p is reported too.
  const auto& st = shot.stations;
  const auto& model = shot.model;
  const auto& db = model.aero;
  const TricyclicResult& tri = out->tricyclic;
  const double rho = constants.density_kg_m3, area = constants.area_m2, d = constants.length_m;
  SpinEstimate spin;
  spin.ix_over_i = model.body.properties.ixx_kg_m2 / model.body.properties.iyy_kg_m2;
  const double ix_over_i = spin.ix_over_i;
  const double omega_f = tri.fast.turning_rate_rad_per_m, omega_s = tri.slow.turning_rate_rad_per_m;
  spin.nu_arms = (omega_f + omega_s) / ix_over_i;  // P = phi'_F + phi'_S = (I_x/I) nu
  spin.nu_arms_sigma =
      std::sqrt(tri.covariance(kOmegaFast, kOmegaFast) + tri.covariance(kOmegaSlow, kOmegaSlow) +
                2 * tri.covariance(kOmegaFast, kOmegaSlow)) /
      ix_over_i;
  // phi'_F phi'_S = M (M = kappa_m C_m_alpha, < 0 statically stable): on a statically
  // stable body the arms turn opposite ways; both the same way there is a fit that
  // took noise for an arm.
  spin.arms_suspect =
      out->epicyclic && omega_f * omega_s > 0.0 && SlopeAtZero(db.c_m0_t, out->mach) < 0.0;
  const GivenSpin& given = shot.spin;
  SpinInputs in;
  in.v0 = decay.speed_m_s;
  const double v0 = in.v0;
  in.nu_given = given.Given() ? given.P0(v0) / v0 : 0.0;
  in.nu_given_sigma = std::abs(in.nu_given) * given.sigma_fraction;
  if (given.source == GivenSpin::Source::kP0)  // p0 / V0: the speed's sigma too
    in.nu_given_sigma = std::hypot(in.nu_given_sigma, in.nu_given * out->speed_m_s.sigma / v0);
  in.k_a = constants.k_per_cd_per_m * decay.c_drag;
  in.roll_gain = 2 * db.RateDivisor() * model.body.properties.ixx_kg_m2 / (rho * area * d * d);
  in.nu_growth_db = in.k_a + ValueAtZero(db.c_lp, out->mach) / in.roll_gain;
  spin.s_mid_m = 0.5 * out->arc_m;
  int with_phi = 0;
  for (const auto& m : st) with_phi += m.present[kRangePhi] ? 1 : 0;
  if (spin.arms_suspect) {
    char line[300];
    std::snprintf(line, sizeof line,
                  "the arms turn the same way (%.4g and %.4g rad/m) on a body the database makes "
                  "statically stable (C_m_alpha < 0): the spin they imply (%.4g rad/s) is not "
                  "the body's and is not used",
                  omega_f, omega_s, spin.nu_arms * v0);
    out->notes.push_back(line);
    out->spin_check = SpinCheck::kArmsSameWayOnStableBody;
  }
  if (with_phi >= 4) {
    FitRoll(shot, att, with_phi, constants, in, &spin, out);
  } else {
    out->c_lp.note = "not determined: roll not measured";
  }
  if (!spin.roll_measured) SpinWithoutRoll(given, in, &spin, out);
  CheckArmsAgainstExternalSpin(spin, out);
  out->mid_speed_m_s = decay.SpeedAt(spin.s_mid_m);
  out->mid_mach = out->mid_speed_m_s / constants.speed_of_sound_m_s;
  if (out->spin_source != SpinSource::kNone) {
    out->spin_rad_s = {spin.nu0 * v0, std::abs(spin.nu0_sigma * v0), ""};
    out->mid_spin_rad_s = {spin.nu_mid * out->mid_speed_m_s,
                           std::abs(spin.nu_mid_sigma * out->mid_speed_m_s), ""};
  } else {
    out->spin_rad_s.note = out->mid_spin_rad_s.note = "not determined: see the notes";
  }
  return spin;
}

}  // namespace aerofit::estimation

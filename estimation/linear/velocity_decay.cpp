// Step 1 of a shot's reduction: the velocity decay x(t) at constant drag, started from
// a quadratic, and the distance flown s(t) and speed V(s) it gives the later steps.
#include <algorithm>
#include <cmath>

#include "estimation/linear/linear_steps.hpp"

namespace aerofit::estimation {

double VelocityDecay::DistanceAt(double t) const {
  const double kv = k_drag_per_m * speed_m_s * (t - t0_s);
  return std::abs(kv) < 1e-12 ? speed_m_s * (t - t0_s) : std::log1p(kv) / k_drag_per_m;
}

double VelocityDecay::SpeedAt(double s) const { return speed_m_s * std::exp(-k_drag_per_m * s); }

double VelocityDecay::TimeAt(double s) const {
  return std::abs(k_drag_per_m * s) < 1e-12
             ? s / speed_m_s
             : std::expm1(k_drag_per_m * s) / (k_drag_per_m * speed_m_s);
}

VelocityDecay FitVelocityDecay(const std::vector<StationMeasurement>& st, int with_x,
                               const ShotConstants& constants, LinearReduction* out) {
  const double k_per_cd = constants.k_per_cd_per_m;
  VelocityDecay decay;
  decay.t0_s = out->t0_s;
  double p_drag[3];
  {
    Eigen::MatrixXd a(with_x, 3);
    Eigen::VectorXd b(with_x);
    int r = 0;
    for (const auto& m : st)
      if (m.present[kRangeX]) {
        const double tau = m.t_s - out->t0_s;
        a.row(r) << 1.0, tau, tau * tau;
        b[r++] = m.value[kRangeX];
      }
    const Eigen::Vector3d quad = a.colPivHouseholderQr().solve(b);
    p_drag[0] = quad[0];
    p_drag[1] = quad[1];
    p_drag[2] = quad[1] > 0 ? std::max(0.0, -2 * quad[2] / (quad[1] * quad[1] * k_per_cd)) : 0.0;
  }
  ceres::Problem drag_problem;
  for (const auto& m : st)
    if (m.present[kRangeX])
      AddDragResidual(&drag_problem, m.t_s - out->t0_s, m.value[kRangeX], m.sigma[kRangeX],
                      k_per_cd, p_drag);
  ceres::Solver::Summary summary;
  ceres::Solve(QuietOptions(), &drag_problem, &summary);
  double chi2 = 0;
  int dof = 0;
  decay.covariance = SmallCovariance(&drag_problem, 3, &chi2, &dof);
  const Eigen::MatrixXd& drag_cov = decay.covariance;
  if (!summary.IsSolutionUsable() || drag_cov.size() == 0 || !(p_drag[1] > 0)) {
    decay.failure = summary.message;
    return decay;
  }
  decay.ok = true;
  decay.x0_m = p_drag[0];
  decay.speed_m_s = p_drag[1];
  decay.c_drag = p_drag[2];
  decay.k_drag_per_m = k_per_cd * p_drag[2];
  out->x0_m = p_drag[0];
  out->speed_m_s = {p_drag[1], std::sqrt(drag_cov(1, 1)), ""};
  out->c_drag = {p_drag[2], std::sqrt(drag_cov(2, 2)), ""};
  out->mach = p_drag[1] / constants.speed_of_sound_m_s;
  return decay;
}

}  // namespace aerofit::estimation

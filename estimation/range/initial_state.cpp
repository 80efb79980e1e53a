#include "estimation/range/initial_state.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "estimation/toolkit/angle_wrap.hpp"

namespace aerofit::estimation {

namespace {

// Value and slope at tau = 0 of the least-squares quadratic (linear with 2 points,
// constant with 1) through (tau_k, y_k) for the stations where the channel is
// present. Angles are unwrapped first, station by station. The stations taken are
// at least 1/200 of the record's duration apart: dense stations (10^5 over a 200 m
// range, 2 mm apart) would otherwise put the first three within microseconds, where
// a slope is the noise divided by the spacing; with at most 201 evenly spaced
// stations every station is taken, as before.
bool FitValueAndSlope(const ShotMeasurements& shot, int stations, int channel, double* value,
                      double* slope) {
  std::vector<double> tau, y;
  const double t0 = shot.stations[0].t_s;
  const double min_spacing_s = (shot.stations.back().t_s - t0) / 200.0 * (1.0 - 1e-9);
  bool have_previous = false;
  double previous = 0.0;  // the last present value, unwrapped (taken or not)
  for (int k = 0;
       k < static_cast<int>(shot.stations.size()) && static_cast<int>(tau.size()) < stations; ++k) {
    const auto& s = shot.stations[k];
    if (!s.present[channel]) continue;
    double v = s.value[channel];
    if (channel >= kRangePhi && have_previous) v = previous + WrappedAngleDifference(v - previous);
    previous = v;
    have_previous = true;
    if (!tau.empty() && s.t_s - t0 - tau.back() < min_spacing_s) continue;
    tau.push_back(s.t_s - t0);
    y.push_back(v);
  }
  if (y.empty()) return false;
  const int n = static_cast<int>(y.size());
  const int order = std::min(2, n - 1);
  Eigen::MatrixXd a(n, order + 1);
  Eigen::VectorXd b(n);
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j <= order; ++j) a(k, j) = std::pow(tau[k], j);
    b[k] = y[k];
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  *value = c[0];
  *slope = order >= 1 ? c[1] : 0.0;
  return true;
}

}  // namespace

dynamics::QuaternionState<double> InitialStateFromData(const ShotMeasurements& shot, int stations) {
  double pos[3] = {0, 0, 0}, vel[3] = {0, 0, 0};
  for (int c = 0; c < 3; ++c) FitValueAndSlope(shot, stations, c, &pos[c], &vel[c]);
  double ang[3] = {0, 0, 0}, rate[3] = {0, 0, 0};  // phi, theta, psi and their rates
  bool measured[3];
  for (int c = 0; c < 3; ++c) {
    measured[c] = FitValueAndSlope(shot, stations, kRangePhi + c, &ang[c], &rate[c]);
    if (!measured[c]) ang[c] = rate[c] = 0;
  }
  const double phi = ang[0], theta = ang[1], psi = ang[2];
  const double dtheta = rate[1], dpsi = rate[2];
  // Without phi the roll rate is unknown: no spin (p = 0), not the spin that a
  // constant phi = 0 would imply (p = -psi_dot sin theta, an artefact of the guess).
  const double dphi = measured[0] ? rate[0] : dpsi * std::sin(theta);
  const Eigen::Matrix3d t_bp = dynamics::BodyToPlanetFromEuler<double>(psi, theta, phi);
  const Eigen::Vector3d v_body = t_bp.transpose() * Eigen::Vector3d(vel[0], vel[1], vel[2]);
  // Inverse of eqs (19)-(21).
  // A roll-less shot with a given spin (a twist or p0): that spin, at this speed.
  const double p = !measured[0] && shot.spin.Given()
                       ? shot.spin.P0(Eigen::Vector3d(vel[0], vel[1], vel[2]).norm())
                       : dphi - dpsi * std::sin(theta);
  const double q = dtheta * std::cos(phi) + dpsi * std::cos(theta) * std::sin(phi);
  const double r = -dtheta * std::sin(phi) + dpsi * std::cos(theta) * std::cos(phi);
  dynamics::QuaternionState<double> x;
  x << pos[0], pos[1], pos[2], v_body[0], v_body[1], v_body[2], p, q, r, 0, 0, 0, 1;
  x.segment<4>(dynamics::kAttitudeIndex) = dynamics::QuaternionFromBodyToPlanet<double>(t_bp);
  return x;
}

}  // namespace aerofit::estimation

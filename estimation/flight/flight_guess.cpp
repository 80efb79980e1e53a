// Initial guesses for a reconstruction from the flight's own data (no user types a
// state): see InitialFlightGuess and SegmentGuessesFromData in flight_fit.hpp.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "aerofit/dynamics/rotation.hpp"
#include "aerofit/estimation/flight/flight_fit.hpp"

namespace aerofit::estimation {

namespace {

bool Has(const FlightSample& s, FlightChannel c) { return s.present[c]; }
double Value(const FlightSample& s, FlightChannel c) { return s.value[c]; }

/// Position and velocity at t from a quadratic least-squares fit of the nearest
/// (up to 7) samples of X_P, Y_P, Z_P (or of h for Z_P). False without 3 samples.
bool PositionVelocityAt(const FlightMeasurements& f, double t, Eigen::Vector3d* pos,
                        Eigen::Vector3d* vel) {
  for (int axis = 0; axis < 3; ++axis) {
    const FlightChannel c = axis == 0 ? kFlightX : axis == 1 ? kFlightY : kFlightZ;
    // A GNSS fix is the position too (its latency, a fraction of a second, left out).
    const auto gnss = static_cast<FlightChannel>(kFlightGnssNorth + axis);
    std::vector<std::pair<double, double>> pts;  // (|t - ti|, index)
    std::vector<int> idx;
    for (std::size_t i = 0; i < f.samples.size(); ++i) {
      const auto& s = f.samples[i];
      if (Has(s, c) || Has(s, gnss) || (axis == 2 && Has(s, kFlightAltitude)))
        idx.push_back(static_cast<int>(i));
    }
    if (idx.size() < 3) return false;
    std::sort(idx.begin(), idx.end(), [&](int a, int b) {
      return std::abs(f.samples[a].t_s - t) < std::abs(f.samples[b].t_s - t);
    });
    const int n = std::min<int>(7, static_cast<int>(idx.size()));
    Eigen::MatrixXd a(n, 3);
    Eigen::VectorXd b(n);
    for (int k = 0; k < n; ++k) {
      const auto& s = f.samples[idx[k]];
      const double dt = s.t_s - t;
      a.row(k) << 1.0, dt, dt * dt;
      b[k] = Has(s, c) ? Value(s, c) : Has(s, gnss) ? Value(s, gnss) : -Value(s, kFlightAltitude);
    }
    const Eigen::Vector3d coef = a.colPivHouseholderQr().solve(b);
    (*pos)[axis] = coef[0];
    (*vel)[axis] = coef[1];
  }
  return true;
}

/// The sample nearest t that has channel c, or -1.
int Nearest(const FlightMeasurements& f, double t, FlightChannel c) {
  int best = -1;
  for (std::size_t i = 0; i < f.samples.size(); ++i)
    if (Has(f.samples[i], c) &&
        (best < 0 || std::abs(f.samples[i].t_s - t) < std::abs(f.samples[best].t_s - t)))
      best = static_cast<int>(i);
  return best;
}

bool VelocityChannelsAt(const FlightMeasurements& f, double t, Eigen::Vector3d* vel) {
  const int i = Nearest(f, t, kFlightVx);
  if (i < 0 || !Has(f.samples[i], kFlightVy) || !Has(f.samples[i], kFlightVz)) return false;
  *vel << Value(f.samples[i], kFlightVx), Value(f.samples[i], kFlightVy),
      Value(f.samples[i], kFlightVz);
  return true;
}

/// The gyros of a sample that has p (q and r 0 where absent).
Eigen::Vector3d GyroOf(const FlightSample& s) {
  return {Value(s, kFlightP), Has(s, kFlightQ) ? Value(s, kFlightQ) : 0,
          Has(s, kFlightR) ? Value(s, kFlightR) : 0};
}

Eigen::Vector3d GyroAt(const FlightMeasurements& f, double t, const Eigen::Vector3d& fallback) {
  const int i = Nearest(f, t, kFlightP);
  if (i < 0) return fallback;
  return GyroOf(f.samples[i]);
}

/// Euler parameters of the attitude from the Euler channels at (near) t, if any
/// within half a second.
bool AttitudeAt(const FlightMeasurements& f, double t, Eigen::Vector4d* eps) {
  const int i = Nearest(f, t, kFlightTheta);
  if (i < 0 || std::abs(f.samples[i].t_s - t) > 0.5) return false;
  const auto& s = f.samples[i];
  const double psi = Has(s, kFlightPsi) ? Value(s, kFlightPsi) : 0.0;
  const double phi = Has(s, kFlightPhi) ? Value(s, kFlightPhi) : 0.0;
  *eps = dynamics::QuaternionFromBodyToPlanet<double>(
      dynamics::BodyToPlanetFromEuler<double>(psi, Value(s, kFlightTheta), phi));
  return true;
}

dynamics::QuaternionState<double> MakeState(const Eigen::Vector3d& pos, const Eigen::Vector3d& v_p,
                                            const Eigen::Vector4d& eps,
                                            const Eigen::Vector3d& rates) {
  dynamics::QuaternionState<double> x;
  x.segment<3>(0) = pos;
  const Eigen::Matrix3d t_bp = dynamics::BodyToPlanetFromQuaternion<double>(eps);
  x.segment<3>(3) = t_bp.transpose() * v_p;  // eq (22) inverted
  x.segment<3>(6) = rates;
  x.segment<4>(9) = eps;
  return x;
}

}  // namespace

dynamics::QuaternionState<double> InitialFlightGuess(const FlightMeasurements& f) {
  const double t0 = f.samples.front().t_s;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero(), vel = Eigen::Vector3d::Zero();
  PositionVelocityAt(f, t0, &pos, &vel);
  Eigen::Vector3d v_channels;
  if (VelocityChannelsAt(f, t0, &v_channels)) vel = v_channels;
  Eigen::Vector4d eps;
  if (!AttitudeAt(f, t0, &eps)) {
    // Body x axis along the velocity, zero roll: psi, theta of the velocity.
    const double psi = std::atan2(vel[1], vel[0]);
    const double theta = std::atan2(-vel[2], std::hypot(vel[0], vel[1]));
    eps = dynamics::QuaternionFromBodyToPlanet<double>(
        dynamics::BodyToPlanetFromEuler<double>(psi, theta, 0.0));
  }
  return MakeState(pos, vel, eps, GyroAt(f, t0, Eigen::Vector3d::Zero()));
}

std::vector<dynamics::QuaternionState<double>> SegmentGuessesFromData(
    const FlightMeasurements& f, const dynamics::QuaternionState<double>& x0,
    const std::vector<double>& t_s) {
  std::vector<dynamics::QuaternionState<double>> out = {x0};
  // Attitude by integrating the gyros (eqs 24-27, midpoint rule between samples)
  // from the first state; rates from the gyros.
  Eigen::Vector4d eps = x0.segment<4>(9);
  Eigen::Vector3d rate = x0.segment<3>(6);
  double t = t_s.front();
  std::size_t i = 0;
  while (i < f.samples.size() && f.samples[i].t_s <= t) ++i;
  for (std::size_t k = 1; k < t_s.size(); ++k) {
    for (; i < f.samples.size() && f.samples[i].t_s <= t_s[k]; ++i) {
      if (!Has(f.samples[i], kFlightP)) continue;
      // The sample's own gyros (the nearest sample with p to its own time): a search
      // of the whole flight per sample was quadratic in its length (8.5 s of a 5
      // minute flight at 200 Hz).
      const Eigen::Vector3d next = GyroOf(f.samples[i]);
      const Eigen::Vector3d mid = 0.5 * (rate + next);
      const double dt = f.samples[i].t_s - t;
      const Eigen::Vector4d d1 = dynamics::QuaternionRate<double>(eps, mid[0], mid[1], mid[2]);
      const Eigen::Vector4d half = eps + 0.5 * dt * d1;
      eps += dt * dynamics::QuaternionRate<double>(half, mid[0], mid[1], mid[2]);
      eps = dynamics::RenormalisedQuaternion<double>(eps);
      rate = next;
      t = f.samples[i].t_s;
    }
    // Without gyros the attitude stays at the previous guess.
    Eigen::Vector4d att = eps;
    Eigen::Vector4d measured;
    if (AttitudeAt(f, t_s[k], &measured)) att = measured;
    if (att.dot(out.back().segment<4>(9)) < 0) att = -att;  // same hemisphere
    Eigen::Vector3d pos, vel;
    const dynamics::QuaternionState<double>& prev = out.back();
    if (!PositionVelocityAt(f, t_s[k], &pos, &vel)) {
      const Eigen::Matrix3d t_bp =
          dynamics::BodyToPlanetFromQuaternion<double>(Eigen::Vector4d(prev.segment<4>(9)));
      vel = t_bp * prev.segment<3>(3);
      pos = prev.segment<3>(0) + vel * (t_s[k] - t_s[k - 1]);
    }
    Eigen::Vector3d v_channels;
    if (VelocityChannelsAt(f, t_s[k], &v_channels)) vel = v_channels;
    out.push_back(MakeState(pos, vel, att, GyroAt(f, t_s[k], rate)));
  }
  return out;
}

}  // namespace aerofit::estimation

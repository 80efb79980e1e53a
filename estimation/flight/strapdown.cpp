// The strapdown start from the launch rail: see strapdown.hpp and
// docs/reconstruct.md, "Initial guesses".
#include "aerofit/estimation/flight/strapdown.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "aerofit/dynamics/rotation.hpp"

namespace aerofit::estimation {

namespace {

// Below this lateral rest specific force (g cos(elevation), m/s^2: a rail within
// 0.3 deg of vertical) gravity does not show the roll: the lateral reading is then
// the lateral biases' instead.
constexpr double kMinLateralForRoll_m_s2 = 0.05;

Eigen::Matrix3d BodyToPlanet(const Eigen::Vector4d& eps) {
  return dynamics::BodyToPlanetFromQuaternion<double>(eps);
}

Eigen::Vector4d EpsRate(const Eigen::Vector4d& eps, const Eigen::Vector3d& w) {
  return dynamics::QuaternionRate<double>(eps, w[0], w[1], w[2]);  // eqs (24)-(27)
}

/// The position fix of planet axis `axis` in a sample, if any: X_P, Y_P, Z_P, or for
/// Z_P the altitude h = -Z_P. (The hook for a static-pressure channel: its altitude
/// through the case atmosphere's inverse would be one more source for axis 2.)
bool FixOf(const FlightSample& s, int axis, double* value, double* sigma) {
  const FlightChannel c = axis == 0 ? kFlightX : axis == 1 ? kFlightY : kFlightZ;
  if (s.present[c]) {
    *value = s.value[c];
    *sigma = s.sigma[c];
    return true;
  }
  if (axis == 2 && s.present[kFlightAltitude]) {
    *value = -s.value[kFlightAltitude];
    *sigma = s.sigma[kFlightAltitude];
    return true;
  }
  return false;
}

/// Linear interpolation of the points' position at t (end values beyond).
Eigen::Vector3d PositionAt(const std::vector<StrapdownPoint>& pts, double t) {
  if (t <= pts.front().t_s) return pts.front().r_planet_m;
  if (t >= pts.back().t_s) return pts.back().r_planet_m;
  const auto it = std::upper_bound(pts.begin(), pts.end(), t,
                                   [](double v, const StrapdownPoint& p) { return v < p.t_s; });
  const StrapdownPoint& b = *it;
  const StrapdownPoint& a = *(it - 1);
  const double w = (t - a.t_s) / (b.t_s - a.t_s);
  return (1 - w) * a.r_planet_m + w * b.r_planet_m;
}

/// Position aiding after the rail exit (StrapdownResult::aiding_*).
void AidWithFixes(const std::vector<FlightSample>& samples, const std::array<bool, 3>& base_fixed,
                  double from_s, StrapdownResult* res) {
  auto& pts = res->points;
  const bool later = from_s > res->rail_exit_s;
  const double t_exit = later ? from_s : res->rail_exit_s;
  res->aiding_from_s = t_exit;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> tau, delta, weight;
    for (const FlightSample& s : samples) {
      double v = 0, sigma = 0;
      if (s.t_s < t_exit || s.t_s > pts.back().t_s || !FixOf(s, axis, &v, &sigma)) continue;
      tau.push_back(s.t_s - t_exit);
      delta.push_back(v - PositionAt(pts, s.t_s)[axis]);
      weight.push_back(sigma > 0 ? 1.0 / sigma : 1.0);
    }
    const bool offset = later || !base_fixed[axis];
    const int cols = offset ? 3 : 2;
    const int n = static_cast<int>(tau.size());
    if (n < cols + 1) continue;  // no redundancy: leave the axis unaided
    Eigen::MatrixXd a(n, cols);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) {
      int c = 0;
      if (offset) a(i, c++) = weight[i];
      a(i, c++) = weight[i] * tau[i];
      a(i, c++) = weight[i] * 0.5 * tau[i] * tau[i];
      b[i] = weight[i] * delta[i];
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
    if (qr.rank() < cols) continue;  // the fixes' times cannot separate the terms
    const Eigen::VectorXd x = qr.solve(b);
    const double c0 = offset ? x[0] : 0.0, c1 = x[offset ? 1 : 0], c2 = x[offset ? 2 : 1];
    res->aiding_fixes[axis] = n;
    res->aiding_offset_m[axis] = c0;
    res->aiding_velocity_m_s[axis] = c1;
    res->aiding_acceleration_m_s2[axis] = c2;
    for (StrapdownPoint& p : pts) {
      // Before the aiding's start: the offset alone where it is the foot's, nothing
      // after a later start (those points are not the reconstruction's).
      if (p.t_s < t_exit && later) continue;
      const double t = std::max(0.0, p.t_s - t_exit);
      p.r_planet_m[axis] += c0 + c1 * t + 0.5 * c2 * t * t;
      if (p.t_s >= t_exit) p.v_planet_m_s[axis] += c1 + c2 * t;
    }
  }
}

}  // namespace

Eigen::Vector3d StrapdownRail::DirectionPlanet() const {
  return {std::cos(elevation_rad) * std::cos(heading_rad),
          std::cos(elevation_rad) * std::sin(heading_rad), -std::sin(elevation_rad)};
}

bool StrapdownOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!(rail.elevation_rad > 0.0 && rail.elevation_rad <= M_PI / 2))
    return fail("rail elevation must be above 0 and at most 90 deg");
  if (!std::isfinite(rail.heading_rad)) return fail("rail heading must be finite");
  if (!(rail.length_m >= 0.0 && std::isfinite(rail.length_m)))
    return fail("rail length must be finite and not negative");
  if (!(liftoff_excess_m_s2 > 0.0)) return fail("lift-off threshold must be positive");
  if (!(liftoff_margin_s >= 0.0)) return fail("lift-off margin must not be negative");
  if (!(liftoff_window_s >= 0.0)) return fail("lift-off window must not be negative");
  if (std::isinf(rest_until_s)) return fail("rest_until_s must be finite (NaN: detect)");
  return true;
}

double RollFromRestSpecificForce(double f_y_m_s2, double f_z_m_s2) {
  if (f_y_m_s2 == 0.0 && f_z_m_s2 == 0.0) return 0.0;
  return std::atan2(-f_y_m_s2, -f_z_m_s2);
}

Eigen::Vector4d RailAttitude(const StrapdownRail& rail, double roll_rad) {
  return dynamics::QuaternionFromBodyToPlanet<double>(
      dynamics::BodyToPlanetFromEuler<double>(rail.heading_rad, rail.elevation_rad, roll_rad));
}

std::vector<ImuReading> ImuReadings(const std::vector<FlightSample>& samples) {
  std::vector<ImuReading> out;
  for (const FlightSample& s : samples) {
    bool all = true;
    for (FlightChannel c : {kFlightP, kFlightQ, kFlightR, kFlightAx, kFlightAy, kFlightAz})
      all = all && s.present[c];
    if (!all) continue;
    out.push_back({s.t_s,
                   {s.value[kFlightP], s.value[kFlightQ], s.value[kFlightR]},
                   {s.value[kFlightAx], s.value[kFlightAy], s.value[kFlightAz]}});
  }
  return out;
}

std::vector<StrapdownPoint> IntegrateStrapdown(const std::vector<ImuReading>& imu,
                                               std::size_t first, const StrapdownPoint& start,
                                               const Eigen::Vector3d& gyro_bias_rad_s,
                                               const Eigen::Vector3d& accel_bias_m_s2,
                                               double g_m_s2) {
  std::vector<StrapdownPoint> out = {start};
  const Eigen::Vector3d g_planet(0.0, 0.0, g_m_s2);
  StrapdownPoint x = start;
  for (std::size_t k = first + 1; k < imu.size(); ++k) {
    const double dt = imu[k].t_s - imu[k - 1].t_s;
    const Eigen::Vector3d w0 = imu[k - 1].omega_body_rad_s - gyro_bias_rad_s;
    const Eigen::Vector3d w1 = imu[k].omega_body_rad_s - gyro_bias_rad_s;
    const Eigen::Vector3d wm = 0.5 * (w0 + w1);
    // Eqs (24)-(27) by RK4 with the rates linear between the samples: the attitude
    // error is the rates' interpolation error, second order in dt (coning included:
    // RK4 integrates the non-commuting rotation of the interpolated rates to dt^4).
    const Eigen::Vector4d k1 = EpsRate(x.eps, w0);
    const Eigen::Vector4d k2 = EpsRate(x.eps + 0.5 * dt * k1, wm);
    const Eigen::Vector4d k3 = EpsRate(x.eps + 0.5 * dt * k2, wm);
    const Eigen::Vector4d k4 = EpsRate(x.eps + dt * k3, w1);
    const Eigen::Vector4d eps1 = dynamics::RenormalisedQuaternion<double>(
        Eigen::Vector4d(x.eps + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)));  // eqs (38)-(39)
    // dV_P/dt = [T_BP] f_B + g_P (eq 22 differentiated; the accelerometer senses all
    // but gravity). Velocity by the trapezoid, position exact for an acceleration
    // linear over the step.
    const Eigen::Vector3d a0 =
        BodyToPlanet(x.eps) * (imu[k - 1].f_body_m_s2 - accel_bias_m_s2) + g_planet;
    const Eigen::Vector3d a1 =
        BodyToPlanet(eps1) * (imu[k].f_body_m_s2 - accel_bias_m_s2) + g_planet;
    x.r_planet_m += dt * x.v_planet_m_s + dt * dt / 6.0 * (2.0 * a0 + a1);
    x.v_planet_m_s += 0.5 * dt * (a0 + a1);
    x.eps = eps1;
    x.omega_body_rad_s = w1;
    x.t_s = imu[k].t_s;
    out.push_back(x);
  }
  return out;
}

StrapdownResult StrapdownFromRail(const std::vector<FlightSample>& samples, double g_m_s2,
                                  const StrapdownOptions& o) {
  StrapdownResult res;
  if (!std::isnan(o.until_s)) {
    std::vector<FlightSample> until;
    for (const FlightSample& s : samples)
      if (s.t_s <= o.until_s) until.push_back(s);
    StrapdownOptions all = o;
    all.until_s = std::numeric_limits<double>::quiet_NaN();
    return StrapdownFromRail(until, g_m_s2, all);
  }
  const std::vector<ImuReading> imu = ImuReadings(samples);
  if (imu.empty()) return res;
  const double sin_el = std::sin(o.rail.elevation_rad), cos_el = std::cos(o.rail.elevation_rad);
  const Eigen::Vector3d u = o.rail.DirectionPlanet();

  // Rest: the readings up to rest_until_s, or up to the lift-off detected.
  double rest_until = o.rest_until_s;
  if (std::isnan(rest_until)) {
    rest_until = imu.back().t_s;  // no lift-off: all at rest
    const double threshold = g_m_s2 * sin_el + o.liftoff_excess_m_s2;
    for (std::size_t k = 0; k < imu.size(); ++k) {
      if (imu[k].f_body_m_s2[0] <= threshold) continue;  // the mean needs this one too
      double sum = 0.0;
      int count = 0;
      for (std::size_t j = k; j < imu.size() && imu[j].t_s <= imu[k].t_s + o.liftoff_window_s;
           ++j, ++count)
        sum += imu[j].f_body_m_s2[0];
      if (sum / count > threshold) {
        rest_until = imu[k].t_s - o.liftoff_margin_s;
        break;
      }
    }
  }
  std::size_t n = 0;
  while (n < imu.size() && imu[n].t_s <= rest_until) ++n;
  res.rest_samples = static_cast<int>(n);
  if (n > 0) res.rest_end_s = imu[n - 1].t_s;

  Eigen::Vector3d w_mean = Eigen::Vector3d::Zero(), f_mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    w_mean += imu[i].omega_body_rad_s / static_cast<double>(n);
    f_mean += imu[i].f_body_m_s2 / static_cast<double>(n);
  }
  Eigen::Vector3d w_sigma = Eigen::Vector3d::Constant(std::nan("")), f_sigma = w_sigma;
  if (n >= 2) {
    Eigen::Vector3d w_var = Eigen::Vector3d::Zero(), f_var = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      w_var += (imu[i].omega_body_rad_s - w_mean).cwiseAbs2();
      f_var += (imu[i].f_body_m_s2 - f_mean).cwiseAbs2();
    }
    // The mean's 1-sigma: the sample scatter over sqrt(n).
    const double d = static_cast<double>(n - 1) * static_cast<double>(n);
    w_sigma = (w_var / d).cwiseSqrt();
    f_sigma = (f_var / d).cwiseSqrt();
  }
  if (n > 0 && o.estimate_gyro_bias) {
    // At rest the gyros read their bias plus the earth's rate (7.3e-5 rad/s at most,
    // not modelled: the planet does not rotate), taken as bias.
    res.gyro_bias_rad_s = w_mean;
    res.gyro_bias_sigma_rad_s = w_sigma;
  }
  const double lateral_g = g_m_s2 * cos_el;  // the rest reading's lateral magnitude
  const double lateral = std::hypot(f_mean[1], f_mean[2]);
  if (n > 0 && lateral_g > kMinLateralForRoll_m_s2) {
    res.roll_rad = RollFromRestSpecificForce(f_mean[1], f_mean[2]);
    res.roll_determined = true;
  }
  if (n > 0 && o.estimate_accel_bias) {
    // Axial: the reading less g sin(elevation), the rail's known share of gravity.
    res.accel_bias_m_s2[0] = f_mean[0] - g_m_s2 * sin_el;
    res.accel_bias_sigma_m_s2[0] = f_sigma[0];
    if (res.roll_determined) {
      // Lateral: the reading's magnitude less g cos(elevation), along the reading
      // (the component across it is indistinguishable from roll: taken as 0, and the
      // body y and z biases, each part of both, are not determined).
      const double excess = lateral - lateral_g;
      res.accel_bias_m_s2[1] = excess * f_mean[1] / lateral;
      res.accel_bias_m_s2[2] = excess * f_mean[2] / lateral;
    } else {
      // A vertical rail: gravity has no lateral share, the reading is the bias (the
      // roll is then not determined).
      res.accel_bias_m_s2[1] = f_mean[1];
      res.accel_bias_m_s2[2] = f_mean[2];
      res.accel_bias_sigma_m_s2[1] = f_sigma[1];
      res.accel_bias_sigma_m_s2[2] = f_sigma[2];
    }
  }
  const Eigen::Vector3d& bg = res.gyro_bias_rad_s;
  const Eigen::Vector3d& ba = res.accel_bias_m_s2;

  // The rail's foot: the rest fixes' mean per axis (0 without one; aiding then fits
  // an offset).
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();
  std::array<bool, 3> foot_fixed{};
  for (int axis = 0; axis < 3; ++axis) {
    double sum = 0;
    int count = 0;
    for (const FlightSample& s : samples) {
      double v = 0, sigma = 0;
      if (n > 0 && s.t_s <= res.rest_end_s && FixOf(s, axis, &v, &sigma)) {
        sum += v;
        ++count;
      }
    }
    if (count > 0) {
      foot[axis] = sum / count;
      foot_fixed[axis] = true;
    }
  }

  // Rest points, then the rail: 1-D along it with the axial specific force less
  // gravity's share, s'' = f_x - b_x - g sin(elevation), never sliding back (the
  // rail's stop); the attitude the rail's, turning in roll with the p gyro.
  double s_m = 0.0, v_m_s = 0.0, roll = res.roll_rad;
  auto rail_point = [&](std::size_t k, double p_rad_s) {
    StrapdownPoint x;
    x.t_s = imu[k].t_s;
    x.r_planet_m = foot + s_m * u;
    x.v_planet_m_s = v_m_s * u;
    x.omega_body_rad_s = Eigen::Vector3d(p_rad_s, 0.0, 0.0);
    x.eps = RailAttitude(o.rail, roll);
    return x;
  };
  for (std::size_t k = 0; k < n; ++k) res.points.push_back(rail_point(k, 0.0));
  if (n == 0) res.points.push_back(rail_point(0, 0.0));  // assumed at rest at the first
  std::size_t exit = imu.size();
  for (std::size_t k = std::max<std::size_t>(n, 1); k < imu.size(); ++k) {
    const double dt = imu[k].t_s - imu[k - 1].t_s;
    const double a0 = imu[k - 1].f_body_m_s2[0] - ba[0] - g_m_s2 * sin_el;
    const double a1 = imu[k].f_body_m_s2[0] - ba[0] - g_m_s2 * sin_el;
    const double v1 = std::max(0.0, v_m_s + 0.5 * dt * (a0 + a1));
    s_m += 0.5 * dt * (v_m_s + v1);
    v_m_s = v1;
    roll += 0.5 * dt * (imu[k - 1].omega_body_rad_s[0] + imu[k].omega_body_rad_s[0] - 2 * bg[0]);
    if (v_m_s > 0 && std::isnan(res.liftoff_s)) res.liftoff_s = imu[k].t_s;
    res.points.push_back(rail_point(k, imu[k].omega_body_rad_s[0] - bg[0]));
    if (v_m_s > 0 && s_m >= o.rail.length_m) {
      exit = k;
      break;
    }
  }
  if (exit == imu.size()) return res;  // never left the rail

  // Free: 6-DOF strapdown from the rail's end.
  res.rail_exit_s = imu[exit].t_s;
  StrapdownPoint start = res.points.back();
  start.omega_body_rad_s = imu[exit].omega_body_rad_s - bg;
  res.points.back() = start;
  const std::vector<StrapdownPoint> free = IntegrateStrapdown(imu, exit, start, bg, ba, g_m_s2);
  res.points.insert(res.points.end(), free.begin() + 1, free.end());
  if (o.position_aiding) AidWithFixes(samples, foot_fixed, o.aiding_from_s, &res);
  return res;
}

dynamics::QuaternionState<double> StrapdownResult::StateAt(double t_s) const {
  StrapdownPoint x = points.front();
  if (t_s >= points.back().t_s) {
    x = points.back();
  } else if (t_s > points.front().t_s) {
    const auto it = std::upper_bound(points.begin(), points.end(), t_s,
                                     [](double v, const StrapdownPoint& p) { return v < p.t_s; });
    const StrapdownPoint& a = *(it - 1);
    const StrapdownPoint& b = *it;
    const double w = (t_s - a.t_s) / (b.t_s - a.t_s);
    x.r_planet_m = (1 - w) * a.r_planet_m + w * b.r_planet_m;
    x.v_planet_m_s = (1 - w) * a.v_planet_m_s + w * b.v_planet_m_s;
    x.omega_body_rad_s = (1 - w) * a.omega_body_rad_s + w * b.omega_body_rad_s;
    const Eigen::Vector4d eb = a.eps.dot(b.eps) < 0 ? Eigen::Vector4d(-b.eps) : b.eps;
    x.eps = dynamics::RenormalisedQuaternion<double>(Eigen::Vector4d((1 - w) * a.eps + w * eb));
  }
  dynamics::QuaternionState<double> s;
  s.segment<3>(0) = x.r_planet_m;
  s.segment<3>(3) = BodyToPlanet(x.eps).transpose() * x.v_planet_m_s;  // eq (22) inverted
  s.segment<3>(6) = x.omega_body_rad_s;
  s.segment<4>(9) = x.eps;
  return s;
}

}  // namespace aerofit::estimation

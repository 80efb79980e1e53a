// The kinematic (flight-path reconstruction) model (docs/kinematic.md): the IMU
// drives the kinematic equations as their input, as in the field's standard first
// step (Jategaonkar, Flight Vehicle System Identification, "flight path
// reconstruction"; SIDPAC's compatibility check). No moment model: the attitude is
// the gyros' integral, the velocity the specific force's, both with the IMU's error
// parameters. In the flat planet frame (X north, Y east, Z down; eqs 22-27, 48):
//
//   r' = v_P,   v_P' = T_BP f_B + (0, 0, g),   eps' = Q(eps) omega_B   (eqs 24-27)
//
// with the body-axis rate and specific force at the centre of mass from the sensor's
// readings (aerofit/estimation/flight/imu_model.hpp's error model, inverted):
//
//   omega_B = M ((omega_m - b_g) / (1 + s_g)),
//   f_B     = M ((f_m - b_a) / (1 + s_a)) - omega_B' x r - omega_B x (omega_B x r),
//
// M the mounting (body from sensor), r the lever arm, the divisions per axis. The
// readings logged at t_k are the quantities at t_k + dt (the IMU's time offset).
//
// One step between readings k and k+1 (h apart): the attitude turns by the mean rate
// exactly (eps_{k+1} = cos(theta/2) eps_k + sin(theta/2)/|w| 2 Q(eps_k) w, w the mean
// rate, theta = |w| h: the exponential of eqs 24-27 for a constant rate); the
// velocity by the trapezoid of the planet-axis acceleration, and the position exactly
// for an acceleration linear over the step, r + h v + h^2 (2 a_k + a_{k+1}) / 6. At
// 100 Hz the coning error of the mean rate is (h |w|)^3 / 24, 1e-8 rad per step at
// 5 rad/s; the velocity's error is h^3 |a''| / 12.
//
// On the launch rail (KinematicRail) the body moves along the rail only: its
// direction u is the start's body x axis, and the travel s obeys s'' = u . a with a
// = T_BP f_B + g the acceleration the IMU gives (the rail's reaction, normal to it,
// is in the reading and drops out of u . a); s' never goes below 0 (the rail's stop).
// Before lift-off the body is at rest, whatever the readings say: a bias or the
// pad's shocks do not move it; after it, it stays at rest until u . a exceeds a
// threshold (2 m/s^2: a reading's noise at rest is not motion), and the stop holds
// it whenever its speed would go below 0.
// The rail holds it until s reaches the rail's remaining length; from that reading
// on the equations above hold.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "aerofit/dynamics/rotation.hpp"
#include "aerofit/dynamics/state.hpp"
#include "aerofit/dynamics/vehicle_model.hpp"
#include "aerofit/estimation/flight/kinematic_inputs.hpp"
#include "dynamics/aerodynamics.hpp"

namespace aerofit::estimation {

using dynamics::Mat3;
using dynamics::Vec3;
using dynamics::Vec4;

/// The IMU's error parameters (sensor axes), in the scalar of the fit.
template <typename T>
struct KinematicImuErrors {
  Vec3<T> gyro_bias = Vec3<T>::Zero(), accel_bias = Vec3<T>::Zero();
  Vec3<T> gyro_scale = Vec3<T>::Zero(), accel_scale = Vec3<T>::Zero();
  T time_offset_s = T(0);
  /// The IMU's misalignment: the rotation from the nominal mounting's body axes to
  /// the vehicle's (the thrust's and the airframe's), applied after M. A board
  /// mounted a few degrees off the rocket's axis reads the thrust partly on its
  /// lateral axes; the path is the same, the forces' directions are not.
  Mat3<T> misalignment = Mat3<T>::Identity();
};

/// The rotation exp([a x]) of a small rotation vector a (rad), in any scalar: the
/// series where |a| is tiny, so that a Jet at 0 has its derivative.
template <typename T>
Mat3<T> RotationOfVector(const Vec3<T>& a) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  Mat3<T> k;
  k << T(0), -a[2], a[1], a[2], T(0), -a[0], -a[1], a[0], T(0);
  const T theta2 = a.squaredNorm();
  T s, c;  // sin(theta) / theta, (1 - cos(theta)) / theta^2
  if (dynamics::ScalarPart(theta2) > 1e-12) {
    const T theta = sqrt(theta2);
    s = sin(theta) / theta;
    c = (1.0 - cos(theta)) / theta2;
  } else {
    s = 1.0 - theta2 / 6.0;
    c = 0.5 - theta2 / 24.0;
  }
  return Mat3<T>::Identity() + s * k + c * (k * k);
}

/// Where a kinematic point is: free, moving along the rail, or at rest on it.
enum class RailPhase { kFree, kOnRail, kAtRest };

/// The state of the kinematic equations at one reading, with the corrected inputs.
/// Zero-initialised: a point interpolated without its attitude (InterpolatedPoint)
/// leaves those members at their defaults.
template <typename T>
struct KinematicPoint {
  T t_s = T(0);  // the reading's time plus the time offset
  Vec3<T> r_planet_m = Vec3<T>::Zero(), v_planet_m_s = Vec3<T>::Zero();
  Vec4<T> eps = Vec4<T>::Zero();               // body to planet, scalar last (eqs 32-36)
  Mat3<T> t_bp = Mat3<T>::Zero();              // T_BP of eps (eq 23): made once, read by every row
  Vec3<T> omega_body_rad_s = Vec3<T>::Zero();  // corrected rate
  Vec3<T> f_body_m_s2 = Vec3<T>::Zero();       // corrected specific force at the centre of mass
  /// The lever arm's part, omega_B' x r + omega_B x (omega_B x r): what the sensor
  /// reads beyond the centre of mass's specific force (body axes).
  Vec3<T> lever_arm_m_s2 = Vec3<T>::Zero();
  RailPhase rail = RailPhase::kFree;
};

/// exp of eqs (24)-(27) over one step at the constant rate w (body axes).
template <typename T>
Vec4<T> TurnedQuaternion(const Vec4<T>& eps, const Vec3<T>& w, double h_s) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta2 = w.squaredNorm() * (h_s * h_s);
  T c, s_over_w;  // cos(theta/2), sin(theta/2) / |w|
  if (dynamics::ScalarPart(theta2) > 1e-12) {
    const T theta = sqrt(theta2);
    c = cos(theta / 2.0);
    s_over_w = sin(theta / 2.0) * (h_s / theta);
  } else {  // the series: no sqrt at zero for the Jets
    c = 1.0 - theta2 / 8.0;
    s_over_w = (h_s / 2.0) * (1.0 - theta2 / 24.0);
  }
  const Vec4<T> rate = dynamics::QuaternionRate<T>(eps, w[0], w[1], w[2]);  // Q(eps) w
  Vec4<T> out = c * eps + (2.0 * s_over_w) * rate;
  return out / out.norm();
}

/// The corrected body rates and specific forces of readings[first..last] (the lever
/// arm's omega_dot by central differences, one-sided at the ends).
template <typename T>
void CorrectedImu(const std::vector<KinematicImuReading>& readings, std::size_t first,
                  std::size_t last, const KinematicMounting& mount, const KinematicImuErrors<T>& e,
                  std::vector<Vec3<T>>* omega, std::vector<Vec3<T>>* f,
                  std::vector<Vec3<T>>* lever) {
  const std::size_t n = last - first + 1;
  omega->resize(n);
  f->resize(n);
  lever->assign(n, Vec3<T>::Zero());
  const Mat3<T> m = e.misalignment * mount.body_from_sensor.cast<T>();
  for (std::size_t k = 0; k < n; ++k) {
    const KinematicImuReading& in = readings[first + k];
    Vec3<T> g, a;
    for (int i = 0; i < 3; ++i) {
      g[i] = (T(in.gyro_rad_s[i]) - e.gyro_bias[i]) / (1.0 + e.gyro_scale[i]);
      a[i] = (T(in.accel_m_s2[i]) - e.accel_bias[i]) / (1.0 + e.accel_scale[i]);
    }
    (*omega)[k] = m * g;
    (*f)[k] = m * a;
  }
  const bool moving = !mount.lever_arm_by_reading.empty();
  if ((!moving && mount.lever_arm_body_m.isZero(0.0)) || n < 2) return;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3<T> r = (moving ? mount.lever_arm_by_reading[first + k] : mount.lever_arm_body_m)
                          .template cast<T>();
    const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == n ? n - 1 : k + 1;
    const double dt = readings[first + b].t_s - readings[first + a].t_s;
    const Vec3<T> w_dot = ((*omega)[b] - (*omega)[a]) / dt;
    const Vec3<T>& w = (*omega)[k];
    (*lever)[k] = w_dot.cross(r) + w.cross(w.cross(r));
    (*f)[k] -= (*lever)[k];
  }
}

/// Integrates the kinematic equations over readings[first..last] from the state at
/// readings[first] (r0, v0, eps0); one point per reading. With `rail`, the path
/// starts on it (v0's component along it is the speed there; at rest before
/// lift-off).
template <typename T>
void IntegrateKinematic(const std::vector<KinematicImuReading>& readings, std::size_t first,
                        std::size_t last, const KinematicMounting& mount,
                        const KinematicImuErrors<T>& e, const Vec3<T>& r0, const Vec3<T>& v0,
                        const Vec4<T>& eps0, double g_m_s2, std::vector<KinematicPoint<T>>* out,
                        const KinematicRail* rail = nullptr) {
  std::vector<Vec3<T>> omega, f, lever;
  CorrectedImu(readings, first, last, mount, e, &omega, &f, &lever);
  const std::size_t n = last - first + 1;
  out->resize(n);
  Vec3<T> gravity(T(0), T(0), T(g_m_s2));
  KinematicPoint<T>& p0 = (*out)[0];
  p0.t_s = T(readings[first].t_s) + e.time_offset_s;
  p0.r_planet_m = r0;
  p0.v_planet_m_s = v0;
  p0.eps = eps0 / eps0.norm();
  p0.t_bp = dynamics::BodyToPlanetFromQuaternion<T>(p0.eps);
  p0.omega_body_rad_s = omega[0];
  p0.f_body_m_s2 = f[0];
  p0.lever_arm_m_s2 = lever[0];
  Vec3<T> a_prev = p0.t_bp * f[0] + gravity;
  // The rail: its direction, the travel along it and the speed.
  const Vec3<T> u = p0.t_bp.col(0);
  T travel_m = T(0), speed_m_s = T(0);
  if (rail != nullptr) {
    const bool at_rest = readings[first].t_s < rail->liftoff_s;
    speed_m_s = at_rest ? T(0) : u.dot(v0);
    if (dynamics::ScalarPart(speed_m_s) < 0.0) speed_m_s = T(0);
    p0.v_planet_m_s = speed_m_s * u;
    p0.rail = rail->remaining_m > 0.0 ? (at_rest ? RailPhase::kAtRest : RailPhase::kOnRail)
                                      : RailPhase::kFree;
  }
  for (std::size_t k = 1; k < n; ++k) {
    const KinematicPoint<T>& a = (*out)[k - 1];
    KinematicPoint<T>& b = (*out)[k];
    const double h = readings[first + k].t_s - readings[first + k - 1].t_s;
    b.t_s = T(readings[first + k].t_s) + e.time_offset_s;
    b.omega_body_rad_s = omega[k];
    b.f_body_m_s2 = f[k];
    b.lever_arm_m_s2 = lever[k];
    b.eps = TurnedQuaternion<T>(a.eps, 0.5 * (omega[k - 1] + omega[k]), h);
    b.t_bp = dynamics::BodyToPlanetFromQuaternion<T>(b.eps);
    const Vec3<T> a_next = b.t_bp * f[k] + gravity;
    if (a.rail == RailPhase::kFree) {
      b.v_planet_m_s = a.v_planet_m_s + (0.5 * h) * (a_prev + a_next);
      b.r_planet_m = a.r_planet_m + h * a.v_planet_m_s + (h * h / 6.0) * (2.0 * a_prev + a_next);
    } else if (readings[first + k].t_s < rail->liftoff_s ||
               (a.rail == RailPhase::kAtRest &&
                dynamics::ScalarPart(u.dot(a_next)) <= rail->start_threshold_m_s2)) {
      // At rest: before lift-off the stop holds it, and after until the acceleration
      // along the rail clearly starts (the noise of a reading at rest is not motion).
      b.v_planet_m_s = Vec3<T>::Zero();
      b.r_planet_m = a.r_planet_m;
      b.rail = RailPhase::kAtRest;
    } else {
      // Along the rail, the same trapezoid and cubic in s; from rest the acceleration
      // before lift-off is the stop's (0), and the speed does not go below 0.
      const T au_prev = a.rail == RailPhase::kAtRest ? T(0) : u.dot(a_prev);
      const T au_next = u.dot(a_next);
      T next_speed = speed_m_s + (0.5 * h) * (au_prev + au_next);
      T step = h * speed_m_s + (h * h / 6.0) * (2.0 * au_prev + au_next);
      if (dynamics::ScalarPart(next_speed) < 0.0) next_speed = T(0);
      if (dynamics::ScalarPart(step) < 0.0) step = T(0);
      travel_m += step;
      speed_m_s = next_speed;
      b.v_planet_m_s = speed_m_s * u;
      b.r_planet_m = a.r_planet_m + step * u;
      // The last button leaves the rail: free from this point on. Still at the stop
      // (the thrust below the weight's share along the rail), at rest: the stop's
      // reaction is then in the axial reading.
      const bool at_stop =
          dynamics::ScalarPart(speed_m_s) <= 0.0 && dynamics::ScalarPart(step) <= 0.0;
      b.rail = dynamics::ScalarPart(travel_m) >= rail->remaining_m
                   ? RailPhase::kFree
                   : (at_stop ? RailPhase::kAtRest : RailPhase::kOnRail);
    }
    a_prev = a_next;
  }
}

/// The kinematic point at time t (s) between the points k and k+1 of `path` (linear in
/// position and velocity, a normalised linear blend of the quaternions): at 100 Hz the
/// position's error is h^2 |a| / 8, 0.4 mm at 3 g.
/// With `attitude` false only the time, position, velocity and rail phase are set:
/// what the position, pressure and air-data rows read (the airspeed is the norm of
/// the planet-axis air velocity, which needs no rotation), so that the fit's rows do
/// not make a T_BP per row.
template <typename T>
KinematicPoint<T> InterpolatedPoint(const std::vector<KinematicPoint<T>>& path, std::size_t k,
                                    double t_s, bool attitude = true) {
  if (k + 1 >= path.size()) return path.back();
  const KinematicPoint<T>& a = path[k];
  const KinematicPoint<T>& b = path[k + 1];
  const T s = (T(t_s) - a.t_s) / (b.t_s - a.t_s);
  KinematicPoint<T> p;
  p.t_s = T(t_s);
  p.r_planet_m = a.r_planet_m + s * (b.r_planet_m - a.r_planet_m);
  p.v_planet_m_s = a.v_planet_m_s + s * (b.v_planet_m_s - a.v_planet_m_s);
  p.rail = a.rail;
  if (!attitude) return p;
  Vec4<T> e = a.eps + s * (b.eps - a.eps);
  p.eps = e / e.norm();
  p.t_bp = dynamics::BodyToPlanetFromQuaternion<T>(p.eps);
  p.omega_body_rad_s = a.omega_body_rad_s + s * (b.omega_body_rad_s - a.omega_body_rad_s);
  p.f_body_m_s2 = a.f_body_m_s2 + s * (b.f_body_m_s2 - a.f_body_m_s2);
  p.lever_arm_m_s2 = a.lever_arm_m_s2 + s * (b.lever_arm_m_s2 - a.lever_arm_m_s2);
  return p;
}

/// The index k of the point at or before t_s (by the points' scalar times; 0 before
/// the first).
template <typename T>
std::size_t PointBefore(const std::vector<KinematicPoint<T>>& path, double t_s) {
  std::size_t lo = 0, hi = path.size();
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (dynamics::ScalarPart(path[mid].t_s) <= t_s)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

/// The 13-state of a kinematic point (eq 22 inverted for the body velocity), for the
/// sensor models that read one (the static port, aerofit/estimation/flight/static_source.hpp).
template <typename T>
dynamics::QuaternionState<T> StateOfPoint(const KinematicPoint<T>& p) {
  dynamics::QuaternionState<T> x;
  x.template segment<3>(dynamics::kPositionIndex) = p.r_planet_m;
  x.template segment<3>(dynamics::kVelocityIndex) = p.t_bp.transpose() * p.v_planet_m_s;
  x.template segment<3>(dynamics::kRateIndex) = p.omega_body_rad_s;
  x.template segment<4>(dynamics::kAttitudeIndex) = p.eps;
  return x;
}

/// A function of the altitude alone as a Jet of the fit: its value and slope d/dh
/// at the altitude's value, by the chain rule f(h) + f'(h) dh. The same value and
/// derivative as the function evaluated on the Jet; for a double, the value.
template <typename T>
T OfAltitude(const T& h_m, double value, double slope) {
  if constexpr (std::is_same_v<T, double>) {
    return value;
  } else {
    T out(value);
    out.v = slope * h_m.v;
    return out;
  }
}

/// The atmosphere and the wind at the altitude h: what the fit holds (the day's
/// tables; the kinematic mode holds the wind, docs/kinematic.md). For a Jet they are
/// evaluated once in double, with their slopes (a one-derivative Jet through the
/// atmosphere's own code, the wind's shear), and carried by OfAltitude: the wind's
/// nodes cast to Jets made each interpolation a Jet polynomial of constant nodes,
/// and the wind and the atmosphere were a quarter of the fit's time on the Hedy
/// coast (docs/performance.md).
/// The same kind of Jet with one derivative (a slope d/dh), named without Ceres:
/// aerofit/data/motor.hpp includes this header, and aerofit_data does not link Ceres.
template <typename J>
struct WithOneDerivative;
template <template <typename, int> class Jet, typename S, int N>
struct WithOneDerivative<Jet<S, N>> {
  using type = Jet<S, 1>;
};

template <typename T>
struct KinematicAltitudeAir {
  T density_kg_m3, speed_of_sound_m_s;
  Vec3<T> wind_planet_m_s;
};

template <typename T>
KinematicAltitudeAir<T> AirAtAltitude(const dynamics::Atmosphere& atmosphere,
                                      const dynamics::Wind<double>& wind, const T& h_m) {
  KinematicAltitudeAir<T> out;
  if constexpr (std::is_same_v<T, double>) {
    const dynamics::AtmosphereSample<double> air = atmosphere.Evaluate(h_m);
    out.density_kg_m3 = air.density_kg_m3;
    out.speed_of_sound_m_s = air.speed_of_sound_m_s;
    out.wind_planet_m_s =
        wind.IsZero() ? Vec3<double>::Zero() : wind.Evaluate(h_m).velocity_planet_m_s;
  } else {
    using Slope = typename WithOneDerivative<T>::type;
    const double h = dynamics::ScalarPart(h_m);
    const dynamics::AtmosphereSample<Slope> air = atmosphere.Evaluate(Slope(h, 0));
    out.density_kg_m3 = OfAltitude(h_m, air.density_kg_m3.a, air.density_kg_m3.v[0]);
    out.speed_of_sound_m_s = OfAltitude(h_m, air.speed_of_sound_m_s.a, air.speed_of_sound_m_s.v[0]);
    if (wind.IsZero()) {
      out.wind_planet_m_s = Vec3<T>::Zero();
    } else {
      const dynamics::WindSample<double> w = wind.Evaluate(h);
      for (int i = 0; i < 3; ++i)
        out.wind_planet_m_s[i] = OfAltitude(h_m, w.velocity_planet_m_s[i], w.shear_planet_per_s[i]);
    }
  }
  return out;
}

/// The atmosphere's static pressure at h, as AirAtAltitude carries its fields.
template <typename T>
T PressureAtAltitude(const dynamics::Atmosphere& atmosphere, const T& h_m) {
  if constexpr (std::is_same_v<T, double>) {
    return atmosphere.Pressure(h_m);
  } else {
    using Slope = typename WithOneDerivative<T>::type;
    const Slope p = atmosphere.Pressure(Slope(dynamics::ScalarPart(h_m), 0));
    return OfAltitude(h_m, p.a, p.v[0]);
  }
}

/// The air the vehicle flies through at a kinematic point: the aerodynamic force of
/// the model's database (eqs 40-43, 64-65), Mach, dynamic pressure, total angle of
/// attack and airspeed of the air-relative velocity v_P - W_P(h). The wind is the
/// double model's (held), the database the model's (its free terms the fit's).
template <typename T>
struct KinematicAir {
  Vec3<T> force_aero_body_n;
  T mach, dynamic_pressure_pa, alpha_total_rad, airspeed_m_s;
};

template <typename T>
KinematicAir<T> AirAtPoint(const dynamics::VehicleModel<T>& model,
                           const dynamics::Wind<double>& wind, const KinematicPoint<T>& p) {
  const T h = -p.r_planet_m[2];
  KinematicAltitudeAir<T> air = AirAtAltitude(model.atmosphere, wind, h);
  if (model.scale_density) air.density_kg_m3 *= model.density_scale;
  Vec3<T> v_air_planet = p.v_planet_m_s;
  if (!wind.IsZero()) v_air_planet -= air.wind_planet_m_s;
  const Vec3<T> v_air = p.t_bp.transpose() * v_air_planet;
  const dynamics::FlowState<T> flow =
      dynamics::MakeFlowState(v_air, air.density_kg_m3, air.speed_of_sound_m_s, false);
  const dynamics::StaticCoefficients<T> c =
      dynamics::ComputeStaticCoefficients(model.aero, flow, model.r_cm_m);
  KinematicAir<T> out;
  out.force_aero_body_n =
      dynamics::AeroForceBody(model.aero, flow, c, v_air, p.omega_body_rad_s[0]);
  out.mach = flow.mach;
  out.dynamic_pressure_pa = flow.dynamic_pressure_pa;
  out.alpha_total_rad = flow.angles.alpha_total_rad;
  out.airspeed_m_s = v_air.norm();
  return out;
}

/// The airspeed at a kinematic point, |v_P - W_P(h)|: AirAtPoint's, without the
/// rotation to body axes (the norm is the same in both).
template <typename T>
T AirspeedAtPoint(const dynamics::Atmosphere& atmosphere, const dynamics::Wind<double>& wind,
                  const KinematicPoint<T>& p) {
  if (wind.IsZero()) return p.v_planet_m_s.norm();
  const KinematicAltitudeAir<T> air = AirAtAltitude(atmosphere, wind, T(-p.r_planet_m[2]));
  return (p.v_planet_m_s - air.wind_planet_m_s).norm();
}

}  // namespace aerofit::estimation

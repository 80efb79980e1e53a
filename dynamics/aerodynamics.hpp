// Aerodynamic force and moment in body axes (lecture eqs 58-65, 78-87).
//
// Split in two because of the lecture's "Case 2": the force depends on the state
// only, so u', v', w' can be computed first; the moment also depends linearly on
// alpha_dot and beta_dot (eqs 62-63), which come from u', v', w' (eqs 74-75).
#pragma once

#include "aerofit/dynamics/aero_database.hpp"
#include "dynamics/wind_angles.hpp"

namespace aerofit::dynamics {

/// Flow at the vehicle: wind angles, density, speed of sound.
template <typename T>
struct FlowState {
  WindAngles<T> angles;
  T density_kg_m3;
  T speed_of_sound_m_s;
  T mach;
  T dynamic_pressure_pa;  // eq (65)
  CurvePoint<T> point;
};

template <typename T>
AEROFIT_ALWAYS_INLINE FlowState<T> MakeFlowState(const Vec3<T>& v_body_m_s, const T& rho,
                                                 const T& a, bool with_clock_angle = true) {
  FlowState<T> f;
  f.angles = ComputeWindAngles(v_body_m_s, with_clock_angle);
  f.density_kg_m3 = rho;
  f.speed_of_sound_m_s = a;
  f.mach = f.angles.airspeed_m_s / a;
  f.dynamic_pressure_pa = 0.5 * rho * f.angles.airspeed_m_s * f.angles.airspeed_m_s;
  f.point = {f.angles.alpha_rad, f.angles.beta_rad, f.angles.alpha_total_rad, f.mach};
  return f;
}

/// Static coefficients in body axes at the centre of mass.
template <typename T>
struct StaticCoefficients {
  T c_a, c_y, c_n_force;  // force: F_A = q S (-C_A, C_Y, -C_N), eqs (58)-(60)
  T c_l, c_m, c_n;        // moment about the CM, normalised by q S D (axisymmetric)
                          // or by q S l_axis (body-axis model)
};

/// Static coefficients. For the axisymmetric model: eqs (82)-(87) with the centre of
/// mass at r_CM = (xi, eta, zeta) from the model origin O (eq 85 as corrected).
template <typename T>
AEROFIT_ALWAYS_INLINE StaticCoefficients<T> ComputeStaticCoefficients(
    const AeroDatabase<T>& db, const FlowState<T>& f, const Eigen::Vector3d& r_cm_m) {
  StaticCoefficients<T> s;
  if (db.static_model == StaticModel::kBodyAxes) {
    s.c_a = db.c_a.Evaluate(f.point);
    s.c_y = db.c_y.Evaluate(f.point);
    s.c_n_force = db.c_n_force.Evaluate(f.point);
    s.c_l = db.c_l.Evaluate(f.point);
    s.c_m = db.c_m.Evaluate(f.point);
    s.c_n = db.c_n.Evaluate(f.point);
    return s;
  }
  const T c_at = db.c_a_t.Evaluate(f.point);
  const T c_nt = db.c_n_t.Evaluate(f.point);
  const T c_l0t = db.c_l0_t.IsZero() ? T(0) : db.c_l0_t.Evaluate(f.point);
  const T c_m0t = db.c_m0_t.Evaluate(f.point);
  const T& cph = f.angles.cos_phi_alpha_total;
  const T& sph = f.angles.sin_phi_alpha_total;
  const double d = db.reference_length_m;
  const double xi = r_cm_m[0] / d, eta = r_cm_m[1] / d, zeta = r_cm_m[2] / d;
  s.c_a = c_at;                                           // eq (82)
  s.c_y = -c_nt * sph;                                    // eq (83)
  s.c_n_force = c_nt * cph;                               // eq (84)
  s.c_l = c_l0t + s.c_n_force * eta + s.c_y * zeta;       // eq (85), corrected: eta / D
  s.c_m = c_m0t * cph - s.c_n_force * xi + s.c_a * zeta;  // eq (86)
  s.c_n = -c_m0t * sph - s.c_y * xi - s.c_a * eta;        // eq (87)
  return s;
}

/// Aerodynamic force in body axes, N. eqs (58)-(60), plus the Magnus force
/// (axisymmetric model, McCoy's convention: (rho S D p / (2 k)) C_Y_p_alpha (V x x_B)
/// = q S (p D / (k V)) C_Y_p_alpha (0, w/V, -v/V); docs/model.md, "Magnus").
template <typename T>
AEROFIT_ALWAYS_INLINE Vec3<T> AeroForceBody(const AeroDatabase<T>& db, const FlowState<T>& f,
                                            const StaticCoefficients<T>& s,
                                            const Vec3<T>& v_body_m_s, const T& p_rad_s) {
  const T qs = f.dynamic_pressure_pa * db.reference_area_m2;
  Vec3<T> force(-qs * s.c_a, qs * s.c_y, -qs * s.c_n_force);
  if (!db.c_y_p_alpha.IsZero()) {
    // q S (p D / (k V)) (w / V) = (rho / 2) S D p w / k: finite as V -> 0.
    const T g = (0.5 * db.reference_area_m2 * db.reference_length_m / db.RateDivisor()) *
                f.density_kg_m3 * p_rad_s * db.c_y_p_alpha.Evaluate(f.point);
    force[1] += g * v_body_m_s[2];
    force[2] -= g * v_body_m_s[1];
  }
  return force;
}

/// Aerodynamic moment about the centre of mass in body axes, N m. eqs (61)-(63)
///
/// The rate terms q S l C (rate/k)(l/V) are written (rho V / 2) S l^2 C rate / k,
/// which is the same number and stays finite as V -> 0.
///
/// With DampingRates::kNonRolling (the default) the damping terms take the rates of
/// the non-rolling frame, alpha_dot + p beta and beta_dot - p alpha (docs/model.md,
/// "Damping rates of a rolling body"); the Magnus moment is
/// (rho S D^2 p / (2 k)) C_n_p_alpha (x_B x (V x x_B)) = q S D (p D/(k V)) C_n_p_alpha
/// (0, v/V, w/V) (McCoy's convention, docs/model.md, "Magnus").
template <typename T>
AEROFIT_ALWAYS_INLINE Vec3<T> AeroMomentBody(const AeroDatabase<T>& db, const FlowState<T>& f,
                                             const StaticCoefficients<T>& s,
                                             const Vec3<T>& omega_body_rad_s,
                                             const T& alpha_dot_rad_s, const T& beta_dot_rad_s,
                                             const Vec3<T>& v_body_m_s) {
  const T& p = omega_body_rad_s[0];
  const T& q = omega_body_rad_s[1];
  const T& r = omega_body_rad_s[2];
  const double area = db.reference_area_m2;
  const T qs = f.dynamic_pressure_pa * area;
  // Static moments: the axisymmetric model's coefficients are normalised by D
  // (eqs 85-87); the body-axis model's by each axis' length.
  const bool axi = db.static_model == StaticModel::kAxisymmetric;
  const double d = db.reference_length_m;
  const double l_roll = db.roll_length_m, l_pitch = db.pitch_length_m, l_yaw = db.yaw_length_m;
  Vec3<T> m(qs * (axi ? d : l_roll) * s.c_l, qs * (axi ? d : l_pitch) * s.c_m,
            qs * (axi ? d : l_yaw) * s.c_n);
  // Dynamic terms: (rho V / 2) S l^2 / k times coefficient times rate.
  const T half_rho_v = 0.5 * f.density_kg_m3 * f.angles.airspeed_m_s;
  const double k = db.RateDivisor();
  const T g_roll = half_rho_v * (area * l_roll * l_roll / k);
  const T g_pitch = half_rho_v * (area * l_pitch * l_pitch / k);
  const T g_yaw = half_rho_v * (area * l_yaw * l_yaw / k);
  if (!db.c_lp.IsZero()) m[0] += g_roll * db.c_lp.Evaluate(f.point) * p;  // eq (61)
  // The damping terms and their angle rates (docs/model.md, "Damping rates of a
  // rolling body"), computed only for a database that has them (hot path in Jets).
  const bool pitch_damping = !db.c_m_q_plus_alpha_dot.IsZero();
  const bool yaw_damping = !db.c_n_r_minus_beta_dot.IsZero();
  if (pitch_damping || yaw_damping) {
    T alpha_dot = alpha_dot_rad_s, beta_dot = beta_dot_rad_s;
    if (db.damping_rates == DampingRates::kNonRolling) {
      alpha_dot += p * f.angles.beta_rad;
      beta_dot -= p * f.angles.alpha_rad;
    } else if (db.damping_rates == DampingRates::kAeroballistic) {
      // s = (v/V, w/V) = (sin beta, sin alpha cos beta), and its rate from eqs
      // (74)-(75)'s exact alpha_dot, beta_dot: s_v' = cos beta beta_dot, s_w' = cos
      // alpha cos beta alpha_dot - sin alpha sin beta beta_dot; then the rate in the
      // non-rolling frame, s' + p e_x x s.
      const T& u = v_body_m_s[0];
      const T& v = v_body_m_s[1];
      const T& w = v_body_m_s[2];
      const T& speed = f.angles.airspeed_m_s;
      const T uw = sqrt(u * u + w * w);
      if (ScalarPart(uw) > 0.0 && ScalarPart(speed) > 0.0) {
        const T inv_v = 1.0 / speed;
        const T s_v = v * inv_v, s_w = w * inv_v;
        const T ds_v = (uw * inv_v) * beta_dot_rad_s;
        const T ds_w = (u * inv_v) * alpha_dot_rad_s - (w / uw) * s_v * beta_dot_rad_s;
        alpha_dot = ds_w + p * s_v;
        beta_dot = ds_v - p * s_w;
      }
    }
    if (pitch_damping)  // eq (62)
      m[1] += g_pitch * db.c_m_q_plus_alpha_dot.Evaluate(f.point) * ((q + alpha_dot) * 0.5);
    if (yaw_damping)  // eq (63), corrected
      m[2] += g_yaw * db.c_n_r_minus_beta_dot.Evaluate(f.point) * ((r - beta_dot) * 0.5);
  }
  if (!db.c_n_p_alpha.IsZero()) {  // Magnus moment: (rho / 2) S D^2 p C (v, w) / k
    const T g = (0.5 * area * d * d / k) * f.density_kg_m3 * p * db.c_n_p_alpha.Evaluate(f.point);
    m[1] += g * v_body_m_s[1];
    m[2] += g * v_body_m_s[2];
  }
  if (!db.c_mq.IsZero()) m[1] += g_pitch * db.c_mq.Evaluate(f.point) * q;
  if (!db.c_nr.IsZero()) m[2] += g_yaw * db.c_nr.Evaluate(f.point) * r;
  return m;
}

/// True when the moment depends on alpha_dot or beta_dot (lecture "Case 2").
template <typename T>
bool MomentDependsOnAngleRates(const AeroDatabase<T>& db) {
  return !db.c_m_q_plus_alpha_dot.IsZero() || !db.c_n_r_minus_beta_dot.IsZero();
}

}  // namespace aerofit::dynamics

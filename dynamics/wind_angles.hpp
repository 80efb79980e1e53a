// Relative-wind quantities: airspeed, dynamic pressure, alpha, beta, alpha_T,
// phi_alphaT, and their time derivatives (lecture eqs 64-77), Mach number, and the
// flight-path angle (eq 88).
//
// Undefined angles (the lecture, "Relative Wind Angles"): where u = w = 0 alpha is
// undefined, where V = 0 beta and alpha_T are, and where v = w = 0 phi_alphaT is.
// aerofit defines them there as follows, so that no NaN is produced (a body at rest,
// as in NESC cases 03 and 06, is an ordinary state):
//   - V < kMinAirspeed: alpha = beta = alpha_T = phi_alphaT = 0 and their rates 0;
//     all aerodynamic forces and moments carry a factor q_inf = rho V^2 / 2 (or
//     rho V / 2 for the rate terms) and so vanish continuously.
//   - u^2 + w^2 < (kMinAirspeed)^2 (flow purely along y): alpha = 0, alpha_dot = 0,
//     beta = +-pi/2 exactly (constant).
//   - v^2 + w^2 < (kMinAirspeed)^2 (flow along the axis): phi_alphaT = 0 with
//     cos = 1, sin = 0, and its rate 0; alpha_T = 0 or pi.
#pragma once

#include "aerofit/dynamics/rotation.hpp"

namespace aerofit::dynamics {

/// Below this airspeed (m/s) the wind angles are defined as zero (see above).
inline constexpr double kMinAirspeed_m_s = 1e-9;

template <typename T>
struct WindAngles {
  T airspeed_m_s;         // V_inf, eq (64)
  T alpha_rad;            // eq (66)
  T beta_rad;             // eq (67)
  T alpha_total_rad;      // alpha_T, eq (68)
  T phi_alpha_total_rad;  // phi_alphaT, eq (69)
  T cos_phi_alpha_total;  // w / sqrt(v^2 + w^2), without a trig call
  T sin_phi_alpha_total;  // v / sqrt(v^2 + w^2)
  // The velocity-only factors of eqs (74)-(75), 1 / (u^2 + w^2) and
  // 1 / (V^2 sqrt(u^2 + w^2)), 0 where alpha is undefined. Computed here, before
  // u', v', w' are known, so that their divisions run beside the angles' and not on
  // the right-hand side's critical path (Case 2: the rates wait for u', v', w').
  T inv_uw2;
  T inv_v2_uw;
};

/// \param[in] v_body_m_s       (u, v, w), m/s
/// \param[in] with_clock_angle compute phi_alphaT itself (an atan2); the right-hand
///            side needs only its cosine and sine and skips it for speed.
template <typename T>
AEROFIT_ALWAYS_INLINE WindAngles<T> ComputeWindAngles(const Vec3<T>& v_body_m_s,
                                                      bool with_clock_angle = true) {
  const T& u = v_body_m_s[0];
  const T& v = v_body_m_s[1];
  const T& w = v_body_m_s[2];
  const double tiny2 = kMinAirspeed_m_s * kMinAirspeed_m_s;
  WindAngles<T> a;
  const T v2 = u * u + v * v + w * w;
  if (ScalarPart(v2) < tiny2) {
    const T zero(0);
    a = {sqrt(v2 + T(tiny2)) - T(kMinAirspeed_m_s), zero, zero, zero, zero, T(1), zero, zero, zero};
    return a;
  }
  a.airspeed_m_s = sqrt(v2);  // eq (64)
  const T uw2 = u * u + w * w;
  // 1 / u, divided while the squares and roots below are computed: alpha and alpha_T
  // are then atans of products (the critical path runs through alpha_T). Double only:
  // a Jet's atan takes y / x itself, and Atan2WithInverse ignores inv_u there.
  T inv_u{};
  if constexpr (std::is_same_v<T, double>) inv_u = 1.0 / u;
  a.alpha_rad = (ScalarPart(uw2) < tiny2) ? T(0) : Atan2WithInverse(w, u, inv_u);  // eq (66)
  // beta = asin(v/V), eq (67), written as atan2(v, sqrt(u^2 + w^2)) (same value):
  // asin has an infinite slope at v/V = +-1, which loses digits near +-90 deg and
  // gives 0 * inf = NaN in Jet derivative parts where u = w = 0. On u = w = 0
  // itself beta is +-pi/2 exactly, held constant like alpha there.
  if (ScalarPart(uw2) < tiny2) {
    a.beta_rad = T(ScalarPart(v) >= 0.0 ? M_PI / 2 : -M_PI / 2);
    a.inv_uw2 = a.inv_v2_uw = T(0);
  } else {
    const T uw = sqrt(uw2);
    a.beta_rad = Atan2(v, uw);  // eq (67)
    a.inv_uw2 = 1.0 / uw2;
    a.inv_v2_uw = 1.0 / (v2 * uw);
  }
  const T vw2 = v * v + w * w;
  if (ScalarPart(vw2) < tiny2) {
    a.alpha_total_rad = (ScalarPart(u) >= 0.0) ? T(0) : T(M_PI);
    a.phi_alpha_total_rad = T(0);
    a.cos_phi_alpha_total = T(1);
    a.sin_phi_alpha_total = T(0);
  } else {
    const T vw = sqrt(vw2);
    // alpha_T = acos(u/V), eq (68), written as atan2 (same value, well conditioned
    // near 0 and pi where acos loses digits and its derivative is infinite).
    a.alpha_total_rad = Atan2WithInverse(vw, u, inv_u);
    a.phi_alpha_total_rad = with_clock_angle ? atan2(v, w) : T(0);  // eq (69)
    const T inv_vw = 1.0 / vw;                                      // one division for both
    a.cos_phi_alpha_total = w * inv_vw;
    a.sin_phi_alpha_total = v * inv_vw;
  }
  return a;
}

template <typename T>
struct WindAngleRates {
  T alpha_dot_rad_s;
  T beta_dot_rad_s;
  T alpha_total_dot_rad_s;
  T phi_alpha_total_dot_rad_s;
};

/// Rates of the wind angles from (u, v, w), their derivatives and the angles
/// computed from (u, v, w) by ComputeWindAngles. eqs (74)-(77)
/// \param[in] with_total  also alpha_T' and phi_alphaT' (eqs 76-77); the
///            right-hand side needs only alpha' and beta' and skips them for speed.
template <typename T>
AEROFIT_ALWAYS_INLINE WindAngleRates<T> ComputeWindAngleRates(const WindAngles<T>& a,
                                                              const Vec3<T>& v_body_m_s,
                                                              const Vec3<T>& dv_body_m_s2,
                                                              bool with_total = true) {
  const T& u = v_body_m_s[0];
  const T& v = v_body_m_s[1];
  const T& w = v_body_m_s[2];
  const T& du = dv_body_m_s2[0];
  const T& dv = dv_body_m_s2[1];
  const T& dw = dv_body_m_s2[2];
  const double tiny2 = kMinAirspeed_m_s * kMinAirspeed_m_s;
  WindAngleRates<T> r{T(0), T(0), T(0), T(0)};
  const T v2 = u * u + v * v + w * w;
  if (ScalarPart(v2) < tiny2) return r;
  const T uw2 = u * u + w * w;
  const T v_dot_dv = u * du + v * dv + w * dw;
  if (ScalarPart(uw2) >= tiny2) {
    r.alpha_dot_rad_s = (u * dw - du * w) * a.inv_uw2;          // eq (74)
    r.beta_dot_rad_s = (dv * v2 - v * v_dot_dv) * a.inv_v2_uw;  // eq (75)
  }
  const T vw2 = v * v + w * w;
  if (with_total && ScalarPart(vw2) >= tiny2) {
    r.alpha_total_dot_rad_s = (u * v_dot_dv - du * v2) / (v2 * sqrt(vw2));  // eq (76)
    r.phi_alpha_total_dot_rad_s = (dv * w - v * dw) / vw2;                  // eq (77)
  }
  return r;
}

/// The same from (u, v, w) and their derivatives alone. eqs (74)-(77)
template <typename T>
WindAngleRates<T> ComputeWindAngleRates(const Vec3<T>& v_body_m_s, const Vec3<T>& dv_body_m_s2,
                                        bool with_total = true) {
  return ComputeWindAngleRates(ComputeWindAngles(v_body_m_s, false), v_body_m_s, dv_body_m_s2,
                               with_total);
}

/// (alpha, beta) from (alpha_T, phi_alphaT). eqs (70)-(71), (71) as corrected in the
/// errata: beta = asin(sin alpha_T sin phi_alphaT).
template <typename T>
void AlphaBetaFromTotal(const T& alpha_t, const T& phi_at, T* alpha, T* beta) {
  *alpha = atan2(sin(alpha_t) * cos(phi_at), cos(alpha_t));  // eq (70)
  *beta = asin(sin(alpha_t) * sin(phi_at));                  // eq (71), corrected
}

/// (alpha_T, phi_alphaT) from (alpha, beta). eqs (72)-(73)
template <typename T>
void TotalFromAlphaBeta(const T& alpha, const T& beta, T* alpha_t, T* phi_at) {
  *alpha_t = acos(cos(alpha) * cos(beta));             // eq (72)
  *phi_at = atan2(sin(beta), sin(alpha) * cos(beta));  // eq (73)
}

/// Body-axis velocity from airspeed and (alpha, beta): u = V cos a cos b,
/// v = V sin b, w = V sin a cos b (inverse of eqs 64, 66, 67).
template <typename T>
Vec3<T> VelocityFromAlphaBeta(const T& airspeed, const T& alpha, const T& beta) {
  return Vec3<T>(airspeed * cos(alpha) * cos(beta), airspeed * sin(beta),
                 airspeed * sin(alpha) * cos(beta));
}

/// Flight-path angle from the planet-frame velocity. eq (88), gamma > 0 climbing.
template <typename T>
T FlightPathAngle(const Vec3<T>& v_planet_m_s) {
  const T horiz2 = v_planet_m_s[0] * v_planet_m_s[0] + v_planet_m_s[1] * v_planet_m_s[1];
  if (ScalarPart(horiz2) + ScalarPart(v_planet_m_s[2]) * ScalarPart(v_planet_m_s[2]) <
      kMinAirspeed_m_s * kMinAirspeed_m_s)
    return T(0);
  return atan2(-v_planet_m_s[2], sqrt(horiz2 + T(1e-300)));
}

}  // namespace aerofit::dynamics

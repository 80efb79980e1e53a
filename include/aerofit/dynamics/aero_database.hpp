// The aerodynamic database: reference geometry, rate non-dimensionalisation, and the
// static and dynamic coefficient curves (lecture eqs 58-63, 78-87).
#pragma once

#include <string>

#include "aerofit/dynamics/aero_curves.hpp"
#include "aerofit/dynamics/curve.hpp"
#include "aerofit/dynamics/rotation.hpp"

namespace aerofit::dynamics {

/// How body rates are made non-dimensional in the dynamic terms.
enum class RateNondim {
  kHalfLengthOverSpeed,  // p D / (2 V), the lecture's default, eqs (61)-(63)
  kLengthOverSpeed,      // p D / V
};

/// Which angle rates the damping terms C_m(q+alpha_dot) and C_n(r-beta_dot) use
/// (docs/model.md, "Damping rates of a rolling body").
enum class DampingRates {
  /// The rates of the non-rolling (aeroballistic) frame, as ranges define
  /// C_mq + C_m_alpha_dot: alpha_dot + p beta and beta_dot - p alpha. The default;
  /// at p = 0 it is the lecture's form.
  kNonRolling,
  /// The lecture's body-axis alpha_dot and beta_dot (eqs 74-75), which for a rolling
  /// body carry spurious moments proportional to the spin.
  kBodyAxes,
  /// McCoy's aeroballistic form: the rates, in the non-rolling frame, of the
  /// transverse components of the air velocity's direction (v/V, w/V), whose small-
  /// angle complex form v/V + i w/V is his complex yaw: (w/V)' + p v/V and
  /// (v/V)' - p w/V. kNonRolling to first order in the yaw; unlike it (whose angles,
  /// alpha = atan(w/u) and beta = asin(v/V), are not the components of one vector),
  /// the moment of a body of revolution then does not depend on its roll angle, so a
  /// spinning shell's flight can be integrated in the non-rolling frame at the
  /// yaw's step (docs/model.md, "The non-rolling frame").
  kAeroballistic,
};

/// The static-coefficient model.
enum class StaticModel {
  kBodyAxes,      // C_A, C_Y, C_N, C_l, C_m, C_n given directly in body axes, eqs (58)-(63)
  kAxisymmetric,  // C_AT, C_NT, C_l0T, C_m0T about the model origin O, eqs (78)-(87)
};

template <typename T>
struct AeroDatabase {
  // Reference geometry. D is the reference length of eqs (61)-(63) and (85)-(87);
  // the per-axis lengths (roll, pitch, yaw) default to D and multiply both the
  // static and the dynamic moment of their axis (the NESC brick uses the span for
  // roll and yaw and the chord for pitch).
  double reference_length_m = 1.0;
  double reference_area_m2 = 1.0;
  double roll_length_m = 1.0;
  double pitch_length_m = 1.0;
  double yaw_length_m = 1.0;
  RateNondim rate_nondim = RateNondim::kHalfLengthOverSpeed;
  DampingRates damping_rates = DampingRates::kNonRolling;
  StaticModel static_model = StaticModel::kAxisymmetric;

  // Body-axis static coefficients (kBodyAxes).
  Curve<T> c_a, c_y, c_n_force, c_l, c_m, c_n;
  // Axisymmetric static coefficients about the model origin O (kAxisymmetric),
  // functions of alpha_T: eqs (78)-(81).
  Curve<T> c_a_t, c_n_t, c_l0_t, c_m0_t;

  // Dynamic coefficients (about the centre of mass; they cannot be shifted).
  Curve<T> c_lp;                  // eq (61)
  Curve<T> c_m_q_plus_alpha_dot;  // C_m(q+alpha_dot), eq (62), of alpha
  Curve<T> c_n_r_minus_beta_dot;  // C_n(r-beta_dot), eq (63) as corrected, of beta
  // Pure body-rate damping (C_mq q, C_nr r, without the alpha_dot and beta_dot
  // parts), for vehicles specified that way (NESC case 03).
  Curve<T> c_mq;
  Curve<T> c_nr;
  // Magnus force and moment (axisymmetric model only), McCoy's sign convention, per
  // rad of alpha_T and per unit spin p D / (k V) (docs/model.md, "Magnus"):
  //   F = q S (p D / (k V)) C_Y_p_alpha (0,  w/V, -v/V)
  //   M = q S D (p D / (k V)) C_n_p_alpha (0,  v/V,  w/V)
  Curve<T> c_y_p_alpha;
  Curve<T> c_n_p_alpha;

  /// True when the database holds a Magnus term (a double database only).
  bool HasMagnus() const { return !c_y_p_alpha.IsZero() || !c_n_p_alpha.IsZero(); }

  /// Rate factor k: the dynamic terms use (rate) * length / (k V).
  double RateDivisor() const { return rate_nondim == RateNondim::kHalfLengthOverSpeed ? 2.0 : 1.0; }

  template <typename U>
  AeroDatabase<U> cast() const {
    AeroDatabase<U> d;
    d.reference_length_m = reference_length_m;
    d.reference_area_m2 = reference_area_m2;
    d.roll_length_m = roll_length_m;
    d.pitch_length_m = pitch_length_m;
    d.yaw_length_m = yaw_length_m;
    d.rate_nondim = rate_nondim;
    d.damping_rates = damping_rates;
    d.static_model = static_model;
    const auto& from = AeroCurves<T>();
    const auto& to = AeroCurves<U>();
    for (std::size_t k = 0; k < kAeroCurveCount; ++k)
      d.*(to[k].member) = (this->*(from[k].member)).template cast<U>();
    return d;
  }

  bool IsValid(std::string* error) const {
    if (!(reference_length_m > 0.0) || !(reference_area_m2 > 0.0) || !(roll_length_m > 0.0) ||
        !(pitch_length_m > 0.0) || !(yaw_length_m > 0.0)) {
      if (error) *error = "reference lengths and area must be positive";
      return false;
    }
    for (const AeroCurve<T>& c : AeroCurves<T>())
      if (!(this->*(c.member)).IsValid(error)) return false;
    if (static_model == StaticModel::kBodyAxes && HasMagnus()) {
      if (error)
        *error = std::string(!c_y_p_alpha.IsZero() ? "C_Y_p_alpha" : "C_n_p_alpha") +
                 ": the Magnus terms belong to the axisymmetric model; this database is "
                 "body_axes";
      return false;
    }
    return true;
  }
};

template <typename T>
const std::array<AeroCurve<T>, kAeroCurveCount>& AeroCurves() {
  using D = AeroDatabase<T>;
  using S = CurveSection;
  static const std::array<AeroCurve<T>, kAeroCurveCount> curves = {{
      {"C_A", &D::c_a, S::kBodyAxesStatic},
      {"C_Y", &D::c_y, S::kBodyAxesStatic},
      {"C_N", &D::c_n_force, S::kBodyAxesStatic},
      {"C_l", &D::c_l, S::kBodyAxesStatic},
      {"C_m", &D::c_m, S::kBodyAxesStatic},
      {"C_n", &D::c_n, S::kBodyAxesStatic},
      {"C_A_T", &D::c_a_t, S::kAxisymmetricStatic},
      {"C_N_T", &D::c_n_t, S::kAxisymmetricStatic},
      {"C_l0_T", &D::c_l0_t, S::kAxisymmetricStatic},
      {"C_m0_T", &D::c_m0_t, S::kAxisymmetricStatic},
      {"C_lp", &D::c_lp, S::kDynamic},
      {"C_m_q_plus_alpha_dot", &D::c_m_q_plus_alpha_dot, S::kDynamic},
      {"C_n_r_minus_beta_dot", &D::c_n_r_minus_beta_dot, S::kDynamic},
      {"C_mq", &D::c_mq, S::kDynamic},
      {"C_nr", &D::c_nr, S::kDynamic},
      {"C_Y_p_alpha", &D::c_y_p_alpha, S::kMagnus},
      {"C_n_p_alpha", &D::c_n_p_alpha, S::kMagnus},
  }};
  return curves;
}

}  // namespace aerofit::dynamics

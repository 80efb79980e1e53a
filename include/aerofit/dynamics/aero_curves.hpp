// The coefficient curves of an aero database, listed once (issue 12, "one curve
// registry"): the file key of each, the member it is, and where it belongs. The
// database's cast and IsValid, the database reader and writer, the fit case's `free`
// and the estimator's CurveId all iterate this list, so that a new coefficient is
// added here and nowhere else by hand.
#pragma once

#include <array>
#include <cstddef>

#include "aerofit/dynamics/curve.hpp"

namespace aerofit::dynamics {

template <typename T>
struct AeroDatabase;

/// Where a curve belongs: the database file's `static:` section of one model, or
/// its `dynamic:` section (the Magnus terms there belong to the axisymmetric model).
enum class CurveSection {
  kBodyAxesStatic,      // static: of a body_axes database, eqs (58)-(63)
  kAxisymmetricStatic,  // static: of an axisymmetric database, eqs (78)-(81)
  kDynamic,             // dynamic:, either model
  kMagnus,              // dynamic:, axisymmetric model only
};

template <typename T>
struct AeroCurve {
  const char* key;  // as in docs/aero-database.md, e.g. "C_m0_T"
  Curve<T> AeroDatabase<T>::*member;
  CurveSection section;
};

inline constexpr std::size_t kAeroCurveCount = 17;

/// Every curve, in the order of estimation::CurveId and of the files: body axes
/// (C_A, C_Y, C_N, C_l, C_m, C_n), axisymmetric (C_A_T, C_N_T, C_l0_T, C_m0_T),
/// dynamic (C_lp, C_m_q_plus_alpha_dot, C_n_r_minus_beta_dot, C_mq, C_nr), Magnus
/// (C_Y_p_alpha, C_n_p_alpha). Defined in aerofit/dynamics/aero_database.hpp.
template <typename T>
const std::array<AeroCurve<T>, kAeroCurveCount>& AeroCurves();

}  // namespace aerofit::dynamics

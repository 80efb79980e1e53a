// Which aero coefficients a fit frees: a curve of the database and the indices of
// its polynomial coefficients (or table nodes). Shared by all shots of a multiple fit.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "aerofit/dynamics/aero_database.hpp"

namespace aerofit::estimation {

/// The curves in the order of dynamics::AeroCurves() (aerofit/dynamics/aero_curves.hpp),
/// which gives each its key and member.
enum class CurveId {
  kCA,
  kCY,
  kCN,
  kCl,
  kCm,
  kCn,  // body-axis static
  kCAT,
  kCNT,
  kCl0T,
  kCm0T,  // axisymmetric static
  kClp,
  kCmqPlusAlphaDot,
  kCnrMinusBetaDot,
  kCmq,
  kCnr,  // dynamic
  kCYpAlpha,
  kCnpAlpha  // Magnus (axisymmetric)
};
static_assert(static_cast<std::size_t>(CurveId::kCnpAlpha) + 1 == dynamics::kAeroCurveCount,
              "CurveId lists every curve of dynamics::AeroCurves, in its order");

/// The database key of a curve (as in docs/aero-database.md), e.g. "C_m0_T".
const char* CurveKey(CurveId id);
/// The curve of that id; null for an unknown key.
bool CurveIdFromKey(const std::string& key, CurveId* id);

template <typename T>
dynamics::Curve<T>& CurveOf(dynamics::AeroDatabase<T>& db, CurveId id) {
  return db.*(dynamics::AeroCurves<T>()[static_cast<std::size_t>(id)].member);
}

template <typename T>
const dynamics::Curve<T>& CurveOf(const dynamics::AeroDatabase<T>& db, CurveId id) {
  return CurveOf(const_cast<dynamics::AeroDatabase<T>&>(db), id);
}

/// Term indices from kMachSlopeTerm on address the Mach slope of coefficient
/// (index - kMachSlopeTerm) (dynamics::Curve::mach_slopes), named "C_X[M0]".
using dynamics::kMachSlopeTerm;
inline bool IsMachSlopeTerm(int term) { return term >= kMachSlopeTerm; }

/// The values a term index addresses: polynomial/constant coefficients, or table nodes.
template <typename T>
std::vector<T>& TermsOf(dynamics::Curve<T>& c) {
  using Form = typename dynamics::Curve<T>::Form;
  return (c.form == Form::kConstant || c.form == Form::kPolynomial ||
          c.form == Form::kPolynomialMach)
             ? c.coefficients
             : c.values;
}

struct FreeCoefficient {
  CurveId curve;
  std::vector<int> terms;
  std::vector<double> initial;       // starting values, one per term
  std::vector<double> lower, upper;  // bounds (-inf, +inf when absent)
  /// A Mach table of coefficients (Curve::Form::kPolynomialMach): its Mach nodes and
  /// coefficients per node, so that term m * per + j is named "C_X[j@M<mach>]".
  /// Empty for every other curve (DescribeMachTerms fills it).
  std::vector<double> mach_nodes = {};
  std::size_t coefficients_per_mach = 0;

  std::string Name(std::size_t k) const;  // e.g. "C_m0_T[1]", "C_A_T[0@M2.375]"
};

/// Fills f's Mach-table naming from the curve it frees in `db`.
inline void DescribeMachTerms(const dynamics::AeroDatabase<double>& db, FreeCoefficient* f) {
  const dynamics::Curve<double>& c = CurveOf(db, f->curve);
  if (c.form != dynamics::Curve<double>::Form::kPolynomialMach) return;
  f->mach_nodes = c.mach_nodes;
  f->coefficients_per_mach = c.CoefficientsPerMach();
}

/// Writes a parameter block's values into the database (double or Jet).
template <typename T>
void ApplyFreeCoefficient(const FreeCoefficient& f, const T* values,
                          dynamics::AeroDatabase<T>* db) {
  dynamics::Curve<T>& curve = CurveOf(*db, f.curve);
  std::vector<T>& terms = TermsOf(curve);
  for (std::size_t k = 0; k < f.terms.size(); ++k) {
    if (IsMachSlopeTerm(f.terms[k])) {
      if (curve.mach_slopes.size() != curve.coefficients.size())
        curve.mach_slopes.resize(curve.coefficients.size(), T(0));
      curve.mach_slopes[f.terms[k] - kMachSlopeTerm] = values[k];
    } else {
      terms[f.terms[k]] = values[k];
    }
  }
}

/// For an axisymmetric body: C_n(r - beta_dot)(beta) is C_m(q + alpha_dot)(alpha)
/// with the argument changed from alpha to beta.
template <typename T>
void TieYawToPitch(dynamics::AeroDatabase<T>* db) {
  db->c_n_r_minus_beta_dot = db->c_m_q_plus_alpha_dot;
  if (db->c_n_r_minus_beta_dot.argument == dynamics::CurveArgument::kAlpha)
    db->c_n_r_minus_beta_dot.argument = dynamics::CurveArgument::kBeta;
}

}  // namespace aerofit::estimation

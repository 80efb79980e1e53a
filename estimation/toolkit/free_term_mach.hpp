// The Mach number at which a free term acts: for the "node outside the flown range"
// verdicts of the reconstructions (docs/reconstruct.md, "Verdict per channel").
#pragma once

#include <cstddef>
#include <limits>

#include "aerofit/estimation/toolkit/free_coefficients.hpp"

namespace aerofit::estimation {

/// The Mach number of a free term's node (a Mach table's node, or a Mach table of
/// coefficients' node); NaN for any other term.
inline double FreeTermMach(const FreeCoefficient& f, std::size_t k,
                           const dynamics::AeroDatabase<double>& db) {
  using Form = dynamics::Curve<double>::Form;
  if (IsMachSlopeTerm(f.terms[k])) return std::numeric_limits<double>::quiet_NaN();
  const dynamics::Curve<double>& c = CurveOf(db, f.curve);
  const std::size_t t = static_cast<std::size_t>(f.terms[k]);
  if (c.form == Form::kTable && c.argument == dynamics::CurveArgument::kMach)
    return t < c.nodes.size() ? c.nodes[t] : std::numeric_limits<double>::quiet_NaN();
  if (c.form == Form::kTableMach && !c.nodes.empty()) {
    const std::size_t m = t / c.nodes.size();
    return m < c.mach_nodes.size() ? c.mach_nodes[m] : std::numeric_limits<double>::quiet_NaN();
  }
  if (c.form == Form::kPolynomialMach && !c.mach_nodes.empty()) {
    const std::size_t per = c.coefficients.size() / c.mach_nodes.size();
    const std::size_t m = per > 0 ? t / per : c.mach_nodes.size();
    return m < c.mach_nodes.size() ? c.mach_nodes[m] : std::numeric_limits<double>::quiet_NaN();
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace aerofit::estimation

#include "aerofit/estimation/toolkit/free_coefficients.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <utility>

namespace aerofit::estimation {

const char* CurveKey(CurveId id) {
  const auto k = static_cast<std::size_t>(id);
  return k < dynamics::kAeroCurveCount ? dynamics::AeroCurves<double>()[k].key : "?";
}

bool CurveIdFromKey(const std::string& key, CurveId* id) {
  const auto& curves = dynamics::AeroCurves<double>();
  for (std::size_t k = 0; k < curves.size(); ++k)
    if (key == curves[k].key) {
      *id = static_cast<CurveId>(k);
      return true;
    }
  return false;
}

std::string FreeCoefficient::Name(std::size_t k) const {
  if (IsMachSlopeTerm(terms[k]))
    return std::string(CurveKey(curve)) + "[M" + std::to_string(terms[k] - kMachSlopeTerm) + "]";
  if (coefficients_per_mach > 0) {
    const std::size_t t = static_cast<std::size_t>(terms[k]);
    const std::size_t m = t / coefficients_per_mach, j = t % coefficients_per_mach;
    char mach[32];
    std::snprintf(mach, sizeof mach, "%.4g", m < mach_nodes.size() ? mach_nodes[m] : NAN);
    return std::string(CurveKey(curve)) + "[" + std::to_string(j) + "@M" + mach + "]";
  }
  return std::string(CurveKey(curve)) + "[" + std::to_string(terms[k]) + "]";
}

}  // namespace aerofit::estimation

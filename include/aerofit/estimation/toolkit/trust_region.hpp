// The trust-region strategy of a fit's or a reconstruction's solve: Ceres'
// Levenberg-Marquardt or its traditional dogleg (docs/decisions.md, "Dogleg for a
// long flight").
#pragma once

#include <string>

namespace aerofit::estimation {

enum class TrustRegion { kLevenbergMarquardt, kDogleg };

/// The spelling in a case's `settings.trust_region` and a summary's settings.
inline const char* TrustRegionName(TrustRegion t) {
  return t == TrustRegion::kDogleg ? "dogleg" : "levenberg_marquardt";
}

/// The strategy a case's `settings.trust_region` names (data::FitSettings, checked
/// there); `fallback` when it names none.
inline TrustRegion TrustRegionFromName(const std::string& name, TrustRegion fallback) {
  for (TrustRegion t : {TrustRegion::kLevenbergMarquardt, TrustRegion::kDogleg})
    if (name == TrustRegionName(t)) return t;
  return fallback;
}

}  // namespace aerofit::estimation

// The gradients of a reconstruction segment's altitude, speed, Mach and alpha_T along
// its best-estimate trajectory (estimation/flight/flight_trajectory.cpp), a Jet carried
// through the integration. The heavy template: instantiated for its two Jet widths
// in segment_sensitivities_40.cpp and segment_sensitivities_72.cpp, one each, which
// compile on two cores at once (flight_trajectory.cpp held both: 88 s and 1.8 GB).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "aerofit/dynamics/rk_settings.hpp"
#include "aerofit/dynamics/state.hpp"
#include "aerofit/dynamics/vehicle_model.hpp"
#include "aerofit/estimation/toolkit/free_coefficients.hpp"

namespace aerofit::estimation {

/// Altitude, speed, Mach and alpha_T at `times` along one segment: their gradients
/// with respect to the segment's 13-state (ambient), the free aero terms, the density
/// scale and the free wind nodes (in that order), carried by a Jet of N lanes.
using Gradients = std::vector<std::array<Eigen::VectorXd, 4>>;

struct SegmentParameters {
  const std::vector<FreeCoefficient>* free;
  const std::vector<std::vector<double>>* aero;
  bool tie = false, density_free = false;
  double density = 1.0;
  const std::array<std::vector<double>, 3>* wind = nullptr;  // free components' nodes
  std::array<bool, 3> wind_free{};
  int Lanes() const {
    int lanes = dynamics::kQuaternionStateSize + (density_free ? 1 : 0);
    for (const auto& f : *free) lanes += static_cast<int>(f.terms.size());
    for (int c = 0; c < 3; ++c)
      if (wind_free[c]) lanes += static_cast<int>((*wind)[c].size());
    return lanes;
  }
};

/// The gradients at `times` along one segment from x0 at t0 on a Jet of N lanes
/// (N >= sp.Lanes()); false when the integration fails.
template <int N>
bool SegmentSensitivitiesN(const dynamics::VehicleModel<double>& base, const SegmentParameters& sp,
                           const std::array<double, dynamics::kQuaternionStateSize>& x0, double t0,
                           const std::vector<double>& times, const dynamics::RungeKuttaSettings& rk,
                           Gradients* out);

#define AEROFIT_SEGMENT_SENSITIVITIES(PREFIX, N)                         \
  PREFIX template bool SegmentSensitivitiesN<N>(                         \
      const dynamics::VehicleModel<double>&, const SegmentParameters&,   \
      const std::array<double, dynamics::kQuaternionStateSize>&, double, \
      const std::vector<double>&, const dynamics::RungeKuttaSettings&, Gradients*);
AEROFIT_SEGMENT_SENSITIVITIES(extern, 40)
AEROFIT_SEGMENT_SENSITIVITIES(extern, 72)

}  // namespace aerofit::estimation

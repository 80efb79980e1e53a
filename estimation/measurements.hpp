// Ballistic-range measurements of one shot, as the estimator sees them: SI units,
// radians, every present value with its sigma. Filled by the app from data/.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dynamics/vehicle_model.hpp"

namespace aerofit::estimation {

/// Measured channels at a station: planet-frame position of the CM (Z down) and the
/// Euler angles of eq (23).
enum Channel { kX = 0, kY = 1, kZ = 2, kPhi = 3, kTheta = 4, kPsi = 5 };
inline constexpr int kChannels = 6;
inline constexpr const char* kChannelNames[kChannels] = {"x_m",     "y_m",       "z_m",
                                                         "phi_rad", "theta_rad", "psi_rad"};

struct StationMeasurement {
  int station = 0;
  int line = 0;  // line in its file, for reports
  double t_s = 0.0;
  std::array<double, kChannels> value{};
  std::array<bool, kChannels> present{};
  std::array<double, kChannels> sigma{};  // m or rad; > 0 where present
};

/// One shot: its own conditions (atmosphere, mass properties) and its stations, in
/// increasing time.
struct ShotMeasurements {
  std::string id;
  dynamics::VehicleModel<double> model;
  std::vector<StationMeasurement> stations;

  int MeasuredValueCount() const {
    int n = 0;
    for (const auto& s : stations)
      for (bool p : s.present) n += p ? 1 : 0;
    return n;
  }
};

}  // namespace aerofit::estimation

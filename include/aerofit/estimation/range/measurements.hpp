// Ballistic-range measurements of one shot, as the estimator sees them: SI units,
// radians, every present value with its sigma. Filled by the app from data/.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "aerofit/dynamics/measured_channels.hpp"
#include "aerofit/dynamics/vehicle_model.hpp"

namespace aerofit::estimation {

/// Measured channels at a station: planet-frame position of the CM (Z down) and the
/// Euler angles of eq (23); the readers' own (aerofit/dynamics/measured_channels.hpp).
using dynamics::RangeChannel;
using enum dynamics::RangeChannel;
using dynamics::kRangeChannels;
using dynamics::kRangeChannelSiNames;

struct StationMeasurement {
  int station = 0;
  int line = 0;  // line in its file, for reports
  double t_s = 0.0;
  std::array<double, kRangeChannels> value{};
  std::array<bool, kRangeChannels> present{};
  std::array<double, kRangeChannels> sigma{};  // m or rad; > 0 where present
};

/// The spin a shot's data may not carry (a shell's range data have no roll): from the
/// barrel's twist or a stated p0 (docs/fit-case.md, "Spin"). It is the spin of a shot
/// that measures no phi; where phi is measured, the roll gives the spin and this is
/// only checked against it (docs/linear-theory.md, "Spin").
struct GivenSpin {
  enum class Source { kNone, kTwist, kP0 };
  Source source = Source::kNone;
  /// kTwist: the spin per metre at the first station, p/V = 2 pi / twist (rad/m):
  /// the shell leaves the muzzle turning once per twist length, and a range's first
  /// stations are close enough to the muzzle that p/V has not changed measurably.
  double spin_per_m = 0.0;
  double p0_rad_s = 0.0;  // kP0: the roll rate at the first station
  /// The prior's 1-sigma as a fraction of p0; 0: the spin is held.
  double sigma_fraction = 0.0;

  bool Given() const { return source != Source::kNone; }
  bool Held() const { return Given() && sigma_fraction == 0.0; }
  /// p at the first station for a first-station speed v0.
  double P0(double v0_m_s) const {
    return source == Source::kTwist ? spin_per_m * v0_m_s : p0_rad_s;
  }
};

/// One shot: its own conditions (atmosphere, mass properties) and its stations, in
/// increasing time.
struct ShotMeasurements {
  std::string id;
  dynamics::VehicleModel<double> model;
  std::vector<StationMeasurement> stations;
  GivenSpin spin;  // none unless the case or the shot gives a twist or p0
  /// Flown in the non-rolling frame (set from FitOptions::frame when the fit starts).
  bool non_rolling = false;

  int MeasuredValueCount() const {
    int n = 0;
    for (const auto& s : stations)
      for (bool p : s.present) n += p ? 1 : 0;
    return n;
  }
};

}  // namespace aerofit::estimation

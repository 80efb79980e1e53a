// Flight measurements of one flight, as the estimator sees them: SI units, radians,
// every present value with its sigma. Filled by the app from data/ (the flight-data
// CSV, docs/flight-data.md). Channels are sampled at their own rates: a row holds
// the channels measured at its time, the others absent.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "aerofit/dynamics/measured_channels.hpp"
#include "aerofit/dynamics/vehicle_model.hpp"

namespace aerofit::estimation {

/// Measured channels of a flight (aerofit/dynamics/measured_channels.hpp), the readers' own.
using dynamics::FlightChannel;
using enum dynamics::FlightChannel;
using dynamics::kFlightChannels;
using dynamics::kFlightChannelSiNames;

struct FlightSample {
  int line = 0;  // line in its file, for reports
  double t_s = 0.0;
  std::array<double, kFlightChannels> value{};
  std::array<bool, kFlightChannels> present{};
  std::array<double, kFlightChannels> sigma{};  // SI; > 0 where present
  /// A present reading whose rows are not fitted (the case's `exclude:`): in the
  /// kinematic mode an accelerometer's, whose force row is dropped while the
  /// reading still drives the path. Every other excluded value is simply absent.
  std::array<bool, kFlightChannels> excluded{};
};

/// One flight: its model (vehicle, environment, starting database) and its samples,
/// in strictly increasing time.
struct FlightMeasurements {
  std::string id;
  std::string file;  // the data file, for reports
  dynamics::VehicleModel<double> model;
  std::vector<FlightSample> samples;
  /// What a strapdown start (ReconstructOptions::strapdown) reads: every row of the
  /// flight's file with all its channels, fitted or not, from the rail on, so also
  /// the rows before the fitted window (`samples`), which may begin at burnout.
  /// Empty: the strapdown reads `samples`.
  std::vector<FlightSample> start_samples;
};

}  // namespace aerofit::estimation

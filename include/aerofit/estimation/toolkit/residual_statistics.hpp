// The statistics of one channel's residuals, one definition for the range fit, the
// replay, the reconstruction and both validations: count, RMS and largest
// |residual| in SI and normalised by sigma, and where the normalised one is largest.
#pragma once

#include <algorithm>
#include <cmath>

namespace aerofit::estimation {

struct ResidualStatistics {
  int count = 0;
  double rms = 0.0, max_abs = 0.0;                        // SI: m, rad, m/s, ...
  double rms_normalized = 0.0, max_abs_normalized = 0.0;  // of residual / sigma
  /// The sample with the largest |residual / sigma| (the first of equals): its time,
  /// its line in its file, its station (range data; 0 for flight data).
  double worst_t_s = 0.0;
  int worst_line = 0, worst_station = 0;

  /// Adds one residual (measured - simulated, SI) and its normalised value.
  void Add(double residual, double normalized, double t_s, int line, int station) {
    ++count;
    rms += residual * residual;  // sums of squares until Finish
    rms_normalized += normalized * normalized;
    max_abs = std::max(max_abs, std::abs(residual));
    if (count == 1 || std::abs(normalized) > max_abs_normalized) {
      max_abs_normalized = std::abs(normalized);
      worst_t_s = t_s;
      worst_line = line;
      worst_station = station;
    }
  }

  /// The sums of squares become root mean squares; call once, after the last Add.
  void Finish() {
    if (count == 0) return;
    rms = std::sqrt(rms / count);
    rms_normalized = std::sqrt(rms_normalized / count);
  }
};

}  // namespace aerofit::estimation

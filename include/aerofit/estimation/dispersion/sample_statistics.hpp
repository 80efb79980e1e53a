// Order statistics of a Monte Carlo study: percentiles (Hyndman and Fan's type 7,
// numpy's default: linear between the order statistics at (n - 1) p) and the mean
// and standard deviation, each over the finite values only (a failed sample is NaN).
#pragma once

#include <algorithm>
#include <array>
#include <string>
#include <vector>

namespace aerofit::estimation {

/// The percentiles `percent` (0-100) of the finite values of `values` (which it
/// reorders); NaN for each when none is finite.
template <std::size_t N>
std::array<double, N> Percentiles(std::vector<double>& values,
                                  const std::array<double, N>& percent);

/// Column label of a percentile: 1 -> "01", 50 -> "50", 99.9 -> "99.9".
std::string PercentileLabel(double percent);

struct SampleMoments {
  int count = 0;                // finite values
  double mean = 0.0, sd = 0.0;  // sd with n - 1 (NaN below 2 values)
};
SampleMoments MomentsOf(const std::vector<double>& values);

/// The finite values, in place: returns how many lead `values` after the call.
std::size_t KeepFinite(std::vector<double>& values);
double PercentileOfSorted(const std::vector<double>& sorted, std::size_t n, double percent);

template <std::size_t N>
std::array<double, N> Percentiles(std::vector<double>& values,
                                  const std::array<double, N>& percent) {
  const std::size_t n = KeepFinite(values);
  std::sort(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n));
  std::array<double, N> out{};
  for (std::size_t k = 0; k < N; ++k) out[k] = PercentileOfSorted(values, n, percent[k]);
  return out;
}

}  // namespace aerofit::estimation

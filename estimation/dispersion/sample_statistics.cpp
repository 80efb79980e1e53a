#include "aerofit/estimation/dispersion/sample_statistics.hpp"

#include <cmath>
#include <limits>

#include "aerofit/data/numbers.hpp"

namespace aerofit::estimation {

std::size_t KeepFinite(std::vector<double>& values) {
  const auto end =
      std::partition(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
  return static_cast<std::size_t>(end - values.begin());
}

double PercentileOfSorted(const std::vector<double>& sorted, std::size_t n, double percent) {
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const double h = (static_cast<double>(n) - 1.0) * percent / 100.0;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= n) return sorted[n - 1];
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

std::string PercentileLabel(double percent) {
  std::string s = data::FormatG(percent, 6);
  return percent < 10.0 ? "0" + s : s;
}

SampleMoments MomentsOf(const std::vector<double>& values) {
  SampleMoments m;
  // Two passes (the mean first): the spread of a landing point is small beside its
  // mean, and one pass of sums of squares would cancel it away.
  double sum = 0.0;
  for (double v : values)
    if (std::isfinite(v)) {
      sum += v;
      ++m.count;
    }
  if (m.count == 0) {
    m.mean = m.sd = std::numeric_limits<double>::quiet_NaN();
    return m;
  }
  m.mean = sum / m.count;
  double ss = 0.0;
  for (double v : values)
    if (std::isfinite(v)) ss += (v - m.mean) * (v - m.mean);
  m.sd = m.count > 1 ? std::sqrt(ss / (m.count - 1)) : std::numeric_limits<double>::quiet_NaN();
  return m;
}

}  // namespace aerofit::estimation

#include "aerofit/data/geodetic.hpp"

#include <cmath>

namespace aerofit::data {
namespace {

// Rows: the origin's north, east and down unit vectors in ECEF.
std::array<std::array<double, 3>, 3> NedAxes(const Geodetic& o) {
  const double sl = std::sin(o.latitude_rad), cl = std::cos(o.latitude_rad);
  const double so = std::sin(o.longitude_rad), co = std::cos(o.longitude_rad);
  return {{{-sl * co, -sl * so, cl}, {-so, co, 0.0}, {-cl * co, -cl * so, -sl}}};
}

}  // namespace

std::array<double, 3> GeodeticToEcef(const Geodetic& g) {
  using namespace wgs84;
  const double sl = std::sin(g.latitude_rad), cl = std::cos(g.latitude_rad);
  const double n = kSemiMajorAxis_m / std::sqrt(1.0 - kEccentricitySquared * sl * sl);
  return {(n + g.height_m) * cl * std::cos(g.longitude_rad),
          (n + g.height_m) * cl * std::sin(g.longitude_rad),
          (n * (1.0 - kEccentricitySquared) + g.height_m) * sl};
}

Geodetic EcefToGeodetic(const std::array<double, 3>& e) {
  using namespace wgs84;
  Geodetic g;
  const double p = std::hypot(e[0], e[1]);
  g.longitude_rad = std::atan2(e[1], e[0]);
  // Iterate lat = atan(z / (p (1 - e^2 N / (N + h)))): converges in a few steps
  // (quadratically near the surface).
  double lat = std::atan2(e[2], p * (1.0 - kEccentricitySquared));
  double h = 0.0;
  for (int k = 0; k < 20; ++k) {
    const double sl = std::sin(lat);
    const double n = kSemiMajorAxis_m / std::sqrt(1.0 - kEccentricitySquared * sl * sl);
    h = std::fabs(lat) < 1.0 ? p / std::cos(lat) - n : e[2] / sl - n * (1.0 - kEccentricitySquared);
    const double next = std::atan2(e[2], p * (1.0 - kEccentricitySquared * n / (n + h)));
    const bool done = std::fabs(next - lat) < 1e-14;
    lat = next;
    if (done) break;
  }
  const double sl = std::sin(lat);
  const double n = kSemiMajorAxis_m / std::sqrt(1.0 - kEccentricitySquared * sl * sl);
  g.latitude_rad = lat;
  g.height_m =
      std::fabs(lat) < 1.0 ? p / std::cos(lat) - n : e[2] / sl - n * (1.0 - kEccentricitySquared);
  return g;
}

std::array<double, 3> GeodeticToNed(const Geodetic& g, const Geodetic& origin) {
  const std::array<double, 3> a = GeodeticToEcef(g), o = GeodeticToEcef(origin);
  const auto axes = NedAxes(origin);
  std::array<double, 3> ned{};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) ned[i] += axes[i][k] * (a[k] - o[k]);
  return ned;
}

Geodetic NedToGeodetic(const std::array<double, 3>& ned, const Geodetic& origin) {
  std::array<double, 3> e = GeodeticToEcef(origin);
  const auto axes = NedAxes(origin);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) e[k] += axes[i][k] * ned[i];
  return EcefToGeodetic(e);
}

}  // namespace aerofit::data

// WGS-84 geodetic coordinates and the local north-east-down frame of a site, for
// GNSS fixes (docs/flight-data.md, "GNSS"): geodetic -> Earth-centred Earth-fixed
// (ECEF) -> NED, exactly (no flat-earth shortcut), and back.
#pragma once

#include <array>

namespace aerofit::data {

namespace wgs84 {
inline constexpr double kSemiMajorAxis_m = 6378137.0;
inline constexpr double kFlattening = 1.0 / 298.257223563;
inline constexpr double kEccentricitySquared = kFlattening * (2.0 - kFlattening);
}  // namespace wgs84

/// A geodetic position: latitude and longitude (rad), height above the WGS-84
/// ellipsoid (m).
struct Geodetic {
  double latitude_rad = 0.0, longitude_rad = 0.0, height_m = 0.0;
};

/// ECEF (m) of a geodetic position: (N + h) cos(lat) cos(lon), (N + h) cos(lat)
/// sin(lon), (N (1 - e^2) + h) sin(lat), N = a / sqrt(1 - e^2 sin^2(lat)).
std::array<double, 3> GeodeticToEcef(const Geodetic& g);

/// The geodetic position of an ECEF point (Bowring's iteration to 1e-12 rad).
Geodetic EcefToGeodetic(const std::array<double, 3>& ecef_m);

/// North, east, down (m) of `g` in the local frame whose origin is `origin` and
/// whose axes are the origin's north, east and down (the ellipsoid's normal).
std::array<double, 3> GeodeticToNed(const Geodetic& g, const Geodetic& origin);

/// The inverse of GeodeticToNed.
Geodetic NedToGeodetic(const std::array<double, 3>& ned_m, const Geodetic& origin);

}  // namespace aerofit::data

// The day's atmosphere and wind from a reanalysis on pressure levels (ECMWF's ERA5 as
// the Copernicus data store writes it in netCDF: geopotential z, temperature t, wind
// u (east) and v (north) on a latitude-longitude grid, hourly), as one vertical
// profile at a site and a time (docs/case-format.md, "Atmosphere and wind from a
// reanalysis"). The case's atmosphere and wind tables are made from it.
#pragma once

#include <string>
#include <vector>

namespace aerofit::data {

/// Where and when to take the profile.
struct ReanalysisSite {
  double latitude_deg = 0.0;   // geodetic, [-90, 90]
  double longitude_deg = 0.0;  // east positive; the file's convention (0-360 or +-180) is matched
  double time_utc_s = 0.0;     // seconds since 1970-01-01T00:00:00Z
  /// Elevation above mean sea level of the planet frame's origin (h = 0, e.g. the pad),
  /// m: the profile's altitudes are h = z_geometric - origin_elevation_m.
  double origin_elevation_m = 0.0;
};

/// One profile, bottom up (altitude strictly increasing), SI units.
struct ReanalysisProfile {
  std::vector<double> pressure_level_pa;
  std::vector<double> geopotential_height_m;  // z / g0
  std::vector<double> altitude_m;             // geometric, above the site's origin
  std::vector<double> temperature_k;
  std::vector<double> density_kg_m3;  // p / (R_d T), dry air
  std::vector<double> speed_of_sound_m_s;
  std::vector<double> north_m_s, east_m_s;  // v, u
  /// The two analysis times that bracket the site's time (equal when it falls on one).
  double time_before_utc_s = 0.0, time_after_utc_s = 0.0;
};

/// Standard gravity, m/s^2: ERA5's geopotential over it is geopotential height.
inline constexpr double kStandardGravity = 9.80665;
/// US 1976's effective earth radius for geopotential, m (geometric from geopotential
/// height: z = r0 H / (r0 - H), as dynamics::Atmosphere::Us1976 does).
inline constexpr double kGeopotentialEarthRadius = 6356766.0;
/// Dry air's gas constant, J/(kg K) (US 1976: R* / M0), and its ratio of specific heats.
inline constexpr double kDryAirGasConstant = 287.05287;
inline constexpr double kDryAirGamma = 1.4;

/// Reads the netCDF file at `path` and interpolates z, t, u, v bilinearly in latitude
/// and longitude (the grid's four points around the site) and linearly in time (the
/// two analyses around the site's time), level by level. Throws InputError
/// ("FILE: VARIABLE: message", line 0) for a file that is not netCDF, a variable or
/// dimension that is missing, a site outside the grid, a time outside the file's, a
/// missing value where the profile needs one, or levels whose altitudes do not
/// increase; `key` prefixes the key of each error (the case's YAML key).
ReanalysisProfile ReadReanalysisProfile(const std::string& path, const ReanalysisSite& site,
                                        const std::string& key = "");

/// Seconds since 1970-01-01T00:00:00Z of an ISO 8601 UTC time
/// "YYYY-MM-DDTHH:MM[:SS[.fff]]Z" (the "Z" required: a log's clock has no zone).
/// False when the text is not one.
bool ParseUtcTime(const std::string& text, double* seconds);

}  // namespace aerofit::data

// Flight data (docs/flight-data.md): one CSV with a time column `t_s` and any subset
// of named channels, each with its unit in its name — planet-frame position,
// altitude and velocity, Euler angles, body rates (gyros), body-axis specific force
// (accelerometer), air data — plus optional per-row sigmas. Channels sampled at
// different rates share one file: a cell is empty where its channel has no sample at
// that row's time. The reader converts to SI units and radians at once and checks
// everything a reconstruction relies on (times increasing, no gaps, angles in
// range); the writer writes what the reader reads back.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "aerofit/dynamics/measured_channels.hpp"

namespace aerofit::data {

/// The channels of a flight-data row, in the order of FlightDataRow::value: the
/// estimators' own (aerofit/dynamics/measured_channels.hpp).
using dynamics::FlightChannel;
using enum dynamics::FlightChannel;
using dynamics::kFlightChannels;
using dynamics::kFlightChannelSiNames;

/// The column names a channel may be given as, SI first: {"p_rad_s", "p_deg_s"},
/// {"x_m"}.
const std::vector<std::string>& FlightChannelColumnNames(int channel);

/// The channel a column (or sigma key) name measures, and the factor that converts
/// a value in that name's unit to SI (kRadPerDeg for _deg and _deg_s, else 1).
/// \return false for a name that is not a channel with a unit ("phi", "p_deg").
bool FlightChannelFromName(std::string_view name, int* channel, double* to_si);

/// Every name FlightChannelFromName accepts, for error messages.
const std::vector<std::string>& FlightChannelAllNames();

/// What to tell a user who named a channel wrongly: a channel in a unit not accepted
/// ("h_ft" -> "unit not accepted here, use h_m"), one without a unit ("phi" -> "a
/// unit is required, use phi_deg or phi_rad"), a near miss, or the list of channels.
std::string UnknownFlightChannelMessage(std::string_view name);

/// A GNSS fix as the file gives it (columns lat_deg, lon_deg, gnss_h_m,
/// gnss_satellites; docs/flight-data.md): geodetic WGS-84 latitude and longitude,
/// ellipsoidal height when given, the satellites used when given. The flight case
/// turns it into the channels gnss_n_m, gnss_e_m (and gnss_d_m with a height) at
/// its site (data/gnss_fixes.hpp), dropping stale and sparse fixes.
struct GnssFixCells {
  bool present = false;  // lat_deg and lon_deg given in this row
  double latitude_rad = 0.0, longitude_rad = 0.0;
  bool has_height = false;
  double height_m = 0.0;
  int satellites = -1;  // -1: not given
};

/// One row of a flight-data file: the values measured at one time.
struct FlightDataRow {
  int line = 0;  // 1-based line in the CSV (0 for data made in code)
  double t_s = 0.0;
  /// Each channel's value in SI units and radians (see FlightChannel); a value
  /// whose `present` is false was not measured at this time (and is 0 here).
  std::array<double, kFlightChannels> value{};
  std::array<bool, kFlightChannels> present{};
  /// The row's own 1-sigma of a present value (SI), from a sigma_<column> cell;
  /// 0 = none (the case's default applies).
  std::array<double, kFlightChannels> sigma{};
  /// The row's GNSS fix as given (the gnss_* channels are filled from it by the
  /// flight case, which knows the site).
  GnssFixCells gnss;
};

/// A whole flight-data file.
struct FlightData {
  std::string path;
  int header_line = 0;
  std::vector<std::string> columns;  // as in the header
  /// Index into `columns` of each channel's value column, -1 when the file has none.
  std::array<int, kFlightChannels> column{};
  /// Index into `columns` of lat_deg, lon_deg, gnss_h_m, gnss_satellites (-1: none).
  std::array<int, 4> gnss_column{-1, -1, -1, -1};
  std::vector<FlightDataRow> rows;  // in strictly increasing time

  FlightData() { column.fill(-1); }
  /// "name (column N)" of the channel's column, or its SI name when the file has
  /// none.
  std::string ColumnKey(int channel) const;
  /// How many rows measure the channel.
  long Count(int channel) const;
};

/// A time step more than this many times the median step of a file is a gap.
inline constexpr double kFlightGapFactor = 10.0;

/// Reads a flight-data CSV. Throws InputError naming the file, line and column for:
/// an unreadable or empty file, no data rows; an empty, repeated or unknown column
/// name, a channel without its unit (`phi` -> "use phi_deg or phi_rad"), one channel
/// (or its sigma) in two units, a sigma column without its channel's column or in
/// another unit than it, no t_s column, no channel column; a row with the wrong
/// number of cells, a non-numeric, NaN or infinite cell, an empty t_s cell, a row
/// without any value; a time not strictly increasing; a gap (a step more than
/// kFlightGapFactor times the median step; the message names the line before); an
/// angle out of range (|theta| > 90 deg, |alpha| > 180 deg, |beta| > 90 deg;
/// phi and psi may be any finite number, wrapped anyhow or cumulative), a negative airspeed, a
/// sigma that is not positive, a pressure (p_pa, p_hpa) that is not positive; a GNSS
/// fix column (lat_deg, lon_deg, gnss_h_m, gnss_satellites) without lat_deg and
/// lon_deg, a row with one of lat_deg, lon_deg but not the other (or a height or
/// satellite count without them), a latitude outside [-90, 90] deg, a longitude
/// outside [-180, 360] deg, a satellite count not a whole number >= 0; a gnss_n_m,
/// gnss_e_m or gnss_d_m column (a fix is given geodetic, converted at the case's site).
FlightData ReadFlightData(const std::string& path);

struct FlightWriteOptions {
  /// Angles and rates (and their sigmas) in degrees (_deg, _deg_s), each written as
  /// the decimal number that reads back to exactly the stored radians where one
  /// exists (always so for values read from degrees); false: _rad, _rad_s, exact.
  bool angles_in_degrees = true;
  /// Text written as '#' comment lines before the header (one per line of it).
  std::string comment;
};

/// Writes `data.rows` as one CSV: `t_s`, then a column for every channel present in
/// any row (in FlightChannel order; not the gnss_* channels), then lat_deg, lon_deg
/// (and gnss_h_m, gnss_satellites where any row has them) of the rows' GNSS fixes,
/// then `sigma_<column>` for every channel with a row sigma; empty cells where a row
/// has no value or sigma; every number the shortest text that reads back exactly.
/// Written to PATH.tmp and renamed into place. Throws std::invalid_argument for data
/// the reader would refuse (no rows, a row with no value, a non-finite or
/// out-of-range value, times not strictly increasing, a gap, a negative sigma) and
/// std::runtime_error when the file cannot be written. `data.path`, `columns` and
/// `column` are not used.
void WriteFlightData(const std::string& path, const FlightData& data,
                     const FlightWriteOptions& options = {});
/// The text WriteFlightData writes (it throws as WriteFlightData does for data the
/// reader would refuse).
std::string FlightDataText(const FlightData& data, const FlightWriteOptions& options = {});

}  // namespace aerofit::data

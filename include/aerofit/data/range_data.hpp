// Ballistic-range measurements (docs/range-data.md): a CSV with one row per station
// crossing, the time, the planet-frame position and the Euler angles, any of them
// possibly not measured, and optional per-row sigmas. The reader converts angles to
// radians at once and checks everything a fit relies on (times increasing within a
// shot, stations unique, theta in range; phi and psi as given, any finite); the writer writes what
// the reader reads back.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "aerofit/dynamics/measured_channels.hpp"

namespace aerofit::data {

/// The measured channels of a station, in the order of RangeStation::value: the
/// estimators' own (aerofit/dynamics/measured_channels.hpp).
using dynamics::RangeChannel;
using enum dynamics::RangeChannel;
using dynamics::kRangeChannels;

/// The CSV names of the channels (the angles without their unit): x_m, y_m, z_m,
/// phi, theta, psi.
const std::array<const char*, kRangeChannels>& RangeChannelNames();

/// One station crossing of one shot.
struct RangeStation {
  std::string shot;
  int station = 0;  // the station number, unique within a shot
  int line = 0;     // 1-based line in the CSV file (0 for data made in code)
  double t_s = 0.0;
  /// x_m, y_m, z_m: centre-of-mass position, planet frame (X_P down-range, Y_P
  /// right, Z_P down), m; phi, theta, psi: Euler angles of eq (23), rad. A value
  /// whose `present` is false was not measured (and is 0 here).
  std::array<double, kRangeChannels> value{};
  std::array<bool, kRangeChannels> present{};
  /// The 1-sigma of each value (m, rad); 0 = use the default of the fit case. The
  /// CSV has one sigma_pos_m for x, y and z, so the reader sets all three from it.
  std::array<double, kRangeChannels> sigma{};
};

/// The stations of one shot, in time order.
struct RangeShotData {
  std::string shot;
  std::string file;  // the CSV it was read from
  std::vector<RangeStation> stations;
};

/// A whole range-data file: its shots in the order of their first row.
struct RangeFile {
  std::string path;
  int header_line = 0;
  std::vector<std::string> columns;  // as in the header
  bool has_shot_column = false;
  std::vector<RangeShotData> shots;

  /// "name (column N)" for the column with this name, or "name" if the file has none.
  std::string ColumnKey(const std::string& name) const;
};

/// Reads a range-data CSV. A file without a `shot` column holds one shot, whose id is
/// `default_shot_id` (an error if that is empty). Throws InputError naming the file,
/// line and column for: an unreadable or empty file, no data rows, an unknown,
/// repeated or empty column name, a missing t_s or station column, a row with the
/// wrong number of cells, a non-numeric, NaN or infinite cell, an empty t_s, station
/// or shot cell, a station that is not a whole number, a shot id that is not a plain
/// name, times not strictly increasing within a shot, a station repeated within a
/// shot, theta outside [-90, 90] deg, a sigma that is not positive. phi and psi
/// may be any finite number (wrapped to any interval, or cumulative); they are
/// kept as given, and the fit compares wrapped differences.
RangeFile ReadRangeFile(const std::string& path, const std::string& default_shot_id);

/// ReadRangeFile(path, default_shot_id).shots: the shots, grouped, in file order.
std::vector<RangeShotData> ReadRangeData(const std::string& path,
                                         const std::string& default_shot_id);

struct RangeWriteOptions {
  /// Angles (and their sigmas) in degrees, the usual form. Each angle is written as
  /// the decimal degrees that read back to exactly the stored radians where such a
  /// number exists; that is always so for angles that were read from degrees, and
  /// otherwise (about a quarter of arbitrary radian values) the text is within 1 ulp.
  /// false writes _rad columns, exact for every value.
  bool angles_in_degrees = true;
};

/// Writes the shots as one CSV (header shot,station,t_s,x_m,y_m,z_m,phi_deg,
/// theta_deg,psi_deg, then sigma_pos_m, sigma_phi_deg, ... where any row overrides
/// a sigma), every number the shortest text that reads back exactly, a value not
/// present as an empty cell. Written to PATH.tmp and renamed into place. Throws
/// std::invalid_argument for data the reader would refuse (bad shot id, times not
/// increasing, a repeated station, an angle out of range, a non-finite value, a
/// negative sigma, x/y/z sigmas that differ, no stations) and std::runtime_error
/// when the file cannot be written.
void WriteRangeData(const std::string& path, const std::vector<RangeShotData>& shots,
                    const RangeWriteOptions& options = {});
/// The text WriteRangeData writes (it throws as WriteRangeData does for data the
/// reader would refuse).
std::string RangeDataText(const std::vector<RangeShotData>& shots,
                          const RangeWriteOptions& options = {});

/// A shot id is a plain name, [A-Za-z0-9_.-]+ not starting with '.', so that it can
/// stand in a CSV cell and name an output file.
bool IsValidShotId(const std::string& id);

}  // namespace aerofit::data

// A flight computer's log as it was recorded: a flight case's `sensors:` block names
// each CSV file of the log, its time column and unit, and for each column used the
// flight-data channel it measures, its unit and its sign (docs/flight-case.md,
// "Sensor logs"). The files are read as they are (other columns, text included, are
// left alone) and merged into one FlightData, as if the log had been written in
// aerofit's own flight-data format (docs/flight-data.md).
#pragma once

#include <string>
#include <vector>

#include "aerofit/data/flight_data.hpp"

namespace aerofit::data {

class YamlMap;  // data/yaml_map.hpp (internal)

/// One column of a log file and what it measures.
struct SensorLogColumn {
  std::string column;      // as in the file's header
  std::string channel;     // as the case names it: "q", "ax", "pressure", ...
  std::string unit;        // as the case names it: "deg/s", "g", "hPa", ...
  int channel_index = -1;  // FlightChannel
  double to_si = 1.0;      // value_SI = sign * to_si * cell
  double sign = 1.0;       // +1 or -1
  int line = 0;            // of its entry in the case
};

/// One file of the log.
struct SensorLogFile {
  std::string path;  // resolved against the case's folder
  std::string time_column;
  double time_to_s = 1.0;      // s per unit of the time column (s, ms, us, ns)
  double time_offset_s = 0.0;  // added after the conversion: t = ts * time_to_s + offset
  std::vector<SensorLogColumn> columns;
  int line = 0;
};

/// What the reader made of a log, besides its rows: for the summary.
struct SensorLogStats {
  std::string path;
  long rows_read = 0;  // data rows in the file
  long rows_in_window = 0;
  double median_step_s = 0.0;  // of the rows in the window
  double largest_step_s = 0.0;
  double largest_step_after_s = 0.0;  // the time before the largest step
};

/// The units a log's channel may be given in, for messages: "deg/s, rad/s".
std::string SensorLogUnits(const std::string& channel);

/// Reads the `sensors:` list `m` (its key path names errors): every file, only the
/// columns it names, rows with `from_s <= t <= to_s` (the flight's `window_s`; pass
/// -inf, +inf for all). Rows of different files at the same time (within 1e-9 s) are
/// one row. Throws InputError (file, line, key) for an unknown channel or unit, a
/// column not in the file, a channel given by two columns, a sign other than +-1, a
/// time that does not strictly increase within a file, a cell that is not a finite
/// number, no row in the window.
FlightData ReadSensorLog(const YamlMap& flight, const std::string& key, double from_s, double to_s,
                         std::vector<SensorLogStats>* stats = nullptr);

}  // namespace aerofit::data

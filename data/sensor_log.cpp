// A log as recorded, merged into one FlightData: aerofit/data/sensor_log.hpp.
#include "aerofit/data/sensor_log.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/csv_table.hpp"
#include "data/key_suggestion.hpp"
#include "data/text_file.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data {
namespace {

/// A unit a channel may be logged in: the flight-data column it becomes (base name +
/// this suffix) and the factor from the logged unit to that column's unit.
struct UnitChoice {
  const char* unit;
  const char* suffix;
  double factor;
};

constexpr double kFoot = 0.3048;                 // m, exact
constexpr double kStandardGravityMs2 = 9.80665;  // m/s^2 per g, exact
constexpr double kPsi = 6894.757293168361;       // Pa per lbf/in^2

const std::vector<UnitChoice> kRateUnits = {{"deg/s", "_deg_s", 1.0}, {"rad/s", "_rad_s", 1.0}};
const std::vector<UnitChoice> kAccelerationUnits = {
    {"m/s^2", "_m_s2", 1.0}, {"g", "_m_s2", kStandardGravityMs2}, {"ft/s^2", "_m_s2", kFoot}};
const std::vector<UnitChoice> kLengthUnits = {
    {"m", "_m", 1.0}, {"ft", "_m", kFoot}, {"km", "_m", 1000.0}};
const std::vector<UnitChoice> kSpeedUnits = {{"m/s", "_m_s", 1.0},
                                             {"ft/s", "_m_s", kFoot},
                                             {"km/h", "_m_s", 1.0 / 3.6},
                                             {"kt", "_m_s", 1852.0 / 3600.0}};
const std::vector<UnitChoice> kAngleUnits = {{"deg", "_deg", 1.0}, {"rad", "_rad", 1.0}};
// Latitude and longitude are flight-data columns in degrees only.
const std::vector<UnitChoice> kGeodeticUnits = {{"deg", "_deg", 1.0}, {"rad", "_deg", kDegPerRad}};
const std::vector<UnitChoice> kPressureUnits = {{"Pa", "_pa", 1.0},
                                                {"hPa", "_pa", 100.0},
                                                {"mbar", "_pa", 100.0},
                                                {"kPa", "_pa", 1000.0},
                                                {"psi", "_pa", kPsi}};
const std::vector<UnitChoice> kCountUnits = {{"count", "", 1.0}};

/// The channels a log may name, the flight-data column base each becomes, and its units.
struct LogChannel {
  const char* name;
  const char* column_base;
  const std::vector<UnitChoice>* units;
};
const std::vector<LogChannel>& LogChannels() {
  static const std::vector<LogChannel> k = {
      {"x", "x", &kLengthUnits},
      {"y", "y", &kLengthUnits},
      {"z", "z", &kLengthUnits},
      {"h", "h", &kLengthUnits},
      {"vx", "vx", &kSpeedUnits},
      {"vy", "vy", &kSpeedUnits},
      {"vz", "vz", &kSpeedUnits},
      {"phi", "phi", &kAngleUnits},
      {"theta", "theta", &kAngleUnits},
      {"psi", "psi", &kAngleUnits},
      {"p", "p", &kRateUnits},
      {"q", "q", &kRateUnits},
      {"r", "r", &kRateUnits},
      {"ax", "ax", &kAccelerationUnits},
      {"ay", "ay", &kAccelerationUnits},
      {"az", "az", &kAccelerationUnits},
      {"airspeed", "airspeed", &kSpeedUnits},
      {"alpha", "alpha", &kAngleUnits},
      {"beta", "beta", &kAngleUnits},
      {"pressure", "p", &kPressureUnits},
      {"latitude", "lat", &kGeodeticUnits},
      {"longitude", "lon", &kGeodeticUnits},
      {"gnss_height", "gnss_h", &kLengthUnits},
      {"satellites", "gnss_satellites", &kCountUnits},
  };
  return k;
}

const LogChannel* FindChannel(const std::string& name) {
  for (const LogChannel& c : LogChannels())
    if (name == c.name) return &c;
  return nullptr;
}

std::vector<std::string> ChannelNames() {
  std::vector<std::string> names;
  for (const LogChannel& c : LogChannels()) names.emplace_back(c.name);
  return names;
}

struct TimeUnit {
  const char* unit;
  double to_s;
};
const TimeUnit kTimeUnits[] = {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"ns", 1e-9}};

/// The GNSS fix's cells (FlightDataRow::gnss, aerofit/data/flight_data.hpp), which are no
/// channels: the flight case turns them into gnss_n_m ... at its site.
constexpr int kLatitude = -1, kLongitude = -2, kGnssHeight = -3, kSatellites = -4;
int GnssCell(const std::string& channel) {
  if (channel == "latitude") return kLatitude;
  if (channel == "longitude") return kLongitude;
  if (channel == "gnss_height") return kGnssHeight;
  if (channel == "satellites") return kSatellites;
  return 0;
}

/// One sample of one file, before the merge.
struct Sample {
  double t_s;
  int file;
  int line;
  std::vector<std::pair<int, double>> values;  // (channel, SI value)
};

SensorLogFile ReadFileEntry(const YamlMap& m, std::map<int, std::string>* channel_owner) {
  m.CheckKeys({"file", "time", "columns"});
  SensorLogFile f;
  f.line = m.line();
  f.path = ResolveRelativeTo(m.file(), m.String("file"));
  const YamlMap time = m.Map("time");
  time.CheckKeys({"column", "unit", "offset_s"});
  f.time_column = time.String("column");
  const std::string unit = time.String("unit");
  f.time_to_s = 0.0;
  for (const TimeUnit& u : kTimeUnits)
    if (unit == u.unit) f.time_to_s = u.to_s;
  if (f.time_to_s == 0.0)
    time.Fail("unit", "unknown time unit '" + unit + "': use s, ms, us or ns");
  f.time_offset_s = time.NumberOr("offset_s", 0.0);

  const YamlMap columns = m.Map("columns");
  if (!columns.node().IsMap() || columns.node().size() == 0)
    m.Fail("columns", "expected a mapping of the file's columns to channels, at least one");
  for (const auto& entry : columns.node()) {
    const std::string column = entry.first.as<std::string>();
    const YamlMap c = columns.Map(column);
    c.CheckKeys({"channel", "unit", "sign"});
    SensorLogColumn col;
    col.column = column;
    col.line = c.line();
    col.channel = c.String("channel");
    const LogChannel* ch = FindChannel(col.channel);
    if (ch == nullptr)
      c.Fail("channel", "unknown channel '" + col.channel +
                            "': " + UnknownKeyMessage(col.channel, ChannelNames()));
    const std::vector<UnitChoice>& units = *ch->units;
    const bool count = &units == &kCountUnits;
    col.unit = count ? c.OptionalString("unit").value_or("count") : c.String("unit");
    const UnitChoice* choice = nullptr;
    for (const UnitChoice& u : units)
      if (col.unit == u.unit) choice = &u;
    if (choice == nullptr)
      c.Fail("unit", "unit '" + col.unit + "' not known for " + col.channel + ": use " +
                         SensorLogUnits(col.channel));
    const std::string flight_column = std::string(ch->column_base) + choice->suffix;
    double to_si = 1.0;
    if (const int cell = GnssCell(col.channel); cell != 0) {
      col.channel_index = cell;  // latitude and longitude in radians, as the fix holds them
      to_si = (cell == kLatitude || cell == kLongitude) ? kRadPerDeg : 1.0;
    } else if (!FlightChannelFromName(flight_column, &col.channel_index, &to_si)) {
      c.Fail("channel", "the channel " + col.channel + " (flight-data column " + flight_column +
                            ") is not one this build of aerofit reads");
    }
    col.to_si = choice->factor * to_si;
    col.sign = c.NumberOr("sign", 1.0);
    if (col.sign != 1.0 && col.sign != -1.0) c.Fail("sign", "must be 1 or -1");
    const auto [it, inserted] =
        channel_owner->emplace(col.channel_index, f.path + " column " + column + " (line " +
                                                      std::to_string(col.line) + ")");
    if (!inserted)
      c.Fail("channel", "the channel " + col.channel + " is already given by " + it->second +
                            "; each channel comes from one column");
    f.columns.push_back(col);
  }
  return f;
}

double MedianOf(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::string SensorLogUnits(const std::string& channel) {
  const LogChannel* ch = FindChannel(channel);
  if (ch == nullptr) return "";
  std::string s;
  for (const UnitChoice& u : *ch->units) s += (s.empty() ? "" : ", ") + std::string(u.unit);
  return s;
}

FlightData ReadSensorLog(const YamlMap& flight, const std::string& key, double from_s, double to_s,
                         std::vector<SensorLogStats>* stats) {
  const YAML::Node list = flight.node()[key];
  if (!list.IsSequence() || list.size() == 0)
    flight.Fail(key,
                "expected a list of log files (- file: F.csv, time: {...}, columns: {...}), "
                "at least one");
  std::map<int, std::string> channel_owner;
  std::vector<SensorLogFile> files;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlMap m(flight.file(), list[i], flight.KeyPath(key) + "[" + std::to_string(i) + "]",
                    flight.LineOf(key));
    files.push_back(ReadFileEntry(m, &channel_owner));
  }

  // A fix's latitude and longitude come from one file (one row is one fix).
  for (const SensorLogFile& f : files) {
    const SensorLogColumn* lat = nullptr;
    const SensorLogColumn* lon = nullptr;
    for (const SensorLogColumn& c : f.columns) {
      if (c.channel_index == kLatitude) lat = &c;
      if (c.channel_index == kLongitude) lon = &c;
    }
    if ((lat == nullptr) != (lon == nullptr))
      throw InputError(flight.file(), (lat ? lat : lon)->line, flight.KeyPath(key),
                       "a GNSS fix's latitude and longitude come from the same file (" + f.path +
                           " has only its " + (lat ? "latitude" : "longitude") + ")");
  }

  std::vector<Sample> samples;
  std::vector<SensorLogStats> file_stats;
  for (std::size_t fi = 0; fi < files.size(); ++fi) {
    const SensorLogFile& f = files[fi];
    CsvOptions options;
    options.numeric_columns.push_back(f.time_column);
    for (const SensorLogColumn& c : f.columns)
      if (std::find(options.numeric_columns.begin(), options.numeric_columns.end(), c.column) ==
          options.numeric_columns.end())
        options.numeric_columns.push_back(c.column);
      else
        throw InputError(flight.file(), c.line, c.column,
                         "the column " + c.column + " of " + f.path + " is named twice");
    const CsvTable t = ReadCsvTable(f.path, options);
    const int time_index = t.Find(f.time_column);
    std::vector<int> index;
    for (const SensorLogColumn& c : f.columns) index.push_back(t.Find(c.column));
    SensorLogStats st;
    st.path = f.path;
    st.rows_read = static_cast<long>(t.rows.size());
    double previous = -INFINITY;
    int previous_line = 0;
    std::vector<double> steps;
    double last_in_window = NAN;
    for (const CsvRow& r : t.rows) {
      const double ts = r.cells[time_index] * f.time_to_s + f.time_offset_s;
      if (!(ts > previous))
        throw InputError(f.path, r.line, t.ColumnKey(time_index),
                         "time does not increase (the time at line " +
                             std::to_string(previous_line) + " is not earlier)");
      previous = ts;
      previous_line = r.line;
      if (ts < from_s || ts > to_s) continue;
      Sample s{ts, static_cast<int>(fi), r.line, {}};
      for (std::size_t k = 0; k < f.columns.size(); ++k) {
        const SensorLogColumn& col = f.columns[k];
        const double v = col.sign * col.to_si * r.cells[index[k]];
        const std::string key = t.ColumnKey(index[k]);
        if (col.channel_index == kLatitude && !(std::abs(v) <= std::numbers::pi / 2))
          throw InputError(f.path, r.line, key, "a latitude must be in [-90, 90] deg");
        if (col.channel_index == kLongitude &&
            !(v >= -std::numbers::pi && v <= 2 * std::numbers::pi))
          throw InputError(f.path, r.line, key, "a longitude must be in [-180, 360] deg");
        if (col.channel_index == kSatellites && !(v >= 0 && v == std::floor(v) && v < 1e6))
          throw InputError(f.path, r.line, key, "a satellite count is a whole number >= 0");
        if (col.channel_index == dynamics::kFlightStaticPressure && !(v > 0))
          throw InputError(f.path, r.line, key, "a pressure must be positive");
        s.values.emplace_back(col.channel_index, v);
      }
      if (!std::isnan(last_in_window)) {
        steps.push_back(ts - last_in_window);
        if (steps.back() > st.largest_step_s) {
          st.largest_step_s = steps.back();
          st.largest_step_after_s = last_in_window;
        }
      }
      last_in_window = ts;
      ++st.rows_in_window;
      samples.push_back(std::move(s));
    }
    st.median_step_s = MedianOf(steps);
    if (st.rows_in_window == 0)
      throw InputError(flight.file(), f.line, flight.KeyPath(key),
                       f.path + " has no row in the flight's window (" + std::to_string(from_s) +
                           " to " + std::to_string(to_s) + " s)");
    file_stats.push_back(st);
  }

  // The union of the files' times, in order; samples within 1e-9 s are one row.
  std::stable_sort(samples.begin(), samples.end(),
                   [](const Sample& a, const Sample& b) { return a.t_s < b.t_s; });
  FlightData data;
  data.path = files.front().path;
  const bool latitude = channel_owner.count(kLatitude), longitude = channel_owner.count(kLongitude);
  if (latitude != longitude ||
      (!latitude && (channel_owner.count(kGnssHeight) || channel_owner.count(kSatellites))))
    flight.Fail(key,
                "a GNSS fix needs both latitude and longitude (a height or a satellite "
                "count comes with them)");
  for (const auto& [channel, owner] : channel_owner) {
    if (channel < 0) {
      // lat_deg, lon_deg, gnss_h_m, gnss_satellites: the fix's columns.
      static const char* const kNames[] = {"lat_deg", "lon_deg", "gnss_h_m", "gnss_satellites"};
      data.gnss_column[-channel - 1] = static_cast<int>(data.columns.size());
      data.columns.emplace_back(kNames[-channel - 1]);
      continue;
    }
    data.column[channel] = static_cast<int>(data.columns.size());
    data.columns.emplace_back(kFlightChannelSiNames[channel]);
  }
  for (const Sample& s : samples) {
    if (data.rows.empty() || s.t_s - data.rows.back().t_s > 1e-9) {
      FlightDataRow row;
      row.line = s.line;
      row.t_s = s.t_s;
      data.rows.push_back(row);
    }
    FlightDataRow& row = data.rows.back();
    for (const auto& [channel, value] : s.values) {
      switch (channel) {
        case kLatitude:
          row.gnss.present = true;  // with its longitude: one file gives both (checked)
          row.gnss.latitude_rad = value;
          break;
        case kLongitude:
          row.gnss.longitude_rad = value;
          break;
        case kGnssHeight:
          row.gnss.has_height = true;
          row.gnss.height_m = value;
          break;
        case kSatellites:
          row.gnss.satellites = static_cast<int>(value);
          break;
        default:
          row.value[channel] = value;
          row.present[channel] = true;
      }
    }
  }
  if (stats) *stats = std::move(file_stats);
  return data;
}

}  // namespace aerofit::data

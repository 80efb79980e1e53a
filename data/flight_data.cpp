#include "aerofit/data/flight_data.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/csv_cells.hpp"
#include "data/echo_value.hpp"
#include "data/key_suggestion.hpp"
#include "data/text_file.hpp"

namespace aerofit::data {
namespace {

// How a channel's quantity is measured: its unit family and range.
enum class Kind { kLength, kSpeed, kAngle, kRate, kSpecificForce, kPressure };

struct ChannelSpec {
  const char* base;  // the name without its unit
  Kind kind;
  double limit_rad = 0.0;  // angles: |value| <= limit (rad); 0 = no limit
  const char* limit_deg_text = "";
  const char* limit_rad_text = "";
  bool non_negative = false;  // airspeed
  bool positive = false;      // pressure
};

const std::array<ChannelSpec, kFlightChannels>& Specs() {
  static const std::array<ChannelSpec, kFlightChannels> specs = {{
      {"x", Kind::kLength},
      {"y", Kind::kLength},
      {"z", Kind::kLength},
      {"h", Kind::kLength},
      {"vx", Kind::kSpeed},
      {"vy", Kind::kSpeed},
      {"vz", Kind::kSpeed},
      {"phi", Kind::kAngle},  // phi, psi: any finite (wrapped anyhow, or cumulative)
      {"theta", Kind::kAngle, kPi / 2.0, "[-90, 90] deg", "[-pi/2, pi/2] rad"},
      {"psi", Kind::kAngle},
      {"p", Kind::kRate},
      {"q", Kind::kRate},
      {"r", Kind::kRate},
      {"ax", Kind::kSpecificForce},
      {"ay", Kind::kSpecificForce},
      {"az", Kind::kSpecificForce},
      {"airspeed", Kind::kSpeed, 0.0, "", "", true},
      {"alpha", Kind::kAngle, kPi, "[-180, 180] deg", "[-pi, pi] rad"},
      {"beta", Kind::kAngle, kPi / 2.0, "[-90, 90] deg", "[-pi/2, pi/2] rad"},
      {"p", Kind::kPressure, 0.0, "", "", false, true},
      // Filled from lat_deg, lon_deg, gnss_h_m by the flight case (never a column).
      {"gnss_n", Kind::kLength},
      {"gnss_e", Kind::kLength},
      {"gnss_d", Kind::kLength},
  }};
  return specs;
}

/// The unit suffixes of a kind: SI first, then degrees where angles are involved.
std::vector<std::pair<std::string, double>> Units(Kind kind) {
  switch (kind) {
    case Kind::kLength:
      return {{"m", 1.0}};
    case Kind::kSpeed:
      return {{"m_s", 1.0}};
    case Kind::kAngle:
      return {{"rad", 1.0}, {"deg", kRadPerDeg}};
    case Kind::kRate:
      return {{"rad_s", 1.0}, {"deg_s", kRadPerDeg}};
    case Kind::kSpecificForce:
      return {{"m_s2", 1.0}};
    case Kind::kPressure:
      return {{"pa", 1.0}, {"hpa", 100.0}};
  }
  return {};
}

bool IsAngular(int channel) {
  const Kind k = Specs()[channel].kind;
  return k == Kind::kAngle || k == Kind::kRate;
}

bool IsGnssChannel(int channel) {
  return channel == kFlightGnssNorth || channel == kFlightGnssEast || channel == kFlightGnssDown;
}

// The columns of a GNSS fix, in the order of FlightData::gnss_column.
constexpr std::array<const char*, 4> kGnssColumns = {"lat_deg", "lon_deg", "gnss_h_m",
                                                     "gnss_satellites"};
enum GnssColumn { kLat = 0, kLon, kHeight, kSatellites };

// What a column holds.
enum class Role { kTime, kValue, kSigma, kGnss };

struct Column {
  Role role = Role::kTime;
  int channel = -1;  // kGnss: the GnssColumn
  double to_si = 1.0;
};

/// The names of a channel for messages, degrees first ("phi_deg or phi_rad", as
/// the range-data reader says it), with a prefix ("sigma_").
std::vector<std::string> NamesForMessages(int channel, const std::string& prefix) {
  std::vector<std::string> names;
  for (const std::string& n : FlightChannelColumnNames(channel))
    names.insert(names.begin(), prefix + n);
  return names;
}

/// Every column name a flight-data file may have: t_s, each channel in each unit,
/// sigma_ of each.
std::vector<std::string> KnownColumnNames() {
  std::vector<std::string> names = {"t_s"};
  for (const std::string prefix : {"", "sigma_"})
    for (int c = 0; c < kFlightChannels; ++c)
      if (!IsGnssChannel(c))
        for (const std::string& n : NamesForMessages(c, prefix)) names.push_back(n);
  for (const char* n : kGnssColumns) names.push_back(n);
  return names;
}

// "a or b or c".
std::string JoinAllWithOr(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i == 0 ? "" : " or ") + names[i];
  return s;
}

/// What to say about a name that is no channel (a column, with `sigma_` allowed and
/// `t_s` among the names, or a key): a channel in a unit not accepted ("h_ft" ->
/// h_m), a channel without a unit ("phi" -> phi_deg or phi_rad), a near miss, or
/// the list.
std::string ChannelMessage(std::string_view name, bool column) {
  const std::string prefix = column && name.starts_with("sigma_") ? "sigma_" : "";
  const std::string_view rest = name.substr(prefix.size());
  // (p is both the roll rate and the static pressure: every channel of the base.)
  std::vector<std::string> same_base;
  for (int c = 0; c < kFlightChannels; ++c) {
    const std::string base = std::string(Specs()[c].base) + "_";
    if (rest.starts_with(base) && rest.size() > base.size())
      for (const std::string& n : NamesForMessages(c, prefix)) same_base.push_back(n);
  }
  if (!same_base.empty()) return "unit not accepted here, use " + JoinAllWithOr(same_base);
  std::vector<std::string> allowed;
  if (column) {
    allowed = KnownColumnNames();
  } else {
    for (int c = 0; c < kFlightChannels; ++c)
      for (const std::string& n : NamesForMessages(c, "")) allowed.push_back(n);
  }
  const std::string m = UnknownKeyMessage(name, allowed);
  if (!m.starts_with("unknown key; allowed here")) return m;
  std::string list = column ? "t_s" : "";
  for (int c = 0; c < kFlightChannels; ++c)
    if (!column || !IsGnssChannel(c))
      for (const std::string& n : NamesForMessages(c, "")) list += (list.empty() ? "" : ", ") + n;
  if (column) list += ", lat_deg, lon_deg, gnss_h_m, gnss_satellites";
  return column ? "the columns are " + list +
                      ", and sigma_ followed by any of these but t_s and the GNSS fix columns"
                : "the channels are " + list;
}

struct Header {
  std::vector<Column> roles;
  int time = -1;
  std::array<int, kFlightChannels> sigma{};  // column of each channel's sigma, or -1
};

Header ParseHeader(FlightData* f, const std::vector<std::string_view>& cells) {
  Header h;
  h.sigma.fill(-1);
  for (std::string_view raw : cells) {
    const std::string_view c = UnquoteCell(raw);
    const std::size_t j = f->columns.size();
    if (c.empty())
      throw InputError(f->path, f->header_line, "column " + std::to_string(j + 1),
                       "empty column name");
    f->columns.emplace_back(c);
    const std::string key = ColumnKeyAt(f->columns, j);
    if (std::find(f->columns.begin(), f->columns.end() - 1, c) != f->columns.end() - 1)
      throw InputError(f->path, f->header_line, key, "column name repeated in the header");
    Column col;
    const auto gnss = std::find(kGnssColumns.begin(), kGnssColumns.end(), c);
    if (c == "t_s") {
      col.role = Role::kTime;
      h.time = static_cast<int>(j);
    } else if (gnss != kGnssColumns.end()) {
      col.role = Role::kGnss;
      col.channel = static_cast<int>(gnss - kGnssColumns.begin());
      f->gnss_column[col.channel] = static_cast<int>(j);
    } else {
      const bool is_sigma = c.starts_with("sigma_");
      const std::string_view name = is_sigma ? c.substr(6) : c;
      if (!FlightChannelFromName(name, &col.channel, &col.to_si))
        throw InputError(f->path, f->header_line, key,
                         "unknown column: " + ChannelMessage(c, true));
      if (IsGnssChannel(col.channel))
        throw InputError(f->path, f->header_line, key,
                         "a GNSS fix is given as lat_deg, lon_deg (and gnss_h_m), WGS-84; the "
                         "flight case converts it to gnss_n_m, gnss_e_m, gnss_d_m at its site");
      col.role = is_sigma ? Role::kSigma : Role::kValue;
      int& slot = is_sigma ? h.sigma[col.channel] : f->column[col.channel];
      if (slot >= 0)
        throw InputError(f->path, f->header_line, key,
                         "give " + f->columns[slot] + " or " + f->columns[j] +
                             ", not both (one channel, one unit)");
      slot = static_cast<int>(j);
    }
    h.roles.push_back(col);
  }
  if (h.time < 0)
    throw InputError(f->path, f->header_line, "t_s",
                     "missing column (a flight-data file has a time column t_s)");
  const bool any_gnss = f->gnss_column[kLat] >= 0 || f->gnss_column[kLon] >= 0 ||
                        f->gnss_column[kHeight] >= 0 || f->gnss_column[kSatellites] >= 0;
  for (int k : {kLat, kLon})
    if (any_gnss && f->gnss_column[k] < 0)
      throw InputError(f->path, f->header_line, kGnssColumns[k],
                       "missing column: a GNSS fix has lat_deg and lon_deg (gnss_h_m and "
                       "gnss_satellites optional)");
  bool any = any_gnss;
  for (int c = 0; c < kFlightChannels; ++c) {
    any = any || f->column[c] >= 0;
    if (h.sigma[c] < 0) continue;
    const std::string key = ColumnKeyAt(f->columns, h.sigma[c]);
    if (f->column[c] < 0)
      throw InputError(
          f->path, f->header_line, key,
          "a sigma column without its channel's column " + f->columns[h.sigma[c]].substr(6));
    const std::string& value_name = f->columns[f->column[c]];
    if (f->columns[h.sigma[c]] != "sigma_" + value_name)
      throw InputError(f->path, f->header_line, key,
                       "a sigma is in the unit of its channel: use sigma_" + value_name);
  }
  if (!any)
    throw InputError(f->path, f->header_line, "",
                     "no channel columns (x_m, h_m, phi_deg, p_deg_s, ax_m_s2, p_pa, lat_deg, "
                     "...; see docs/flight-data.md)");
  return h;
}

FlightDataRow ParseRow(const FlightData& f, const Header& h, int line,
                       const std::vector<std::string_view>& cells) {
  FlightDataRow row;
  row.line = line;
  std::array<double, kFlightChannels> sigma{};
  bool any_value = false;
  for (std::size_t j = 0; j < cells.size(); ++j) {
    const Column& col = h.roles[j];
    const std::string_view text = cells[j];
    const auto fail = [&](const std::string& message) {
      throw InputError(f.path, line, ColumnKeyAt(f.columns, j), message);
    };
    if (text.empty()) {
      if (col.role == Role::kTime) fail("empty cell: every row needs its time");
      continue;  // not measured at this time, or no row sigma
    }
    double v = 0.0;
    if (!ParseFiniteNumber(text, &v)) {
      const std::string cell(text);
      fail("'" + EchoValue(cell) +
           (IsNonFiniteNumber(cell) ? "' is not a finite number" : "' is not a number"));
    }
    switch (col.role) {
      case Role::kTime:
        row.t_s = v;
        break;
      case Role::kValue: {
        const ChannelSpec& spec = Specs()[col.channel];
        const double si = v * col.to_si;
        if (spec.limit_rad > 0.0 && !(std::fabs(si) <= spec.limit_rad))
          fail(FormatExact(v) + " is outside " +
               (col.to_si == 1.0 ? spec.limit_rad_text : spec.limit_deg_text));
        if (spec.non_negative && v < 0.0) fail("must not be negative");
        if (spec.positive && !(v > 0.0)) fail("must be positive (an absolute pressure)");
        row.value[col.channel] = si;
        row.present[col.channel] = true;
        any_value = true;
        break;
      }
      case Role::kSigma:
        if (!(v > 0.0)) fail("must be positive (leave the cell empty for the default sigma)");
        sigma[col.channel] = v * col.to_si;
        break;
      case Role::kGnss:
        switch (col.channel) {
          case kLat:
            if (!(std::fabs(v) <= 90.0)) fail(FormatExact(v) + " is outside [-90, 90] deg");
            row.gnss.latitude_rad = v * kRadPerDeg;
            row.gnss.present = true;
            break;
          case kLon:
            if (!(v >= -180.0 && v <= 360.0)) fail(FormatExact(v) + " is outside [-180, 360] deg");
            row.gnss.longitude_rad = v * kRadPerDeg;
            break;
          case kHeight:
            row.gnss.has_height = true;
            row.gnss.height_m = v;
            break;
          case kSatellites:
            if (!(v >= 0.0 && v == std::floor(v) && v < 1000.0))
              fail("must be a whole number of satellites, 0 or more");
            row.gnss.satellites = static_cast<int>(v);
            break;
        }
        any_value = true;
        break;
    }
  }
  // A fix is lat_deg and lon_deg together; its height and satellites go with them.
  const auto cell = [&](int k) {
    const int j = f.gnss_column[k];
    return j >= 0 && !cells[static_cast<std::size_t>(j)].empty();
  };
  if (cell(kLat) != cell(kLon) || (!cell(kLat) && (cell(kHeight) || cell(kSatellites)))) {
    const int k = !cell(kLat) ? kLat : kLon;
    throw InputError(f.path, line, ColumnKeyAt(f.columns, f.gnss_column[k]),
                     "empty cell in a GNSS fix: lat_deg and lon_deg are given together (with "
                     "gnss_h_m, gnss_satellites)");
  }
  if (!any_value)
    throw InputError(f.path, line, ColumnKeyAt(f.columns, h.time),
                     "no value in this row (every row measures at least one channel)");
  for (int c = 0; c < kFlightChannels; ++c)
    if (row.present[c]) row.sigma[c] = sigma[c];  // a sigma beside an empty value: ignored
  return row;
}

double Median(std::vector<double> v) {
  const std::size_t n = v.size();
  std::sort(v.begin(), v.end());
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// The first row (index >= 1) whose step from the row before is a gap, or 0.
std::size_t FirstGap(const std::vector<FlightDataRow>& rows, double* median_step) {
  if (rows.size() < 3) return 0;
  std::vector<double> steps;
  for (std::size_t i = 1; i < rows.size(); ++i) steps.push_back(rows[i].t_s - rows[i - 1].t_s);
  *median_step = Median(steps);
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (steps[i - 1] > kFlightGapFactor * *median_step) return i;
  return 0;
}

// --- writer ---------------------------------------------------------------------

/// The degrees to write for `rad`: a double whose shortest text, read and converted
/// as the reader does (d * kRadPerDeg), gives back exactly `rad` when one exists near
/// rad / kRadPerDeg; otherwise the nearest that stays within |rad| (so that a value
/// at its range limit stays in range). (As range_data.cpp does.)
double DegreesFor(double rad) {
  const double d0 = rad / kRadPerDeg;
  for (int step = 0; step <= 8; ++step) {
    // d0, d0+1ulp, d0-1ulp, d0+2ulp, ...
    double candidate = d0;
    const int n = (step + 1) / 2;
    const double toward = (step % 2 == 1) ? INFINITY : -INFINITY;
    for (int k = 0; k < n; ++k) candidate = std::nextafter(candidate, toward);
    if (candidate * kRadPerDeg == rad) return candidate;
  }
  double d = d0;
  while (std::fabs(d * kRadPerDeg) > std::fabs(rad)) d = std::nextafter(d, 0.0);
  return d;
}

[[noreturn]] void Invalid(const FlightDataRow* row, std::size_t index, const std::string& message) {
  std::string where = "flight data";
  if (row) where += ", row " + std::to_string(index) + " (t = " + FormatExact(row->t_s) + " s)";
  throw std::invalid_argument(where + ": " + message);
}

void CheckForWriting(const FlightData& data) {
  if (data.rows.empty()) Invalid(nullptr, 0, "no rows to write");
  for (std::size_t i = 0; i < data.rows.size(); ++i) {
    const FlightDataRow& r = data.rows[i];
    if (!std::isfinite(r.t_s)) Invalid(&r, i, "time is not finite");
    if (i > 0 && !(r.t_s > data.rows[i - 1].t_s)) Invalid(&r, i, "times not strictly increasing");
    bool any = false;
    for (int c = 0; c < kFlightChannels; ++c) {
      const ChannelSpec& spec = Specs()[c];
      if (!std::isfinite(r.sigma[c]) || r.sigma[c] < 0.0)
        Invalid(&r, i, std::string("sigma of ") + spec.base + " negative or not finite");
      if (!r.present[c]) continue;
      any = true;
      const double v = r.value[c];
      if (!std::isfinite(v)) Invalid(&r, i, std::string(spec.base) + " not finite");
      if (spec.limit_rad > 0.0 && !(std::fabs(v) <= spec.limit_rad))
        Invalid(&r, i, std::string(spec.base) + " out of range " + spec.limit_rad_text);
      if (spec.non_negative && v < 0.0) Invalid(&r, i, std::string(spec.base) + " negative");
      if (spec.positive && !(v > 0.0)) Invalid(&r, i, std::string(spec.base) + " not positive");
    }
    if (r.gnss.present) {
      any = true;
      if (!(std::fabs(r.gnss.latitude_rad) <= kPi / 2.0) || !std::isfinite(r.gnss.longitude_rad) ||
          !std::isfinite(r.gnss.height_m))
        Invalid(&r, i, "GNSS fix out of range or not finite");
    }
    if (!any) Invalid(&r, i, "no value in this row");
  }
  double median = 0.0;
  if (const std::size_t gap = FirstGap(data.rows, &median); gap > 0)
    Invalid(&data.rows[gap], gap,
            "a gap: the step from the row before is more than " + FormatExact(kFlightGapFactor) +
                " times the median step " + FormatExact(median) + " s");
}

}  // namespace

const std::vector<std::string>& FlightChannelColumnNames(int channel) {
  static const std::array<std::vector<std::string>, kFlightChannels> names = [] {
    std::array<std::vector<std::string>, kFlightChannels> n;
    for (int c = 0; c < kFlightChannels; ++c)
      for (const auto& [unit, factor] : Units(Specs()[c].kind))
        n[c].push_back(std::string(Specs()[c].base) + "_" + unit);
    return n;
  }();
  return names.at(static_cast<std::size_t>(channel));
}

const std::vector<std::string>& FlightChannelAllNames() {
  static const std::vector<std::string> all = [] {
    std::vector<std::string> a;
    for (int c = 0; c < kFlightChannels; ++c)
      for (const std::string& n : FlightChannelColumnNames(c)) a.push_back(n);
    return a;
  }();
  return all;
}

bool FlightChannelFromName(std::string_view name, int* channel, double* to_si) {
  for (int c = 0; c < kFlightChannels; ++c) {
    const std::vector<std::pair<std::string, double>> units = Units(Specs()[c].kind);
    for (std::size_t u = 0; u < units.size(); ++u)
      if (name == FlightChannelColumnNames(c)[u]) {
        *channel = c;
        *to_si = units[u].second;
        return true;
      }
  }
  return false;
}

std::string UnknownFlightChannelMessage(std::string_view name) {
  return ChannelMessage(name, false);
}

std::string FlightData::ColumnKey(int channel) const {
  const int j = column.at(static_cast<std::size_t>(channel));
  if (j < 0) return kFlightChannelSiNames[channel];
  return ColumnKeyAt(columns, static_cast<std::size_t>(j));
}

long FlightData::Count(int channel) const {
  long n = 0;
  for (const FlightDataRow& r : rows) n += r.present.at(static_cast<std::size_t>(channel)) ? 1 : 0;
  return n;
}

FlightData ReadFlightData(const std::string& path) {
  FlightData f;
  f.path = path;
  Header header;
  // A line at a time: the parsed rows and one line in memory, not the text beside them.
  TextLines lines(path);
  std::string line;
  while (lines.Next(&line)) {
    const int line_number = lines.line_number();
    if (SkippableLine(line)) continue;
    const std::vector<std::string_view> cells = SplitCells(line);
    if (f.header_line == 0) {
      f.header_line = line_number;
      header = ParseHeader(&f, cells);
      continue;
    }
    CheckCellCount(path, line_number, cells.size(), f.columns, f.header_line);
    FlightDataRow row = ParseRow(f, header, line_number, cells);
    if (!f.rows.empty() && !(row.t_s > f.rows.back().t_s)) {
      const FlightDataRow& prev = f.rows.back();
      throw InputError(path, line_number, ColumnKeyAt(f.columns, header.time),
                       "not strictly increasing: " + FormatExact(row.t_s) + " follows " +
                           FormatExact(prev.t_s) + " (line " + std::to_string(prev.line) + ")");
    }
    f.rows.push_back(std::move(row));
  }
  if (f.header_line == 0)
    throw InputError(path, 0, "", "empty file: expected a header line naming the columns");
  if (f.rows.empty()) throw InputError(path, f.header_line, "", "no data rows after the header");
  double median = 0.0;
  if (const std::size_t gap = FirstGap(f.rows, &median); gap > 0) {
    const FlightDataRow& a = f.rows[gap - 1];
    const FlightDataRow& b = f.rows[gap];
    throw InputError(path, b.line, ColumnKeyAt(f.columns, header.time),
                     "a gap in the data: " + FormatExact(b.t_s - a.t_s) +
                         " s after t = " + FormatExact(a.t_s) + " s (line " +
                         std::to_string(a.line) + ") is more than " +
                         FormatExact(kFlightGapFactor) + " times the median step " +
                         FormatExact(median) + " s of the file; split the flight at the gap");
  }
  return f;
}

std::string FlightDataText(const FlightData& data, const FlightWriteOptions& options) {
  CheckForWriting(data);
  std::array<bool, kFlightChannels> value_column{}, sigma_column{};
  std::array<bool, 4> gnss_column{};
  for (const FlightDataRow& r : data.rows) {
    for (int c = 0; c < kFlightChannels; ++c) {
      if (IsGnssChannel(c)) continue;  // written as the fix it came from
      value_column[c] = value_column[c] || r.present[c];
      sigma_column[c] = sigma_column[c] || (r.present[c] && r.sigma[c] != 0.0);
    }
    gnss_column[kLat] = gnss_column[kLon] = gnss_column[kLat] || r.gnss.present;
    gnss_column[kHeight] = gnss_column[kHeight] || (r.gnss.present && r.gnss.has_height);
    gnss_column[kSatellites] =
        gnss_column[kSatellites] || (r.gnss.present && r.gnss.satellites >= 0);
  }
  const bool deg = options.angles_in_degrees;
  // The column name of each channel: SI, or degrees for the angular ones.
  auto name = [&](int c) {
    const std::vector<std::string>& names = FlightChannelColumnNames(c);
    return deg && IsAngular(c) ? names[1] : names[0];
  };
  auto number = [&](int c, double si) {
    return FormatExact(deg && IsAngular(c) ? DegreesFor(si) : si);
  };

  std::string out;
  std::istringstream comment(options.comment);
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on a + chain.
  for (std::string l; std::getline(comment, l);) {
    out += l.empty() ? "#" : "# ";
    out += l;
    out += "\n";
  }
  out += "t_s";
  for (int c = 0; c < kFlightChannels; ++c)
    if (value_column[c]) {
      out += ",";
      out += name(c);
    }
  for (int k = 0; k < 4; ++k)
    if (gnss_column[k]) {
      out += ",";
      out += kGnssColumns[k];
    }
  for (int c = 0; c < kFlightChannels; ++c)
    if (sigma_column[c]) {
      out += ",sigma_";
      out += name(c);
    }
  out += "\n";
  for (const FlightDataRow& r : data.rows) {
    out += FormatExact(r.t_s);
    for (int c = 0; c < kFlightChannels; ++c) {
      if (!value_column[c]) continue;
      out += ",";
      if (r.present[c]) out += number(c, r.value[c]);
    }
    for (int k = 0; k < 4; ++k) {
      if (!gnss_column[k]) continue;
      out += ",";
      if (!r.gnss.present) continue;
      if (k == kLat) out += FormatExact(DegreesFor(r.gnss.latitude_rad));
      if (k == kLon) out += FormatExact(DegreesFor(r.gnss.longitude_rad));
      if (k == kHeight && r.gnss.has_height) out += FormatExact(r.gnss.height_m);
      if (k == kSatellites && r.gnss.satellites >= 0) out += std::to_string(r.gnss.satellites);
    }
    for (int c = 0; c < kFlightChannels; ++c) {
      if (!sigma_column[c]) continue;
      out += ",";
      if (r.present[c] && r.sigma[c] != 0.0) out += number(c, r.sigma[c]);
    }
    out += "\n";
  }
  return out;
}

void WriteFlightData(const std::string& path, const FlightData& data,
                     const FlightWriteOptions& options) {
  WriteFileAtomically(path, FlightDataText(data, options));
}

}  // namespace aerofit::data

#include "aerofit/data/range_data.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/csv_cells.hpp"
#include "data/echo_value.hpp"
#include "data/key_suggestion.hpp"
#include "data/text_file.hpp"

namespace aerofit::data {
namespace {

// Largest |station| accepted: a station number, not a distance in mm.
constexpr double kMaxStation = 1e9;

// What a column holds.
enum class Role { kShot, kStation, kTime, kValue, kSigmaPosition, kSigmaAngle };

struct Column {
  Role role;
  int channel = -1;    // kValue, kSigmaAngle: the RangeChannel
  double to_si = 1.0;  // kRadPerDeg for a _deg column
  double limit = 0.0;  // angle columns: |value| <= limit, in the column's unit
  const char* range_text = "";
};

// Every column name a range-data file may have, with what it holds.
const std::vector<std::pair<std::string, Column>>& KnownColumns() {
  static const std::vector<std::pair<std::string, Column>> columns = [] {
    std::vector<std::pair<std::string, Column>> c = {
        {"shot", {Role::kShot}},          {"station", {Role::kStation}},
        {"t_s", {Role::kTime}},           {"x_m", {Role::kValue, kRangeX}},
        {"y_m", {Role::kValue, kRangeY}}, {"z_m", {Role::kValue, kRangeZ}}};
    struct Angle {
      const char* name;
      int channel;
      double limit_deg;
      const char* deg_text;
      const char* rad_text;
    };
    // phi and psi as ranges record them: wrapped to any interval or cumulative (any
    // finite number; residuals compare wrapped differences). theta keeps its range.
    const Angle angles[] = {{"phi", kRangePhi, 0.0, "", ""},
                            {"theta", kRangeTheta, 90.0, "[-90, 90] deg", "[-pi/2, pi/2] rad"},
                            {"psi", kRangePsi, 0.0, "", ""}};
    for (const Angle& a : angles) {
      const double limit_rad = a.limit_deg == 0.0 ? 0.0 : kPi / 2.0;
      c.push_back({std::string(a.name) + "_deg",
                   {Role::kValue, a.channel, kRadPerDeg, a.limit_deg, a.deg_text}});
      c.push_back(
          {std::string(a.name) + "_rad", {Role::kValue, a.channel, 1.0, limit_rad, a.rad_text}});
    }
    c.push_back({"sigma_pos_m", {Role::kSigmaPosition}});
    for (const Angle& a : angles) {
      c.push_back(
          {std::string("sigma_") + a.name + "_deg", {Role::kSigmaAngle, a.channel, kRadPerDeg}});
      c.push_back({std::string("sigma_") + a.name + "_rad", {Role::kSigmaAngle, a.channel, 1.0}});
    }
    return c;
  }();
  return columns;
}

std::vector<std::string> KnownColumnNames() {
  std::vector<std::string> names;
  for (const auto& [name, column] : KnownColumns()) names.push_back(name);
  return names;
}

// The two unit variants of one quantity ("phi_deg", "phi_rad") must not both appear.
void CheckOneUnitEach(const RangeFile& f, const std::vector<Column>& roles) {
  for (std::size_t i = 0; i < roles.size(); ++i)
    for (std::size_t j = i + 1; j < roles.size(); ++j) {
      const Column& a = roles[i];
      const Column& b = roles[j];
      const bool same_quantity = a.role == b.role && a.channel == b.channel &&
                                 (a.role == Role::kValue || a.role == Role::kSigmaAngle) &&
                                 a.channel >= kRangePhi;
      if (same_quantity)
        throw InputError(f.path, f.header_line, ColumnKeyAt(f.columns, j),
                         "give " + f.columns[i] + " or " + f.columns[j] + ", not both");
    }
}

struct Header {
  std::vector<Column> roles;
  int shot = -1, station = -1, time = -1;
};

Header ParseHeader(RangeFile* f, const std::vector<std::string_view>& cells) {
  Header h;
  const std::vector<std::string> allowed = KnownColumnNames();
  for (std::string_view raw : cells) {
    const std::string_view c = UnquoteCell(raw);
    const std::size_t j = f->columns.size();
    const std::string where_empty = "column " + std::to_string(j + 1);
    if (c.empty()) throw InputError(f->path, f->header_line, where_empty, "empty column name");
    f->columns.emplace_back(c);
    const std::string key = ColumnKeyAt(f->columns, j);
    if (std::find(f->columns.begin(), f->columns.end() - 1, c) != f->columns.end() - 1)
      throw InputError(f->path, f->header_line, key, "column name repeated in the header");
    const auto known = std::find_if(KnownColumns().begin(), KnownColumns().end(),
                                    [&](const auto& k) { return k.first == c; });
    if (known == KnownColumns().end())
      throw InputError(f->path, f->header_line, key,
                       "unknown column: " + UnknownKeyMessage(c, allowed));
    h.roles.push_back(known->second);
    if (known->second.role == Role::kShot) h.shot = static_cast<int>(j);
    if (known->second.role == Role::kStation) h.station = static_cast<int>(j);
    if (known->second.role == Role::kTime) h.time = static_cast<int>(j);
  }
  CheckOneUnitEach(*f, h.roles);
  for (const auto& [index, name] : {std::pair{h.time, "t_s"}, std::pair{h.station, "station"}})
    if (index < 0)
      throw InputError(f->path, f->header_line, name,
                       "missing column (a range-data file has columns "
                       "shot,station,t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg)");
  const bool measures = std::any_of(h.roles.begin(), h.roles.end(),
                                    [](const Column& c) { return c.role == Role::kValue; });
  if (!measures)
    throw InputError(f->path, f->header_line, "",
                     "no measurement columns (x_m, y_m, z_m, phi_deg, theta_deg, psi_deg)");
  f->has_shot_column = h.shot >= 0;
  return h;
}

double ParseNumberCell(const RangeFile& f, int line, std::size_t j, std::string_view text) {
  double v = 0.0;
  if (!ParseFiniteNumber(text, &v)) {
    const std::string cell(text);
    throw InputError(
        f.path, line, ColumnKeyAt(f.columns, j),
        "'" + EchoValue(cell) +
            (IsNonFiniteNumber(cell) ? "' is not a finite number" : "' is not a number"));
  }
  return v;
}

RangeStation ParseRow(const RangeFile& f, const Header& h, int line,
                      const std::vector<std::string_view>& cells,
                      const std::string& default_shot_id) {
  RangeStation s;
  s.line = line;
  s.shot = default_shot_id;
  for (std::size_t j = 0; j < cells.size(); ++j) {
    const Column& col = h.roles[j];
    const std::string_view text = cells[j];
    const auto fail = [&](const std::string& message) {
      throw InputError(f.path, line, ColumnKeyAt(f.columns, j), message);
    };
    if (col.role == Role::kShot) {
      s.shot = std::string(UnquoteCell(text));
      if (s.shot.empty()) fail("empty cell: every row needs its shot id");
      if (!IsValidShotId(s.shot))
        fail("shot id '" + EchoValue(s.shot) +
             "' is not a plain name (letters, digits, '_', '-', '.')");
      continue;
    }
    if (text.empty()) {
      if (col.role == Role::kStation) fail("empty cell: every row needs its station");
      if (col.role == Role::kTime) fail("empty cell: every row needs its time");
      continue;  // a value not measured, or a sigma left to the default
    }
    const double v = ParseNumberCell(f, line, j, text);
    switch (col.role) {
      case Role::kStation:
        if (std::fabs(v) > kMaxStation)
          fail("'" + EchoValue(text) + "' is too large for a station number (at most " +
               FormatExact(kMaxStation) + " in size)");
        if (v != std::floor(v))
          fail("'" + EchoValue(text) + "' is not a station number (a whole number)");
        s.station = static_cast<int>(v);
        break;
      case Role::kTime:
        s.t_s = v;
        break;
      case Role::kValue:
        if (col.limit > 0.0 && !(std::fabs(v) <= col.limit))
          fail(FormatExact(v) + " is outside " + col.range_text);
        s.value[col.channel] = v * col.to_si;
        s.present[col.channel] = true;
        break;
      case Role::kSigmaPosition:
        if (!(v > 0.0)) fail("must be positive (leave the cell empty for the default sigma)");
        s.sigma[kRangeX] = s.sigma[kRangeY] = s.sigma[kRangeZ] = v;
        break;
      case Role::kSigmaAngle:
        if (!(v > 0.0)) fail("must be positive (leave the cell empty for the default sigma)");
        s.sigma[col.channel] = v * col.to_si;
        break;
      case Role::kShot:
        break;
    }
  }
  return s;
}

// Times strictly increasing and stations unique, within each shot.
void CheckShot(const RangeFile& f, const Header& h, const RangeShotData& shot) {
  std::map<int, int> station_lines;
  for (std::size_t i = 0; i < shot.stations.size(); ++i) {
    const RangeStation& s = shot.stations[i];
    if (i > 0 && !(s.t_s > shot.stations[i - 1].t_s)) {
      const RangeStation& prev = shot.stations[i - 1];
      throw InputError(f.path, s.line, ColumnKeyAt(f.columns, h.time),
                       "not strictly increasing within shot " + shot.shot + ": " +
                           FormatExact(s.t_s) + " follows " + FormatExact(prev.t_s) + " (line " +
                           std::to_string(prev.line) + ")");
    }
    const auto [it, inserted] = station_lines.emplace(s.station, s.line);
    if (!inserted)
      throw InputError(f.path, s.line, ColumnKeyAt(f.columns, h.station),
                       "station " + std::to_string(s.station) + " of shot " + shot.shot +
                           " repeated (first at line " + std::to_string(it->second) + ")");
  }
}

// --- writer ---------------------------------------------------------------------

const char* const kAngleBase[] = {"phi", "theta", "psi"};

/// The degrees to write for `rad`: a double whose shortest text, read and converted
/// as the reader does (d * kRadPerDeg), gives back exactly `rad` when one exists near
/// rad / kRadPerDeg; otherwise the nearest.
double DegreesFor(double rad, double limit_deg) {
  const double d0 = rad / kRadPerDeg;
  double candidate = d0;
  double found = d0;
  for (int step = 0; step <= 8; ++step) {
    // d0, d0+1ulp, d0-1ulp, d0+2ulp, ...
    candidate = d0;
    const int n = (step + 1) / 2;
    const double toward = (step % 2 == 1) ? INFINITY : -INFINITY;
    for (int k = 0; k < n; ++k) candidate = std::nextafter(candidate, toward);
    if (candidate * kRadPerDeg == rad) {
      found = candidate;
      break;
    }
  }
  return std::clamp(found, -limit_deg, limit_deg);
}

void Invalid(const RangeShotData& shot, const RangeStation* s, const std::string& message) {
  std::string where = "range data, shot '" + shot.shot + "'";
  if (s) where += ", station " + std::to_string(s->station);
  throw std::invalid_argument(where + ": " + message);
}

void CheckForWriting(const std::vector<RangeShotData>& shots) {
  if (shots.empty()) throw std::invalid_argument("range data: no shots to write");
  std::map<std::string, int> seen;
  const double limit_rad[] = {INFINITY, kPi / 2.0, INFINITY};  // phi, psi: any finite
  for (const RangeShotData& shot : shots) {
    if (!IsValidShotId(shot.shot)) Invalid(shot, nullptr, "not a plain name");
    if (!seen.emplace(shot.shot, 0).second) Invalid(shot, nullptr, "given twice");
    if (shot.stations.empty()) Invalid(shot, nullptr, "no stations");
    std::map<int, int> stations;
    for (std::size_t i = 0; i < shot.stations.size(); ++i) {
      const RangeStation& s = shot.stations[i];
      if (!std::isfinite(s.t_s)) Invalid(shot, &s, "time is not finite");
      if (i > 0 && !(s.t_s > shot.stations[i - 1].t_s))
        Invalid(shot, &s, "times not strictly increasing");
      if (!stations.emplace(s.station, 0).second) Invalid(shot, &s, "station repeated");
      if (std::fabs(static_cast<double>(s.station)) > kMaxStation)
        Invalid(shot, &s, "station number too large");
      for (int c = 0; c < kRangeChannels; ++c) {
        if (s.present[c] && !std::isfinite(s.value[c])) Invalid(shot, &s, "value not finite");
        if (s.present[c] && c >= kRangePhi && !(std::fabs(s.value[c]) <= limit_rad[c - kRangePhi]))
          Invalid(shot, &s, std::string(kAngleBase[c - kRangePhi]) + " out of range");
        if (!std::isfinite(s.sigma[c]) || s.sigma[c] < 0.0)
          Invalid(shot, &s, "sigma negative or not finite");
      }
      if (s.sigma[kRangeX] != s.sigma[kRangeY] || s.sigma[kRangeX] != s.sigma[kRangeZ])
        Invalid(shot, &s, "x, y and z sigmas differ; the file has one sigma_pos_m");
    }
  }
}

}  // namespace

const std::array<const char*, kRangeChannels>& RangeChannelNames() {
  static const std::array<const char*, kRangeChannels> names = {"x_m", "y_m",   "z_m",
                                                                "phi", "theta", "psi"};
  return names;
}

bool IsValidShotId(const std::string& id) {
  if (id.empty() || id.front() == '.') return false;
  for (const char c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  return true;
}

std::string RangeFile::ColumnKey(const std::string& name) const {
  for (std::size_t j = 0; j < columns.size(); ++j)
    if (columns[j] == name) return ColumnKeyAt(columns, j);
  return name;
}

RangeFile ReadRangeFile(const std::string& path, const std::string& default_shot_id) {
  RangeFile f;
  f.path = path;
  Header header;
  std::map<std::string, std::size_t> shot_index;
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
      if (!f.has_shot_column && default_shot_id.empty())
        throw InputError(path, f.header_line, "shot",
                         "missing column: this file does not say which shot its rows belong to");
      if (!f.has_shot_column && !IsValidShotId(default_shot_id))
        throw InputError(path, f.header_line, "shot",
                         "the shot id '" + default_shot_id +
                             "' given for this file is not a "
                             "plain name (letters, digits, '_', '-', '.')");
      continue;
    }
    CheckCellCount(path, line_number, cells.size(), f.columns, f.header_line);
    RangeStation s = ParseRow(f, header, line_number, cells, default_shot_id);
    const auto [it, inserted] = shot_index.emplace(s.shot, f.shots.size());
    if (inserted) f.shots.push_back(RangeShotData{s.shot, path, {}});
    f.shots[it->second].stations.push_back(std::move(s));
  }
  if (f.header_line == 0)
    throw InputError(path, 0, "", "empty file: expected a header line naming the columns");
  if (f.shots.empty()) throw InputError(path, f.header_line, "", "no data rows after the header");
  for (const RangeShotData& shot : f.shots) CheckShot(f, header, shot);
  return f;
}

std::vector<RangeShotData> ReadRangeData(const std::string& path,
                                         const std::string& default_shot_id) {
  return ReadRangeFile(path, default_shot_id).shots;
}

std::string RangeDataText(const std::vector<RangeShotData>& shots,
                          const RangeWriteOptions& options) {
  CheckForWriting(shots);
  const bool deg = options.angles_in_degrees;
  const char* unit = deg ? "_deg" : "_rad";
  bool sigma_column[kRangeChannels] = {};  // [kRangeX] for sigma_pos_m
  for (const RangeShotData& shot : shots)
    for (const RangeStation& s : shot.stations) {
      if (s.sigma[kRangeX] != 0.0) sigma_column[kRangeX] = true;
      for (int c = kRangePhi; c < kRangeChannels; ++c)
        if (s.sigma[c] != 0.0) sigma_column[c] = true;
    }

  std::string out = "# aerofit range data, format described in docs/range-data.md\n";
  out += "shot,station,t_s,x_m,y_m,z_m";
  for (const char* base : kAngleBase) out += std::string(",") + base + unit;
  if (sigma_column[kRangeX]) out += ",sigma_pos_m";
  for (int c = kRangePhi; c < kRangeChannels; ++c)
    if (sigma_column[c]) out += std::string(",sigma_") + kAngleBase[c - kRangePhi] + unit;
  out += "\n";

  const double limit_deg[] = {INFINITY, 90.0, INFINITY};
  auto angle_text = [&](double rad, double limit) {
    return FormatExact(deg ? DegreesFor(rad, limit) : rad);
  };
  for (const RangeShotData& shot : shots)
    for (const RangeStation& s : shot.stations) {
      // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on a + chain.
      out += shot.shot;
      out += ",";
      out += std::to_string(s.station);
      out += ",";
      out += FormatExact(s.t_s);
      for (int c = 0; c < kRangeChannels; ++c) {
        out += ",";
        if (!s.present[c]) continue;
        out += c < kRangePhi ? FormatExact(s.value[c])
                             : angle_text(s.value[c], limit_deg[c - kRangePhi]);
      }
      if (sigma_column[kRangeX]) {
        out += ",";
        if (s.sigma[kRangeX] != 0.0) out += FormatExact(s.sigma[kRangeX]);
      }
      for (int c = kRangePhi; c < kRangeChannels; ++c) {
        if (!sigma_column[c]) continue;
        out += ",";
        if (s.sigma[c] != 0.0) out += angle_text(s.sigma[c], INFINITY);
      }
      out += "\n";
    }
  return out;
}

void WriteRangeData(const std::string& path, const std::vector<RangeShotData>& shots,
                    const RangeWriteOptions& options) {
  WriteFileAtomically(path, RangeDataText(shots, options));
}

}  // namespace aerofit::data

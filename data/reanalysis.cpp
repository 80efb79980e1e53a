// A reanalysis on pressure levels (ERA5 in netCDF, CF conventions) as one profile at
// a site and time: aerofit/data/reanalysis.hpp. Read with Debian's libnetcdf (the C API).
#include "aerofit/data/reanalysis.hpp"

#include <netcdf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "aerofit/data/input_error.hpp"
#include "data/input_record.hpp"

namespace aerofit::data {
namespace {

/// Days from 1970-01-01 to the proleptic Gregorian date y-m-d (Howard Hinnant's
/// days_from_civil), so that no time zone or C library time function is involved.
long long DaysFromCivil(int y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const int era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return static_cast<long long>(era) * 146097 + static_cast<long long>(doe) - 719468;
}

/// "YYYY-MM-DD[ T]HH:MM[:SS[.f]]" (with `need_zone`, a trailing Z), or "YYYY-MM-DD".
bool ParseDateTime(const std::string& text, bool need_zone, double* seconds) {
  int y = 0, mo = 0, d = 0, hh = 0, mm = 0, n = 0;
  double ss = 0.0;
  const char* s = text.c_str();
  if (std::sscanf(s, "%4d-%2d-%2d%n", &y, &mo, &d, &n) != 3) return false;
  s += n;
  if (*s == 'T' || *s == ' ') {
    ++s;
    if (std::sscanf(s, "%2d:%2d%n", &hh, &mm, &n) != 2) return false;
    s += n;
    if (*s == ':') {
      ++s;
      char* end = nullptr;
      ss = std::strtod(s, &end);
      if (end == s) return false;
      s = end;
    }
  } else if (need_zone) {
    return false;
  }
  if (need_zone) {
    if (*s != 'Z') return false;
    ++s;
  }
  while (*s == ' ') ++s;
  if (*s != '\0') return false;
  if (mo < 1 || mo > 12 || d < 1 || d > 31 || hh < 0 || hh > 23 || mm < 0 || mm > 59 ||
      !(ss >= 0.0 && ss < 61.0))
    return false;
  *seconds = static_cast<double>(DaysFromCivil(y, mo, d)) * 86400.0 + hh * 3600.0 + mm * 60.0 + ss;
  return true;
}

/// The open file, closed on every path out.
class NetcdfFile {
 public:
  NetcdfFile(const std::string& path, const std::string& key) : path_(path), key_(key) {
    // An input of the run, as ReadTextFile notes its files: no output may replace it.
    NoteInputFile(path);
    const int status = nc_open(path.c_str(), NC_NOWRITE, &id_);
    if (status != NC_NOERR)
      throw InputError(path, 0, key,
                       std::string("not a readable netCDF file (") + nc_strerror(status) + ")");
  }
  ~NetcdfFile() { nc_close(id_); }
  NetcdfFile(const NetcdfFile&) = delete;
  NetcdfFile& operator=(const NetcdfFile&) = delete;

  [[noreturn]] void Fail(const std::string& variable, const std::string& message) const {
    throw InputError(path_, 0, key_.empty() ? variable : key_ + ": " + variable, message);
  }

  /// The first of `names` that is a variable of the file; fails listing them.
  int Variable(const std::vector<std::string>& names, std::string* found) const {
    for (const auto& n : names) {
      int v = 0;
      if (nc_inq_varid(id_, n.c_str(), &v) == NC_NOERR) {
        *found = n;
        return v;
      }
    }
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : " or ") + n;
    Fail(names.front(), "no variable " + list + " in the file");
  }

  std::string TextAttribute(int var, const char* name) const {
    std::size_t len = 0;
    nc_type type = 0;
    if (nc_inq_att(id_, var, name, &type, &len) != NC_NOERR || type != NC_CHAR) return "";
    std::string s(len, '\0');
    if (nc_get_att_text(id_, var, name, s.data()) != NC_NOERR) return "";
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
  }

  bool NumberAttribute(int var, const char* name, double* value) const {
    std::size_t len = 0;
    nc_type type = 0;
    if (nc_inq_att(id_, var, name, &type, &len) != NC_NOERR || len != 1 || type == NC_CHAR ||
        type == NC_STRING)
      return false;
    return nc_get_att_double(id_, var, name, value) == NC_NOERR;
  }

  /// A one-dimensional coordinate variable, whole.
  std::vector<double> Coordinate(int var, const std::string& name) const {
    int ndims = 0;
    nc_inq_varndims(id_, var, &ndims);
    if (ndims != 1) Fail(name, "a coordinate must have one dimension");
    int dim = 0;
    nc_inq_vardimid(id_, var, &dim);
    std::size_t n = 0;
    nc_inq_dimlen(id_, dim, &n);
    if (n == 0) Fail(name, "is empty");
    std::vector<double> v(n);
    if (nc_get_var_double(id_, var, v.data()) != NC_NOERR) Fail(name, "cannot be read as numbers");
    for (double x : v)
      if (!std::isfinite(x)) Fail(name, "has a value that is not a finite number");
    return v;
  }

  /// The dimension names of a variable, in order.
  std::vector<std::string> DimensionNames(int var) const {
    int ndims = 0;
    nc_inq_varndims(id_, var, &ndims);
    std::vector<int> dims(ndims);
    nc_inq_vardimid(id_, var, dims.data());
    std::vector<std::string> names;
    for (int d : dims) {
      char name[NC_MAX_NAME + 1] = {};
      nc_inq_dimname(id_, d, name);
      names.emplace_back(name);
    }
    return names;
  }

  /// var[start .. start + count) as doubles, unpacked (scale_factor, add_offset) and
  /// checked against _FillValue / missing_value.
  std::vector<double> Slab(int var, const std::string& name, const std::vector<std::size_t>& start,
                           const std::vector<std::size_t>& count) const {
    const std::size_t n =
        std::accumulate(count.begin(), count.end(), std::size_t{1}, std::multiplies<>());
    std::vector<double> v(n);
    if (nc_get_vara_double(id_, var, start.data(), count.data(), v.data()) != NC_NOERR)
      Fail(name, "cannot be read as numbers");
    double fill = 0.0, missing = 0.0, scale = 1.0, offset = 0.0;
    const bool has_fill = NumberAttribute(var, "_FillValue", &fill);
    const bool has_missing = NumberAttribute(var, "missing_value", &missing);
    NumberAttribute(var, "scale_factor", &scale);
    NumberAttribute(var, "add_offset", &offset);
    for (double& x : v) {
      if (!std::isfinite(x) || (has_fill && x == fill) || (has_missing && x == missing))
        Fail(name, "a missing value at the site and time (the profile needs every level)");
      x = x * scale + offset;
    }
    return v;
  }

 private:
  std::string path_, key_;
  int id_ = -1;
};

/// i and w with x = (1 - w) a[i] + w a[i + 1], for a monotonic a of two or more
/// values (a single value: i = 0, w = 0 when x equals it). False outside.
bool Bracket(const std::vector<double>& a, double x, std::size_t* i, double* w) {
  if (a.size() == 1) {
    *i = 0;
    *w = 0.0;
    return std::abs(x - a[0]) <= 1e-9 * std::max(1.0, std::abs(a[0]));
  }
  for (std::size_t k = 0; k + 1 < a.size(); ++k) {
    const double lo = std::min(a[k], a[k + 1]), hi = std::max(a[k], a[k + 1]);
    if (x >= lo && x <= hi) {
      *i = k;
      *w = a[k + 1] == a[k] ? 0.0 : (x - a[k]) / (a[k + 1] - a[k]);
      return true;
    }
  }
  return false;
}

/// Seconds per unit and the epoch of a CF time "UNIT since DATE".
bool CfTimeUnits(const std::string& units, double* seconds_per_unit, double* epoch_s) {
  const std::size_t since = units.find(" since ");
  if (since == std::string::npos) return false;
  const std::string unit = units.substr(0, since);
  if (unit == "seconds" || unit == "second" || unit == "s")
    *seconds_per_unit = 1.0;
  else if (unit == "minutes" || unit == "minute")
    *seconds_per_unit = 60.0;
  else if (unit == "hours" || unit == "hour" || unit == "h")
    *seconds_per_unit = 3600.0;
  else if (unit == "days" || unit == "day")
    *seconds_per_unit = 86400.0;
  else
    return false;
  std::string date = units.substr(since + 7);
  while (!date.empty() && date.back() == ' ') date.pop_back();
  if (!date.empty() && date.back() == 'Z') date.pop_back();
  return ParseDateTime(date, false, epoch_s);
}

std::string Utc(double s) {
  const long long t = static_cast<long long>(std::floor(s));
  const long long days = t >= 0 ? t / 86400 : (t - 86399) / 86400;
  const long long sec = t - days * 86400;
  // civil_from_days (Hinnant).
  const long long z = days + 719468;
  const long long era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp < 10 ? mp + 3 : mp - 9;
  const long long y = static_cast<long long>(yoe) + era * 400 + (m <= 2 ? 1 : 0);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04lld-%02u-%02uT%02lld:%02lld:%02lldZ", y, m, d, sec / 3600,
                (sec / 60) % 60, sec % 60);
  return buf;
}

}  // namespace

bool ParseUtcTime(const std::string& text, double* seconds) {
  return ParseDateTime(text, true, seconds);
}

ReanalysisProfile ReadReanalysisProfile(const std::string& path, const ReanalysisSite& site,
                                        const std::string& key) {
  const NetcdfFile nc(path, key);
  std::string time_name, level_name, lat_name, lon_name;
  const int time_var = nc.Variable({"valid_time", "time"}, &time_name);
  const int level_var = nc.Variable({"pressure_level", "level", "isobaricInhPa"}, &level_name);
  const int lat_var = nc.Variable({"latitude", "lat"}, &lat_name);
  const int lon_var = nc.Variable({"longitude", "lon"}, &lon_name);

  // Time: CF units "UNIT since DATE".
  std::vector<double> time_s = nc.Coordinate(time_var, time_name);
  double per_unit = 0.0, epoch = 0.0;
  const std::string time_units = nc.TextAttribute(time_var, "units");
  if (!CfTimeUnits(time_units, &per_unit, &epoch))
    nc.Fail(time_name, "units \"" + time_units +
                           "\" are not a CF time (\"seconds|minutes|hours|days since DATE\")");
  for (double& t : time_s) t = epoch + t * per_unit;
  // Pressure levels: hPa (ERA5) or Pa.
  std::vector<double> level_pa = nc.Coordinate(level_var, level_name);
  const std::string level_units = nc.TextAttribute(level_var, "units");
  double level_factor = 0.0;
  if (level_units == "hPa" || level_units == "millibars" || level_units == "mbar")
    level_factor = 100.0;
  else if (level_units == "Pa")
    level_factor = 1.0;
  else
    nc.Fail(level_name, "units \"" + level_units + "\" are not a pressure (hPa or Pa)");
  for (double& p : level_pa) {
    p *= level_factor;
    if (!(p > 0.0)) nc.Fail(level_name, "a pressure level that is not positive");
  }
  const std::vector<double> lat = nc.Coordinate(lat_var, lat_name);
  std::vector<double> lon = nc.Coordinate(lon_var, lon_name);

  std::size_t it = 0, ilat = 0, ilon = 0;
  double wt = 0.0, wlat = 0.0, wlon = 0.0;
  if (!Bracket(time_s, site.time_utc_s, &it, &wt))
    nc.Fail(time_name, "the time " + Utc(site.time_utc_s) + " is outside the file's analyses (" +
                           Utc(*std::min_element(time_s.begin(), time_s.end())) + " to " +
                           Utc(*std::max_element(time_s.begin(), time_s.end())) + ")");
  if (!Bracket(lat, site.latitude_deg, &ilat, &wlat))
    nc.Fail(lat_name, "the site's latitude " + std::to_string(site.latitude_deg) +
                          " deg is outside the grid");
  double site_lon = site.longitude_deg;
  if (*std::max_element(lon.begin(), lon.end()) > 180.0 && site_lon < 0.0) site_lon += 360.0;
  if (!Bracket(lon, site_lon, &ilon, &wlon))
    nc.Fail(lon_name, "the site's longitude " + std::to_string(site.longitude_deg) +
                          " deg is outside the grid");

  const std::size_t nt = time_s.size() > 1 ? 2 : 1, nlat = lat.size() > 1 ? 2 : 1,
                    nlon = lon.size() > 1 ? 2 : 1, nlev = level_pa.size();
  // One field at the site: [level], bilinear in (lat, lon), linear in time.
  auto field = [&](const std::vector<std::string>& names) {
    std::string name;
    const int var = nc.Variable(names, &name);
    const std::vector<std::string> dims = nc.DimensionNames(var);
    const std::vector<std::string> want = {
        nc.DimensionNames(time_var).front(), nc.DimensionNames(level_var).front(),
        nc.DimensionNames(lat_var).front(), nc.DimensionNames(lon_var).front()};
    if (dims != want)
      nc.Fail(name, "dimensions must be (" + want[0] + ", " + want[1] + ", " + want[2] + ", " +
                        want[3] + ")");
    const std::vector<double> v = nc.Slab(var, name, {it, 0, ilat, ilon}, {nt, nlev, nlat, nlon});
    std::vector<double> out(nlev, 0.0);
    for (std::size_t a = 0; a < nt; ++a)
      for (std::size_t b = 0; b < nlat; ++b)
        for (std::size_t c = 0; c < nlon; ++c) {
          const double w = (a ? wt : 1.0 - wt) * (b ? wlat : 1.0 - wlat) * (c ? wlon : 1.0 - wlon);
          if (w == 0.0) continue;
          for (std::size_t l = 0; l < nlev; ++l)
            out[l] += w * v[((a * nlev + l) * nlat + b) * nlon + c];
        }
    return out;
  };
  const std::vector<double> z = field({"z"}), t = field({"t"}), u = field({"u"}), v = field({"v"});

  // Bottom up: pressure decreasing.
  std::vector<std::size_t> order(nlev);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return level_pa[a] > level_pa[b]; });
  ReanalysisProfile p;
  p.time_before_utc_s = time_s[it];
  p.time_after_utc_s = time_s[nt > 1 ? it + 1 : it];
  for (std::size_t k : order) {
    if (!(t[k] > 0.0)) nc.Fail("t", "a temperature that is not positive (kelvin expected)");
    const double h_geopotential = z[k] / kStandardGravity;
    const double z_geometric =
        kGeopotentialEarthRadius * h_geopotential / (kGeopotentialEarthRadius - h_geopotential);
    const double h = z_geometric - site.origin_elevation_m;
    if (!p.altitude_m.empty() && !(h > p.altitude_m.back()))
      nc.Fail("z", "the levels' heights do not increase as their pressures fall");
    p.pressure_level_pa.push_back(level_pa[k]);
    p.geopotential_height_m.push_back(h_geopotential);
    p.altitude_m.push_back(h);
    p.temperature_k.push_back(t[k]);
    p.density_kg_m3.push_back(level_pa[k] / (kDryAirGasConstant * t[k]));
    p.speed_of_sound_m_s.push_back(std::sqrt(kDryAirGamma * kDryAirGasConstant * t[k]));
    p.east_m_s.push_back(u[k]);
    p.north_m_s.push_back(v[k]);
  }
  if (p.altitude_m.size() < 2) nc.Fail(level_name, "a profile needs at least 2 pressure levels");
  return p;
}

}  // namespace aerofit::data

#include "data/flight_case_sensors.hpp"

#include <cmath>
#include <optional>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/csv_cells.hpp"

namespace aerofit::data::flight_case_sensors {
namespace {

// More Mach nodes than this is a typing mistake.
constexpr std::size_t kMaxMachNodes = 100;

/// A `{free: BOOL, initial: X}` parameter (or a plain number: held at it). Sets
/// `free` and returns the node that holds `initial` (none when not given).
std::optional<YAML::Node> FreeOrHeld(const YamlMap& m, const std::string& key, bool* free) {
  const YAML::Node n = m.node()[key];
  if (n.IsMap()) {
    const YamlMap p = m.Map(key);
    p.CheckKeys({"free", "initial"});
    *free = p.Bool("free", false);
    if (!p.Has("initial")) return std::nullopt;
    return p.node()["initial"];
  }
  *free = false;
  return n;
}

void ReadStaticSource(const YamlMap& root, FlightCase* c) {
  const std::optional<YamlMap> m = root.OptionalMap("static_source");
  if (!m) return;
  m->CheckKeys({"k", "mach_nodes", "lag_s"});
  StaticSourceSpec& s = c->static_source;
  s.given = true;
  s.line = m->line();
  if (m->Has("mach_nodes")) {
    const NumberList nodes = m->Numbers("mach_nodes");
    if (nodes.values.size() < 2 || nodes.values.size() > kMaxMachNodes)
      m->Fail("mach_nodes",
              "a K table needs 2 to 100 Mach nodes (leave mach_nodes out for one constant K)");
    for (std::size_t i = 0; i < nodes.values.size(); ++i)
      if (nodes.values[i] < 0.0 || (i > 0 && !(nodes.values[i] > nodes.values[i - 1])))
        throw InputError(m->file(), nodes.lines[i],
                         m->KeyPath("mach_nodes") + "[" + std::to_string(i) + "]",
                         "Mach nodes are not negative and strictly increasing");
    s.mach_nodes = nodes.values;
  }
  const std::size_t n = s.mach_nodes.empty() ? 1 : s.mach_nodes.size();
  s.k_initial.assign(n, 0.0);
  if (m->Has("k")) {
    const std::optional<YAML::Node> initial = FreeOrHeld(*m, "k", &s.k_free);
    const std::optional<YamlMap> km =
        m->node()["k"].IsMap() ? std::optional<YamlMap>(m->Map("k")) : std::nullopt;
    const YamlMap& holder = km ? *km : *m;
    const std::string key = km ? "initial" : "k";
    if (initial && initial->IsSequence()) {
      const NumberList v = holder.Numbers(key);
      if (v.values.size() != n)
        holder.Fail(key, "give one K per Mach node (" + std::to_string(n) +
                             "), or one number for every node");
      s.k_initial = v.values;
    } else if (initial) {
      s.k_initial.assign(n, holder.Number(key));
    }
    for (double k : s.k_initial)
      if (!(std::fabs(k) < 1.0)) holder.Fail(key, "|K| = |dP/q_c| must be below 1");
  }
  if (m->Has("lag_s")) {
    s.lag_s = m->Number("lag_s");
    if (!(s.lag_s >= 0.0 && s.lag_s <= 10.0)) m->Fail("lag_s", "must be from 0 (no lag) to 10 s");
  }
}

void ReadSite(const YamlMap& root, FlightCase* c) {
  const std::optional<YamlMap> m = root.OptionalMap("site");
  if (!m) return;
  m->CheckKeys({"latitude_deg", "longitude_deg", "elevation_m"});
  GnssSpec& g = c->gnss;
  g.site_given = true;
  g.site_line = m->line();
  const double lat = m->Number("latitude_deg"), lon = m->Number("longitude_deg");
  if (!(std::fabs(lat) <= 90.0)) m->Fail("latitude_deg", "must be in [-90, 90] deg");
  if (!(lon >= -180.0 && lon <= 360.0)) m->Fail("longitude_deg", "must be in [-180, 360] deg");
  g.site.latitude_rad = lat * kRadPerDeg;
  g.site.longitude_rad = lon * kRadPerDeg;
  g.site.height_m = m->NumberOr("elevation_m", 0.0);
  if (!(std::fabs(g.site.height_m) < 1e5))
    m->Fail("elevation_m", "must be within 100 km of the ellipsoid");
}

void ReadGnss(const YamlMap& root, FlightCase* c) {
  const std::optional<YamlMap> m = root.OptionalMap("gnss");
  if (!m) return;
  m->CheckKeys({"min_satellites", "latency_s"});
  GnssSpec& g = c->gnss;
  g.min_satellites = m->Integer("min_satellites", 0);
  if (g.min_satellites < 0 || g.min_satellites > 100)
    m->Fail("min_satellites", "must be from 0 (keep every fix) to 100");
  if (m->Has("latency_s")) {
    const std::optional<YAML::Node> initial = FreeOrHeld(*m, "latency_s", &g.latency_free);
    if (initial) {
      const bool map = m->node()["latency_s"].IsMap();
      const YamlMap holder = map ? m->Map("latency_s") : *m;
      const std::string key = map ? "initial" : "latency_s";
      g.latency_initial_s = holder.Number(key);
      if (!(std::fabs(g.latency_initial_s) <= 10.0)) holder.Fail(key, "must be within 10 s");
    }
  }
}

}  // namespace

void ReadSensorBlocks(const YamlMap& root, FlightCase* c) {
  ReadStaticSource(root, c);
  ReadSite(root, c);
  ReadGnss(root, c);
  if (c->static_source.k_free && !c->fitted[kFlightStaticPressure])
    root.Map("static_source")
        .Fail("k", "a free K needs the static pressure fitted (p_pa or p_hpa in sigmas)");
  const bool gnss_fitted =
      c->fitted[kFlightGnssNorth] || c->fitted[kFlightGnssEast] || c->fitted[kFlightGnssDown];
  if (c->gnss.latency_free && !gnss_fitted)
    root.Map("gnss").Fail("latency_s",
                          "a free latency needs a GNSS channel fitted (gnss_n_m, gnss_e_m or "
                          "gnss_d_m in sigmas)");
  if (gnss_fitted && !c->gnss.site_given)
    root.Fail("sigmas",
              "GNSS channels are fitted but the case has no site: (site: {latitude_deg, "
              "longitude_deg, elevation_m}, the origin of the planet frame)");
}

void ConvertGnssFixes(const YamlMap& root, const FlightCase& c, FlightCaseFlight* flight) {
  FlightData& d = flight->data;
  const int lat_column = d.gnss_column[0];
  if (lat_column < 0) return;
  if (!c.gnss.site_given)
    throw InputError(d.path, d.header_line, ColumnKeyAt(d.columns, lat_column),
                     "GNSS fixes need a site: in the flight case " + root.file() +
                         " (site: {latitude_deg, longitude_deg, elevation_m}, the origin of "
                         "the planet frame)");
  // The gnss_* channels point at the fix's columns in messages.
  d.column[kFlightGnssNorth] = d.column[kFlightGnssEast] = lat_column;
  if (d.gnss_column[2] >= 0) d.column[kFlightGnssDown] = d.gnss_column[2];
  FlightCaseFlight::GnssCounts& n = flight->gnss_counts;
  const GnssFixCells* previous = nullptr;
  for (FlightDataRow& row : d.rows) {
    if (!row.gnss.present) continue;
    ++n.fixes;
    const bool stale = previous && previous->latitude_rad == row.gnss.latitude_rad &&
                       previous->longitude_rad == row.gnss.longitude_rad;
    previous = &row.gnss;
    if (stale) {
      ++n.stale;
      continue;
    }
    if (row.gnss.satellites >= 0 && row.gnss.satellites < c.gnss.min_satellites) {
      ++n.sparse;
      continue;
    }
    ++n.used;
    // Without a height the fix is converted at the origin's height: its north and
    // east are then off by (h - h_origin) / R of themselves (1.6e-4 per km), and it
    // gives no down.
    const Geodetic g{row.gnss.latitude_rad, row.gnss.longitude_rad,
                     row.gnss.has_height ? row.gnss.height_m : c.gnss.site.height_m};
    const std::array<double, 3> ned = GeodeticToNed(g, c.gnss.site);
    for (int i = 0; i < (row.gnss.has_height ? 3 : 2); ++i) {
      row.value[kFlightGnssNorth + i] = ned[static_cast<std::size_t>(i)];
      row.present[kFlightGnssNorth + i] = true;
    }
  }
}

}  // namespace aerofit::data::flight_case_sensors

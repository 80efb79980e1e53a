#include "jobs/summaries/sensor_summary.hpp"

#include <cmath>
#include <cstdio>

#include "aerofit/estimation/flight/static_source.hpp"

namespace aerofit::jobs {
namespace {

bool StaticSourceShown(const data::FlightCase& c, const estimation::ReconstructOptions& o) {
  return c.static_source.given || c.fitted[dynamics::kFlightStaticPressure] || o.static_k_free;
}

// "value ± sigma", "value (held)", or "value (1-sigma not computed)".
std::string Pm(double value, double sigma, bool free, const char* format) {
  char buf[96];
  std::snprintf(buf, sizeof buf, format, value);
  std::string t = buf;
  if (!free) return t + " (held)";
  if (std::isfinite(sigma)) {
    std::snprintf(buf, sizeof buf, " ± %.2g", sigma);
    return t + buf;
  }
  return t + " (1-sigma not computed)";
}

}  // namespace

void SetSensorEstimates(const data::FlightCase& c, const data::FlightCaseFlight* flight,
                        const estimation::FlightEstimate& fe,
                        const estimation::ReconstructOptions& o, Json* out) {
  if (StaticSourceShown(c, o)) {
    Json s = Json::Object();
    s.Set("mach_nodes", Json::Numbers(o.static_k_mach_nodes));
    s.Set("k_free", Json::Bool(o.static_k_free));
    s.Set("k", Json::Numbers(fe.static_k));
    // Null for a K held, undetermined or without covariance: never a number the data
    // could not determine.
    s.Set("k_sigma", Json::Numbers(fe.static_k_sigma));
    s.Set("lag_s", Json::Number(o.static_lag_s));
    out->Set("static_source", s);
  }
  if (flight && flight->gnss_counts.fixes > 0) {
    Json g = Json::Object();
    g.Set("fixes", Json::Integer(flight->gnss_counts.fixes));
    g.Set("used", Json::Integer(flight->gnss_counts.used));
    g.Set("dropped_stale", Json::Integer(flight->gnss_counts.stale));
    g.Set("dropped_sparse", Json::Integer(flight->gnss_counts.sparse));
    g.Set("min_satellites", Json::Integer(c.gnss.min_satellites));
    g.Set("latency_free", Json::Bool(o.gnss_latency_free));
    g.Set("latency_s", Json::Number(fe.gnss_latency_s));
    g.Set("latency_sigma_s",
          o.gnss_latency_free ? Json::Number(fe.gnss_latency_sigma_s) : Json::Null());
    out->Set("gnss", g);
  }
}

std::string SensorReportLines(const data::FlightCase& c, const data::FlightCaseFlight* flight,
                              const estimation::FlightEstimate& fe,
                              const estimation::ReconstructOptions& o) {
  std::string out;
  if (StaticSourceShown(c, o)) {
    const estimation::StaticSourceModel source{o.static_k_mach_nodes, o.static_lag_s};
    for (std::size_t k = 0; k < fe.static_k.size(); ++k)
      out += "  " + estimation::StaticSourceKName(fe.id, source, static_cast<int>(k)) + ": " +
             Pm(fe.static_k[k], k < fe.static_k_sigma.size() ? fe.static_k_sigma[k] : NAN,
                o.static_k_free, "%.5g") +
             "\n";
    if (o.static_lag_s > 0.0) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "  %s static source lag: %.4g s (held)\n", fe.id.c_str(),
                    o.static_lag_s);
      out += buf;
    }
  }
  if (flight && flight->gnss_counts.fixes > 0) {
    const auto& n = flight->gnss_counts;
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "  %s GNSS fixes: %ld, used %ld, dropped %ld stale (same position as the fix "
                  "before) and %ld with fewer than %ld satellites\n",
                  fe.id.c_str(), n.fixes, n.used, n.stale, n.sparse, c.gnss.min_satellites);
    out += buf;
    out += "  " + fe.id + " GNSS latency (s): " +
           Pm(fe.gnss_latency_s, fe.gnss_latency_sigma_s, o.gnss_latency_free, "%.4g") + "\n";
  }
  return out;
}

Json ExclusionsJson(const data::FlightCase& c, const data::FlightCaseFlight& flight) {
  Json list = Json::Array();
  for (const data::FlightCaseFlight::Exclusion& x : flight.exclusions) {
    const bool force_row = c.mode == data::FlightMode::kKinematic &&
                           x.channel >= dynamics::kFlightAx && x.channel <= dynamics::kFlightAz;
    Json e = Json::Object();
    e.Set("channel", Json::String(dynamics::kFlightChannelSiNames[x.channel]));
    e.Set("from_s", Json::Number(x.from_s));
    e.Set("to_s", Json::Number(x.to_s));
    e.Set("why", Json::String(x.why));
    e.Set("values", Json::Integer(x.rows));
    e.Set("effect", Json::String(force_row ? "force rows not fitted (the readings drive the path)"
                                           : "values not fitted"));
    list.Push(std::move(e));
  }
  return list;
}

}  // namespace aerofit::jobs

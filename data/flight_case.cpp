#include "aerofit/data/flight_case.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "aerofit/data/dispersions.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/range_data.hpp"
#include "aerofit/data/sensor_log.hpp"
#include "data/case_sections.hpp"
#include "data/echo_value.hpp"
#include "data/fit_case_sections.hpp"
#include "data/flight_case_exclusions.hpp"
#include "data/flight_case_kinematic.hpp"
#include "data/flight_case_priors.hpp"
#include "data/flight_case_sensors.hpp"
#include "data/text_file.hpp"

namespace aerofit::data {
namespace {

// Per segment, the initial state's free parameters on the manifold: 3 position, 3
// velocity, 3 attitude, 3 rates.
constexpr int kStateParametersPerSegment = 12;
// More segments than this is a typing mistake.
constexpr long kMaxSegments = 10000;
// An initial state's t0_s must be the first sample's time to this, s (relative, at
// least 1 s).
constexpr double kTimeTolerance = 1e-9;

void ReadRegularisation(const YamlMap& root, FlightCase* c) {
  const std::optional<YamlMap> m = root.OptionalMap("regularisation");
  if (!m) return;
  m->CheckKeys({"weight"});
  c->regularisation_weight = m->Number("weight");
  if (c->regularisation_weight < 0.0) m->Fail("weight", "must not be negative (0: none)");
}

void ReadBiases(const YamlMap& root, FlightCase* c) {
  const std::optional<YamlMap> m = root.OptionalMap("biases");
  if (!m) return;
  m->CheckKeys({"gyro", "accelerometer"});
  c->gyro_bias = m->Bool("gyro", false);
  c->accel_bias = m->Bool("accelerometer", false);
}

void ReadDensityScale(const YamlMap& root, FlightCase* c) {
  const std::optional<YamlMap> m = root.OptionalMap("density_scale");
  if (!m) return;
  m->CheckKeys({"free", "initial"});
  c->density_scale_free = m->Bool("free", false);
  c->density_scale_initial = m->NumberOr("initial", 1.0);
  if (!(c->density_scale_initial > 0.0))
    m->Fail("initial", "must be positive (rho = k rho_model; 1 = the model atmosphere)");
}

void ReadSegments(const YamlMap& root, FlightCase* c) {
  const std::optional<YamlMap> m = root.OptionalMap("segments");
  if (!m) return;
  m->CheckKeys({"count"});
  if (!m->Has("count")) m->Fail("count", "missing (required in the block)");
  const long n = m->Integer("count", 1);
  if (n < 1 || n > kMaxSegments)
    m->Fail("count", "must be from 1 (single shooting) to " + std::to_string(kMaxSegments));
  c->segment_count = static_cast<int>(n);
}

/// `wind_estimate:` the altitudes of the wind profile's nodes, its free components
/// (default north and east) and the optional smoothness 1-sigma.
void ReadWindEstimate(const YamlMap& root, FlightCase* c) {
  const std::optional<YamlMap> m = root.OptionalMap("wind_estimate");
  if (!m) return;
  m->CheckKeys({"altitude_m", "components", "smoothness_m_s"});
  WindEstimate& w = c->wind_estimate;
  w.given = true;
  w.line = m->line();

  const NumberList h = m->Numbers("altitude_m");  // each finite, named altitude_m[i] otherwise
  if (h.values.size() < 2)
    m->Fail("altitude_m",
            "a profile needs at least 2 nodes, got " + std::to_string(h.values.size()));
  for (std::size_t i = 1; i < h.values.size(); ++i)
    if (!(h.values[i] > h.values[i - 1]))
      throw InputError(m->file(), h.lines[i],
                       m->KeyPath("altitude_m") + "[" + std::to_string(i) + "]",
                       "must be strictly increasing: " + FormatExact(h.values[i]) + " follows " +
                           FormatExact(h.values[i - 1]));
  w.altitude_m = h.values;

  if (!m->Has("components")) {
    w.free = {true, true, false};
  } else {
    static const std::array<const char*, 3> kNames = {"north", "east", "down"};
    const std::string expected = "expected a list of components: north, east, down";
    const YAML::Node list = m->node()["components"];  // m->node() is const: nothing is inserted
    if (!list.IsSequence()) m->Fail("components", expected);
    if (list.size() == 0)
      m->Fail("components",
              "empty: name at least one of north, east, down, or leave the "
              "wind_estimate block out to hold the wind");
    std::array<std::size_t, 3> first{};
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node e = list[i];
      const int line = LineOf(e) > 0 ? LineOf(e) : m->LineOf("components");
      const std::string where = m->KeyPath("components") + "[" + std::to_string(i) + "]";
      const std::string name = e.IsScalar() ? e.Scalar() : "";
      std::size_t k = 0;
      while (k < kNames.size() && name != kNames[k]) ++k;
      if (k == kNames.size())
        throw InputError(m->file(), line, where,
                         (e.IsScalar() ? "unknown component '" + EchoValue(name) + "'"
                                       : std::string("expected a component name")) +
                             ": use north, east or down");
      if (w.free[k])
        throw InputError(m->file(), line, where,
                         std::string(kNames[k]) + " given twice (first at components[" +
                             std::to_string(first[k]) + "])");
      w.free[k] = true;
      first[k] = i;
    }
  }

  if (m->Has("smoothness_m_s")) {
    w.smoothness_m_s = m->Number("smoothness_m_s");
    if (!(w.smoothness_m_s > 0.0))
      m->Fail("smoothness_m_s",
              "must be positive (the 1-sigma of a node's second difference, m/s); leave it "
              "out for no smoothing");
  }
}

/// `start:` a strapdown start from the launch rail and the fitted window's start.
void ReadStart(const YamlMap& root, FlightCase* c) {
  const std::optional<YamlMap> m = root.OptionalMap("start");
  if (!m) return;
  m->CheckKeys({"strapdown", "fit_from_s"});
  c->fit_from_s = m->OptionalNumber("fit_from_s");
  const std::optional<YamlMap> sd = m->OptionalMap("strapdown");
  if (!sd) return;
  sd->CheckKeys({"rail", "rest_until_s", "liftoff_threshold_m_s2", "position_aiding"});
  StrapdownStart& s = c->strapdown;
  s.given = true;
  s.line = sd->line();
  if (!sd->Has("rail"))
    sd->Fail("rail", "missing (required: elevation_deg, heading_deg, length_m)");
  const YamlMap rail = sd->Map("rail");
  rail.CheckKeys({"elevation_deg", "elevation_rad", "heading_deg", "heading_rad", "length_m"});
  s.rail_elevation_rad = rail.AngleRad("elevation");
  if (!(s.rail_elevation_rad > 0.0 && s.rail_elevation_rad <= M_PI / 2 + 1e-12))
    rail.Fail(rail.Has("elevation_deg") ? "elevation_deg" : "elevation_rad",
              "must be above 0 and at most 90 deg (the rail's angle above the horizon)");
  s.rail_elevation_rad = std::min(s.rail_elevation_rad, M_PI / 2);
  s.rail_heading_rad = rail.AngleRad("heading");
  if (!rail.Has("length_m")) rail.Fail("length_m", "missing (required: the rail's length, m)");
  s.rail_length_m = rail.Number("length_m");
  if (!(s.rail_length_m > 0.0))
    rail.Fail("length_m", "must be positive (the travel until the last button leaves the rail, m)");
  s.rest_until_s = sd->OptionalNumber("rest_until_s");
  s.liftoff_threshold_m_s2 = sd->NumberOr("liftoff_threshold_m_s2", 2.0);
  if (!(s.liftoff_threshold_m_s2 > 0.0))
    sd->Fail("liftoff_threshold_m_s2",
             "must be positive (the axial specific force above g sin(elevation) at lift-off)");
  s.position_aiding = sd->Bool("position_aiding", true);
  if (root.Has("initial_state"))
    sd->Fail("rail", "give initial_state (line " + std::to_string(root.KeyLine("initial_state")) +
                         ") or start.strapdown, not both");
}

/// `sigmas:` the fitted channels, each with its default sigma in the unit its key
/// names.
void ReadSigmas(const YamlMap& root, FlightCase* c) {
  if (!root.Has("sigmas"))
    root.Fail("sigmas",
              "missing (required): name the channels to fit, each with its default sigma "
              "(e.g. p_deg_s: 0.02, x_m: 5)");
  const YamlMap m = root.Map("sigmas");
  // Unknown keys first, with the flight-data channel names' own suggestions;
  // CheckKeys then catches a repeated key.
  std::array<std::string, kFlightChannels> key_of{};
  for (const auto& entry : m.node()) {
    if (!entry.first.IsScalar()) continue;  // CheckKeys reports it
    const std::string key = entry.first.as<std::string>();
    int channel = -1;
    double to_si = 1.0;
    if (!FlightChannelFromName(key, &channel, &to_si))
      throw InputError(m.file(), m.KeyLine(key), m.KeyPath(key),
                       "not a flight-data channel: " + UnknownFlightChannelMessage(key));
  }
  m.CheckKeys(FlightChannelAllNames());
  for (const auto& entry : m.node()) {
    const std::string key = entry.first.as<std::string>();
    int channel = -1;
    double to_si = 1.0;
    FlightChannelFromName(key, &channel, &to_si);
    if (!key_of[channel].empty())
      m.Fail(key, "give " + key_of[channel] + " or " + key + ", not both (one channel, one unit)");
    key_of[channel] = key;
    const double v = m.Number(key);
    if (!(v > 0.0)) m.Fail(key, "must be positive");
    c->fitted[channel] = true;
    c->default_sigma[channel] = v * to_si;
  }
  if (m.node().size() == 0) root.Fail("sigmas", "names no channel: nothing to fit");
}

/// A bias is estimated from its sensor's channels: one of them must be fitted.
void CheckBiasesFitted(const YamlMap& root, const FlightCase& c) {
  const auto any = [&](int first) {
    return c.fitted[first] || c.fitted[first + 1] || c.fitted[first + 2];
  };
  if (c.gyro_bias && !any(kFlightP))
    root.Map("biases").Fail("gyro",
                            "a gyro bias needs a gyro channel to fit (p_deg_s, q_deg_s or "
                            "r_deg_s in sigmas)");
  if (c.accel_bias && !any(kFlightAx))
    root.Map("biases").Fail("accelerometer",
                            "an accelerometer bias needs an accelerometer channel to fit "
                            "(ax_m_s2, ay_m_s2 or az_m_s2 in sigmas)");
}

/// Whether a row is in the flight's fitted window (FlightCaseFlight::fit_from_s).
bool InWindow(const FlightCaseFlight& f, const FlightDataRow& row) {
  return !f.fit_from_s || row.t_s >= *f.fit_from_s;
}

long FittedValues(const FlightCase& c, const FlightCaseFlight& f) {
  long n = 0;
  for (const FlightDataRow& row : f.data.rows)
    for (int ch = 0; ch < kFlightChannels; ++ch)
      n += InWindow(f, row) && c.fitted[ch] && row.present[ch];
  return n;
}

/// The first row of the fitted window (it has one: checked when read).
const FlightDataRow& FirstFittedRow(const FlightCaseFlight& f) {
  for (const FlightDataRow& row : f.data.rows)
    if (InWindow(f, row)) return row;
  return f.data.rows.front();
}

/// A strapdown start integrates the gyros and accelerometers: the flight's file
/// must have all six, fitted or not.
void CheckStrapdownChannels(const YamlMap& item, const FlightCaseFlight& f) {
  static const std::array<std::pair<int, const char*>, 6> kImu = {{{kFlightP, "p"},
                                                                   {kFlightQ, "q"},
                                                                   {kFlightR, "r"},
                                                                   {kFlightAx, "ax"},
                                                                   {kFlightAy, "ay"},
                                                                   {kFlightAz, "az"}}};
  for (const auto& [ch, name] : kImu)
    if (f.data.Count(ch) == 0)
      item.Fail("data", "flight " + f.id + ": the strapdown start (start.strapdown) needs the " +
                            "gyros and accelerometers, but " + f.data_path + " has " +
                            (f.data.column[ch] < 0 ? "no column" : "no value") + " of " + name);
}

/// An IMU scale factor or free time offset is estimated from its sensor's channels.
void CheckImuFitted(const YamlMap& root, const FlightCase& c) {
  const auto any = [&](int first) {
    return c.fitted[first] || c.fitted[first + 1] || c.fitted[first + 2];
  };
  const char* const kGyro = "needs a gyro channel to fit (p_deg_s, q_deg_s or r_deg_s in sigmas)";
  const char* const kAccel =
      "needs an accelerometer channel to fit (ax_m_s2, ay_m_s2 or az_m_s2 in sigmas)";
  if (!c.imu.given) return;
  const YamlMap imu = root.Map("imu");
  if (c.imu.gyro_scale && !any(kFlightP))
    imu.Map("scale_factors").Fail("gyro", std::string("a gyro scale factor ") + kGyro);
  if (c.imu.accel_scale && !any(kFlightAx))
    imu.Map("scale_factors")
        .Fail("accelerometer", std::string("an accelerometer scale factor ") + kAccel);
  if (c.imu.gyro_time_offset.free && !any(kFlightP))
    imu.Map("time_offset").Fail("gyro", std::string("a free gyro time offset ") + kGyro);
  if (c.imu.accel_time_offset.free && !any(kFlightAx))
    imu.Map("time_offset")
        .Fail("accelerometer", std::string("a free accelerometer time offset ") + kAccel);
}

/// An `initial_state:` block (of the case or of a flight), as a simulate case's.
/// Returns its t0_s if it gives one.
dynamics::QuaternionState<double> ReadInitialGuess(const YamlMap& m, const FlightCase& c,
                                                   std::optional<double>* t0_s) {
  CaseFile holder;                   // ReadInitialState fills a simulate case's fields
  holder.model.wind = c.model.wind;  // an airspeed_m_s is the speed against it
  case_sections::ReadInitialState(m, &holder);
  *t0_s = m.Has("t0_s") ? std::optional<double>(holder.t0_s) : std::nullopt;
  return holder.initial_state;
}

/// An initial state given with t0_s must be at the flight's first sample.
void CheckInitialTime(const YamlMap& m, const std::optional<double>& t0_s,
                      const FlightCaseFlight& flight) {
  if (!t0_s) return;
  const FlightDataRow& row = FirstFittedRow(flight);
  const double first = row.t_s;
  if (std::fabs(*t0_s - first) > kTimeTolerance * std::max(1.0, std::fabs(first)))
    m.Fail("t0_s", "the initial state is at the first sample of flight " + flight.id +
                       (flight.fit_from_s ? " in its fitted window (fit_from_s)" : "") +
                       ", t = " + FormatExact(first) + " s (" + flight.data_path + " line " +
                       std::to_string(row.line) + "); give " + FormatExact(first) +
                       " or leave t0_s out");
}

/// Every present value of a fitted channel gets its sigma: the row's, or the case's
/// default.
void ResolveSigmas(const FlightCase& c, FlightData* data) {
  for (FlightDataRow& row : data->rows)
    for (int ch = 0; ch < kFlightChannels; ++ch)
      if (c.fitted[ch] && row.present[ch] && !(row.sigma[ch] > 0.0))
        row.sigma[ch] = c.default_sigma[ch];
}

void ReadFlights(const YamlMap& root, FlightCase* c) {
  if (!root.Has("flights")) root.Fail("flights", "missing (required)");
  const YAML::Node list = root.node()["flights"];
  if (!list.IsSequence() || list.size() == 0)
    root.Fail("flights", "expected a list of flights (- id: NAME, data: FILE.csv), at least one");
  const YamlMap sigmas = root.Map("sigmas");
  std::map<std::string, int> id_lines;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlMap item(root.file(), list[i], "flights[" + std::to_string(i) + "]",
                       root.LineOf("flights"));
    item.CheckKeys({"id", "data", "sensors", "window_s", "initial_state", "fit_from_s", "exclude"});
    FlightCaseFlight flight;
    flight.line = item.line();
    flight.id = item.String("id");
    if (!IsValidShotId(flight.id))
      item.Fail("id", "use letters, digits, '_', '-' and '.' only (it names output files)");
    case_sections::CheckNameLength(item, "id", flight.id);
    const auto [it, inserted] = id_lines.emplace(flight.id, item.KeyLine("id"));
    if (!inserted) item.Fail("id", "repeated (first at line " + std::to_string(it->second) + ")");
    if (item.Has("data") == item.Has("sensors"))
      item.Fail("data", "give either data (a flight-data CSV) or sensors (the log's files)");
    double from_s = -INFINITY, to_s = INFINITY;
    if (item.Has("window_s")) {
      const YamlMap w = item.Map("window_s");
      w.CheckKeys({"from", "to"});
      from_s = w.NumberOr("from", -INFINITY);
      to_s = w.NumberOr("to", INFINITY);
      if (!(to_s > from_s)) w.Fail("to", "must be later than from");
      flight.window_from_s = from_s;
      flight.window_to_s = to_s;
    }
    if (item.Has("sensors")) {
      // A log as recorded (aerofit/data/sensor_log.hpp): its files merged into one table.
      flight.data = ReadSensorLog(item, "sensors", from_s, to_s, &flight.log_files);
      for (const SensorLogStats& st : flight.log_files)
        flight.data_path += (flight.data_path.empty() ? "" : ", ") + st.path;
    } else {
      flight.data_path = ResolveRelativeTo(root.file(), item.String("data"));
      flight.data = ReadFlightData(flight.data_path);
      if (item.Has("window_s")) {
        std::erase_if(flight.data.rows,
                      [&](const FlightDataRow& r) { return r.t_s < from_s || r.t_s > to_s; });
        if (flight.data.rows.empty())
          item.Fail("window_s",
                    "flight " + flight.id + ": no row of " + flight.data_path + " in the window");
      }
    }
    flight_case_sensors::ConvertGnssFixes(root, *c, &flight);

    for (int ch = 0; ch < kFlightChannels; ++ch) {
      if (!c->fitted[ch] || flight.data.Count(ch) > 0) continue;
      std::string key;
      for (const auto& entry : sigmas.node()) {
        int k = -1;
        double to_si = 1.0;
        const std::string name = entry.first.as<std::string>();
        if (FlightChannelFromName(name, &k, &to_si) && k == ch) key = name;
      }
      item.Fail("data", "flight " + flight.id + ": the fitted channel " + key + " (sigmas." + key +
                            ", line " + std::to_string(sigmas.KeyLine(key)) + ") has " +
                            (flight.data.column[ch] < 0 ? "no column" : "no value") + " in " +
                            flight.data_path + "; fit only the channels the flight measures");
    }
    ResolveSigmas(*c, &flight.data);
    flight_case_exclusions::ReadExclusions(item, *c, &flight);
    if (c->strapdown.given) CheckStrapdownChannels(item, flight);
    flight.fit_from_s = item.Has("fit_from_s") ? item.OptionalNumber("fit_from_s") : c->fit_from_s;
    if (flight.fit_from_s && !(flight.data.rows.back().t_s >= *flight.fit_from_s))
      (item.Has("fit_from_s") ? item : root.Map("start"))
          .Fail("fit_from_s",
                "flight " + flight.id + ": " + FormatExact(*flight.fit_from_s) +
                    " s is after its last row (t = " + FormatExact(flight.data.rows.back().t_s) +
                    " s, " + flight.data_path + "): nothing would be fitted");

    const long values = FittedValues(*c, flight);
    const long state_parameters = static_cast<long>(kStateParametersPerSegment) * c->segment_count;
    if (values <= state_parameters)
      item.Fail("id", "flight " + flight.id + " has " + std::to_string(values) +
                          " values of the fitted channels, but its " +
                          std::to_string(c->segment_count) + " segment" +
                          (c->segment_count == 1 ? "" : "s") + " alone have " +
                          std::to_string(state_parameters) +
                          " free state parameters (12 each); it needs more values than that");

    if (item.Has("initial_state") && c->strapdown.given)
      item.Fail("initial_state", "give initial_state or start.strapdown (line " +
                                     std::to_string(c->strapdown.line) + "), not both");
    if (item.Has("initial_state")) {
      const YamlMap m = item.Map("initial_state");
      std::optional<double> t0_s;
      flight.initial_state = ReadInitialGuess(m, *c, &t0_s);
      case_sections::CheckStartInsideAtmosphere(m, c->model.atmosphere, *flight.initial_state);
      CheckInitialTime(m, t0_s, flight);
    } else if (c->initial_state) {
      const YamlMap m = root.Map("initial_state");
      std::optional<double> t0_s;
      ReadInitialGuess(m, *c, &t0_s);
      CheckInitialTime(m, t0_s, flight);
      flight.initial_state = c->initial_state;
    }
    c->flights.push_back(std::move(flight));
  }
}

// More fitted values than parameters, over the whole reconstruction.
void CheckDegreesOfFreedom(const YamlMap& root, const FlightCase& c) {
  long values = 0;
  for (const FlightCaseFlight& f : c.flights) values += FittedValues(c, f);
  const long parameters = FlightCaseParameterCount(c);
  if (values <= parameters)
    root.Fail(root.Has("free") ? "free" : "flights",
              "the reconstruction has " + std::to_string(parameters) +
                  " parameters (free coefficient terms, biases, IMU scale factors and time "
                  "offsets, density scale, free wind "
                  "nodes and 12 per segment of each flight) but the flights hold only " +
                  std::to_string(values) +
                  " values of the fitted channels; it needs more values than parameters");
}

}  // namespace

long FlightCaseParameterCount(const FlightCase& c) {
  long n = 0;
  for (const FreeCoefficientSpec& f : c.free) n += static_cast<long>(f.terms.size());
  n += c.gyro_bias ? 3 : 0;
  n += c.accel_bias ? 3 : 0;
  n += c.density_scale_free ? 1 : 0;
  const long imu = 3 * (static_cast<long>(c.imu.gyro_scale) + c.imu.accel_scale) +
                   c.imu.gyro_time_offset.free + c.imu.accel_time_offset.free;
  n += imu * static_cast<long>(c.flights.size());
  // The static-source K and the GNSS latency, per flight when free.
  const long sensors =
      (c.static_source.k_free ? static_cast<long>(c.static_source.k_initial.size()) : 0) +
      (c.gnss.latency_free ? 1 : 0);
  n += sensors * static_cast<long>(c.flights.size());
  if (c.wind_estimate.given) {
    const long components = static_cast<long>(c.wind_estimate.free[0]) + c.wind_estimate.free[1] +
                            c.wind_estimate.free[2];
    n += components * static_cast<long>(c.wind_estimate.altitude_m.size()) *
         static_cast<long>(c.flights.size());
  }
  n += static_cast<long>(kStateParametersPerSegment) * c.segment_count *
       static_cast<long>(c.flights.size());
  for (const ParameterPriorSpec& p : c.priors) n -= p.held ? 1 : 0;  // fixed, not fitted
  return n;
}

FlightCase ReadFlightCase(const std::string& path) {
  const YamlMap root(path, LoadYamlFile(path), "", 1);
  case_sections::CheckCaseKind(root, case_sections::CaseKind::kFlight);
  root.CheckKeys({"name",
                  "description",
                  "vehicle",
                  "environment",
                  "aero",
                  "free",
                  "tie_yaw_to_pitch",
                  "regularisation",
                  "biases",
                  "density_scale",
                  "segments",
                  "wind_estimate",
                  "imu",
                  "sigmas",
                  "initial_state",
                  "start",
                  "settings",
                  "flights",
                  "priors",
                  "dispersions",
                  "static_source",
                  "site",
                  "gnss",
                  "mode",
                  "kinematic",
                  "motor"});
  FlightCase c;
  c.path = path;
  case_sections::ReadNameAndDescription(root, &c.name, &c.description);

  const YamlMap vehicle = root.Map("vehicle");
  case_sections::ReadVehicle(vehicle, &c.model);
  case_sections::ReadEnvironment(root.Map("environment"), &c.model);
  case_sections::ReadCaseAeroDatabase(root, vehicle, path, &c.model, &c.aero_database_path,
                                      &c.aero_metadata);

  c.tie_yaw_to_pitch = root.Bool("tie_yaw_to_pitch", false);
  c.free = fit_case_sections::ReadFreeList(root, {c.aero_database_path, c.tie_yaw_to_pitch, true},
                                           &c.model.aero);
  ReadRegularisation(root, &c);
  ReadBiases(root, &c);
  ReadDensityScale(root, &c);
  ReadSegments(root, &c);
  ReadWindEstimate(root, &c);
  ReadStart(root, &c);
  ReadSigmas(root, &c);
  CheckBiasesFitted(root, c);
  ReadFlightCasePriors(root, &c);
  c.imu = ReadImuSpec(root, c.model.r_cm_m);
  CheckImuFitted(root, c);
  flight_case_sensors::ReadSensorBlocks(root, &c);
  if (root.Has("initial_state")) {
    std::optional<double> t0_s;
    c.initial_state = ReadInitialGuess(root.Map("initial_state"), c, &t0_s);
    case_sections::CheckStartInsideAtmosphere(root.Map("initial_state"), c.model.atmosphere,
                                              *c.initial_state);
  }
  const std::optional<YamlMap> settings = root.OptionalMap("settings");
  fit_case_sections::ReadFitSettings(
      settings ? *settings : YamlMap(path, YAML::Node(), "settings", 0), &c.settings);
  std::string error;
  if (!c.model.IsValid(&error)) throw InputError(path, 0, "", error);  // a safety net
  ReadFlights(root, &c);
  flight_case_kinematic::ReadKinematicMode(root, &c);
  CheckDegreesOfFreedom(root, c);
  c.dispersions = ReadDispersions(root);
  return c;
}

}  // namespace aerofit::data

#include "aerofit/data/motor.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/dynamics/vehicle_model.hpp"
#include "data/csv_table.hpp"
#include "data/text_file.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data {

void ReadRaspEngine(const std::string& path, std::vector<double>* time_s,
                    std::vector<double>* thrust_n, double* propellant_mass_kg) {
  // RASP: ';' comments; a header "name diameter_mm length_mm delays propellant_kg
  // total_kg maker"; then "time thrust" rows, the last with thrust 0.
  std::istringstream in(ReadTextFile(path));
  time_s->clear();
  thrust_n->clear();
  std::string line;
  bool header = false;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::size_t c = line.find(';');
    if (c != std::string::npos) line.erase(c);
    std::istringstream ls(line);
    std::vector<std::string> words;
    for (std::string w; ls >> w;) words.push_back(w);
    if (words.empty()) continue;
    if (!header) {
      if (words.size() < 7)
        throw InputError(path, n, "header",
                         "a RASP header has 7 fields: name diameter_mm length_mm delays "
                         "propellant_kg total_kg manufacturer");
      double total_kg = 0;
      try {
        *propellant_mass_kg = std::stod(words[4]);
      } catch (const std::exception&) {
        throw InputError(path, n, "propellant_kg", "'" + words[4] + "' is not a number");
      }
      try {
        total_kg = std::stod(words[5]);
      } catch (const std::exception&) {
        throw InputError(path, n, "total_kg", "'" + words[5] + "' is not a number");
      }
      if (!(*propellant_mass_kg > 0) || !std::isfinite(*propellant_mass_kg))
        throw InputError(path, n, "propellant_kg", "must be positive");
      // The loaded motor weighs its propellant and its case: a total below the
      // propellant does not add up.
      if (!(total_kg >= *propellant_mass_kg) || !std::isfinite(total_kg))
        throw InputError(path, n, "total_kg",
                         words[5] + " kg is less than the propellant's " + words[4] +
                             " kg: the masses do not add up (total = propellant + case)");
      header = true;
      continue;
    }
    if (words.size() != 2) throw InputError(path, n, "", "a thrust row is 'time_s thrust_n'");
    double t = 0, f = 0;
    try {
      std::size_t a = 0, b = 0;
      t = std::stod(words[0], &a);
      f = std::stod(words[1], &b);
      if (a != words[0].size() || b != words[1].size()) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw InputError(path, n, "", "'" + line + "' is not two numbers");
    }
    if (!std::isfinite(t) || !std::isfinite(f) || f < 0)
      throw InputError(path, n, "thrust", "must be finite and >= 0");
    if (t < 0) throw InputError(path, n, "time", "must be >= 0 (from ignition)");
    if (!time_s->empty() && !(t > time_s->back()))
      throw InputError(path, n, "time", "times must increase strictly");
    time_s->push_back(t);
    thrust_n->push_back(f);
  }
  if (!header) throw InputError(path, 0, "", "no RASP header (name diameter length ...)");
}

namespace {

// `tanks:` or `propellant_centre_m:` (not both): where the propellant is.
void ReadPropellantPlace(const YamlMap& b, MotorSpec* m) {
  if (b.Has("tanks") && b.Has("propellant_centre_m"))
    b.Fail("propellant_centre_m",
           "give tanks (a liquid) or propellant_centre_m (a grain), not both");
  if (const std::optional<YamlMap> g = b.OptionalMap("propellant_centre_m")) {
    g->CheckKeys({"xi_m"});
    m->grain_given = true;
    m->grain_xi_m = g->Number("xi_m");
  }
  if (!b.Has("tanks")) return;
  const YAML::Node list = b.node()["tanks"];
  if (!list.IsSequence() || list.size() == 0)
    b.Fail("tanks", "expected a list of tanks (- {xi_m: X, mass_kg: M, flow_kg_s: F})");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlMap t(b.file(), list[i], b.KeyPath("tanks") + "[" + std::to_string(i) + "]",
                    b.LineOf("tanks"));
    t.CheckKeys({"xi_m", "mass_kg", "flow_kg_s"});
    MotorSpec::Tank tank{t.Number("xi_m"), t.Number("mass_kg"), t.Number("flow_kg_s")};
    if (!(tank.mass_kg > 0)) t.Fail("mass_kg", "must be positive");
    if (!(tank.flow_kg_s > 0)) t.Fail("flow_kg_s", "must be positive");
    m->tanks.push_back(tank);
  }
}

// The tanks against the rest of the block: their masses add up to the propellant's,
// each drains within the thrust table, and they burn at constant flows.
void CheckTanks(const YamlMap& b, MotorSpec* m) {
  if (m->tanks.empty()) return;
  double sum = 0;
  for (const MotorSpec::Tank& t : m->tanks) sum += t.mass_kg;
  if (std::abs(sum - m->propellant_mass_kg) > 1e-6 * m->propellant_mass_kg)
    b.Fail("tanks", "their masses add up to " + FormatExact(sum) +
                        " kg, but propellant_mass_kg is " + FormatExact(m->propellant_mass_kg) +
                        " kg: the masses do not add up");
  const double span = m->time_s.back() - m->time_s.front();
  for (std::size_t i = 0; i < m->tanks.size(); ++i) {
    const double drain = m->tanks[i].mass_kg / m->tanks[i].flow_kg_s;
    if (drain > span * (1 + 1e-12))
      b.Fail("tanks", "tank " + std::to_string(i + 1) + " drains in " + FormatExact(drain) +
                          " s, longer than the thrust table's " + FormatExact(span) +
                          " s: the table must cover the burn");
  }
  if (b.Has("burn") && b.String("burn") != "constant_flow")
    b.Fail("burn", "tanks drain at their constant flows: burn is constant_flow (or leave it out)");
  m->constant_flow = true;
}

// The grain's own inertia, the nozzle and the thrust's misalignment (the 6-DOF
// mode's: the kinematic mode reads the thrust off the accelerometers).
void ReadThrustLine(const YamlMap& b, MotorSpec* m) {
  if (const std::optional<YamlMap> i = b.OptionalMap("propellant_inertia_kg_m2")) {
    if (!m->grain_given)
      b.Fail("propellant_inertia_kg_m2",
             "a grain's own inertia needs its place (propellant_centre_m); tanks are point "
             "masses");
    i->CheckKeys({"ixx", "iyy"});
    m->propellant_ixx_kg_m2 = i->NumberOr("ixx", 0.0);
    m->propellant_iyy_kg_m2 = i->NumberOr("iyy", 0.0);
    if (!(m->propellant_ixx_kg_m2 >= 0) || !std::isfinite(m->propellant_ixx_kg_m2))
      i->Fail("ixx", "must be >= 0 and finite");
    if (!(m->propellant_iyy_kg_m2 >= 0) || !std::isfinite(m->propellant_iyy_kg_m2))
      i->Fail("iyy", "must be >= 0 and finite");
  }
  if (b.Has("nozzle_xi_m")) {
    m->nozzle_given = true;
    m->nozzle_xi_m = b.Number("nozzle_xi_m");
    if (!std::isfinite(m->nozzle_xi_m)) b.Fail("nozzle_xi_m", "must be finite");
  }
  if (const std::optional<YamlMap> a = b.OptionalMap("misalignment_deg")) {
    a->CheckKeys({"pitch", "yaw"});
    m->misalignment_pitch_deg = a->NumberOr("pitch", 0.0);
    m->misalignment_yaw_deg = a->NumberOr("yaw", 0.0);
    for (const char* k : {"pitch", "yaw"}) {
      const double v =
          std::string(k) == "pitch" ? m->misalignment_pitch_deg : m->misalignment_yaw_deg;
      if (!(std::abs(v) <= 10.0))
        a->Fail(k, "must be within 10 deg of body x (a misalignment, not a vectored nozzle)");
    }
    if (!m->nozzle_given)
      b.Fail("misalignment_deg",
             "a misaligned thrust's moment needs where it acts: give nozzle_xi_m");
  }
}

}  // namespace

MotorSpec ReadMotorSpec(const YamlMap& root, const std::string& case_path) {
  MotorSpec m;
  const std::optional<YamlMap> block = root.OptionalMap("motor");
  if (!block) return m;
  const YamlMap& b = *block;
  b.CheckKeys({"thrust", "propellant_mass_kg", "burn", "burn_time_s", "ignition_s", "thrust_scale",
               "power_on_c_a", "thrust_sigma_fraction", "tanks", "propellant_centre_m",
               "propellant_inertia_kg_m2", "nozzle_xi_m", "misalignment_deg"});
  m.given = true;
  m.line = root.KeyLine("motor");
  const YamlMap thrust = b.Map("thrust");
  thrust.CheckKeys({"file", "time_column", "thrust_column"});
  m.thrust_path = ResolveRelativeTo(case_path, thrust.String("file"));
  double eng_propellant = 0;
  const bool eng =
      m.thrust_path.size() > 4 && m.thrust_path.substr(m.thrust_path.size() - 4) == ".eng";
  if (eng) {
    ReadRaspEngine(m.thrust_path, &m.time_s, &m.thrust_n, &eng_propellant);
  } else {
    const std::string tc = thrust.OptionalString("time_column").value_or("t_s");
    const std::string fc = thrust.OptionalString("thrust_column").value_or("thrust_n");
    CsvOptions o;
    o.numeric_columns = {tc, fc};
    const CsvTable t = ReadCsvTable(m.thrust_path, o);
    const int it = t.Find(tc), ifc = t.Find(fc);
    for (const CsvRow& r : t.rows) {
      const double time = r.cells[static_cast<std::size_t>(it)];
      const double f = r.cells[static_cast<std::size_t>(ifc)];
      if (f < 0) throw InputError(m.thrust_path, r.line, t.ColumnKey(ifc), "thrust must be >= 0");
      if (time < 0)
        throw InputError(m.thrust_path, r.line, t.ColumnKey(it),
                         "time must be >= 0 (from the table's own zero; the case's ignition_s "
                         "places that zero on the log's clock)");
      if (!m.time_s.empty() && !(time > m.time_s.back()))
        throw InputError(m.thrust_path, r.line, t.ColumnKey(it), "times must increase strictly");
      m.time_s.push_back(time);
      m.thrust_n.push_back(f);
    }
  }
  if (m.time_s.size() < 2)
    throw InputError(m.thrust_path, 0, "", "a thrust table needs at least 2 rows");
  ReadPropellantPlace(b, &m);
  if (b.Has("propellant_mass_kg")) {
    m.propellant_mass_kg = b.Number("propellant_mass_kg");
  } else if (!m.tanks.empty()) {
    for (const MotorSpec::Tank& t : m.tanks) m.propellant_mass_kg += t.mass_kg;
  } else if (eng) {
    m.propellant_mass_kg = eng_propellant;
  } else {
    b.Fail("propellant_mass_kg", "missing (required with a CSV thrust table)");
  }
  if (!(m.propellant_mass_kg > 0) || !std::isfinite(m.propellant_mass_kg))
    b.Fail("propellant_mass_kg", "must be positive and finite");
  if (b.Has("burn_time_s")) {
    m.burn_time_s = b.Number("burn_time_s");
    const double span = m.time_s.back() - m.time_s.front();
    if (!(m.burn_time_s > 0))
      b.Fail("burn_time_s", "must be positive (the time the tanks take to empty)");
    if (m.burn_time_s > span * (1 + 1e-12))
      b.Fail("burn_time_s", "is longer than the thrust table (" + FormatExact(span) + " s in " +
                                m.thrust_path + "): the table must cover the burn");
  }
  if (b.Has("thrust_sigma_fraction")) {
    m.thrust_sigma_fraction = b.Number("thrust_sigma_fraction");
    if (!(m.thrust_sigma_fraction >= 0 && m.thrust_sigma_fraction < 1))
      b.Fail("thrust_sigma_fraction", "must be in [0, 1): the table's 1-sigma over its thrust");
  }
  CheckTanks(b, &m);
  if (b.Has("burn")) {
    const std::string burn = b.String("burn");
    if (burn == "constant_flow")
      m.constant_flow = true;
    else if (burn != "impulse")
      b.Fail("burn", "'" + burn +
                         "': impulse (the propellant burns as the impulse is delivered) "
                         "or constant_flow");
  }
  auto free_or_held = [&](const char* key, double* initial, bool* free_) {
    if (!b.Has(key)) return;
    const YamlMap k = b.Map(key);
    k.CheckKeys({"free", "initial"});
    *free_ = k.Bool("free", false);
    *initial = k.NumberOr("initial", *initial);
    if (!std::isfinite(*initial)) k.Fail("initial", "must be finite");
  };
  free_or_held("ignition_s", &m.ignition_initial_s, &m.ignition_free);
  free_or_held("thrust_scale", &m.thrust_scale_initial, &m.thrust_scale_free);
  if (!(m.thrust_scale_initial > 0)) b.Fail("thrust_scale", "its initial value must be positive");
  free_or_held("power_on_c_a", &m.power_on_c_a_initial, &m.power_on_c_a_free);
  ReadThrustLine(b, &m);
  return m;
}

void FlyMotorHeld(const YamlMap& root, const MotorSpec& spec, const std::string& free_why,
                  dynamics::VehicleModel<double>* model) {
  if (!spec.given) return;
  const YamlMap b = root.Map("motor");
  for (const char* key : {"ignition_s", "thrust_scale"})
    if (b.Has(key) && b.Map(key).Bool("free", false)) b.Map(key).Fail("free", free_why);
  if (b.Has("power_on_c_a"))
    b.Fail("power_on_c_a",
           "a power-on C_A offset is the kinematic mode's; the forward model flies the "
           "database's C_A while the motor burns");
  if (b.Has("thrust_sigma_fraction"))
    b.Fail("thrust_sigma_fraction",
           "the thrust table's sigma weights the kinematic mode's force rows; the forward "
           "model has none");
  model->motor = std::make_shared<const dynamics::Motor>(MotorOf(spec));
  model->ignition_s = spec.ignition_initial_s;
  model->thrust_scale = spec.thrust_scale_initial;
}

dynamics::Motor MotorOf(const MotorSpec& spec) {
  dynamics::Motor m;
  m.time_s = spec.time_s;
  m.thrust_n = spec.thrust_n;
  m.propellant_mass_kg = spec.propellant_mass_kg;
  m.constant_flow = spec.constant_flow;
  m.burn_time_s = spec.burn_time_s;
  m.thrust_sigma_fraction = spec.thrust_sigma_fraction;
  for (const MotorSpec::Tank& t : spec.tanks) m.tanks.push_back({t.xi_m, t.mass_kg, t.flow_kg_s});
  if (spec.grain_given) m.grain_x_m = spec.grain_xi_m;
  m.propellant_ixx_full_kg_m2 = spec.propellant_ixx_kg_m2;
  m.propellant_iyy_full_kg_m2 = spec.propellant_iyy_kg_m2;
  if (spec.nozzle_given) m.nozzle_x_m = spec.nozzle_xi_m;
  m.misalignment_pitch_rad = spec.misalignment_pitch_deg * kRadPerDeg;
  m.misalignment_yaw_rad = spec.misalignment_yaw_deg * kRadPerDeg;
  m.Prepare();
  return m;
}

}  // namespace aerofit::data

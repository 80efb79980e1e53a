// The shots of a fit case (`shots:`): their data files, their conditions, and the
// checks that tie the two together (every row belongs to a shot, every shot has
// enough rows, every measured value has a sigma).
#include <algorithm>
#include <map>
#include <optional>

#include "aerofit/data/input_error.hpp"
#include "data/case_sections.hpp"
#include "data/echo_value.hpp"
#include "data/fit_case_sections.hpp"
#include "data/text_file.hpp"

namespace aerofit::data::fit_case_sections {
namespace {

// What a shot must hold at least: its initial state alone has 12 free parameters
// (3 position, 3 velocity, 3 attitude on the quaternion manifold, 3 rates), so it
// needs more measured values than that, and three stations to see a rate.
constexpr int kMinStations = 3;
constexpr int kMinMeasuredValues = 13;

struct ShotEntry {
  YamlMap item;
  std::string id;
  std::string data_path;
};

void ApplyConditions(const YamlMap& m, const FitCase& c, dynamics::VehicleModel<double>* model) {
  m.CheckKeys({"rho_kg_m3", "speed_of_sound_m_s", "mass_kg", "ixx_kg_m2", "iyy_kg_m2", "izz_kg_m2",
               "ixy_kg_m2", "ixz_kg_m2", "iyz_kg_m2", "centre_of_mass_m"});
  auto positive = [&](const char* key) {
    const double v = m.Number(key);
    if (!(v > 0.0)) m.Fail(key, "must be positive");
    return v;
  };
  if (m.Has("rho_kg_m3") || m.Has("speed_of_sound_m_s")) {
    for (const char* key : {"rho_kg_m3", "speed_of_sound_m_s"})
      if (!m.Has(key))
        m.Fail(key,
               "missing: give rho_kg_m3 and speed_of_sound_m_s together (the shot's atmosphere "
               "is then constant)");
    const double rho = positive("rho_kg_m3");
    model->atmosphere = dynamics::Atmosphere::Constant(rho, positive("speed_of_sound_m_s"));
  }
  dynamics::MassProperties p = model->body.properties;
  bool mass_changed = false;
  auto number = [&](const char* key, double* value) {
    if (!m.Has(key)) return;
    *value = m.Number(key);
    mass_changed = true;
  };
  if (m.Has("mass_kg")) p.mass_kg = positive("mass_kg"), mass_changed = true;
  number("ixx_kg_m2", &p.ixx_kg_m2);
  number("iyy_kg_m2", &p.iyy_kg_m2);
  number("izz_kg_m2", &p.izz_kg_m2);
  number("ixy_kg_m2", &p.ixy_kg_m2);
  number("ixz_kg_m2", &p.ixz_kg_m2);
  number("iyz_kg_m2", &p.iyz_kg_m2);
  if (mass_changed) {
    case_sections::CheckInertia(m, p,
                                "the case's vehicle with this shot's ixx_kg_m2 ... iyz_kg_m2");
    model->body = dynamics::RigidBody(p);
  }
  if (m.Has("centre_of_mass_m")) {
    if (model->aero.static_model != dynamics::StaticModel::kAxisymmetric)
      m.Fail("centre_of_mass_m",
             "the aero database " + c.aero_database_path +
                 " is body_axes: its coefficients are about one centre of mass, which a shot "
                 "cannot move (an axisymmetric database can: its static coefficients are about "
                 "the model origin)");
    const YamlMap cm = m.Map("centre_of_mass_m");
    cm.CheckKeys({"xi_m", "eta_m", "zeta_m"});
    model->r_cm_m = {cm.Number("xi_m"), cm.Number("eta_m"), cm.Number("zeta_m")};
  }
}

/// Every present value's sigma from its row, or the case's default (an error naming
/// the missing default when there is none); values not present get 0.
void ResolveSigmas(const YamlMap& root, const FitCase& c, RangeShotData* data) {
  // Channel -> index into default_sigma, and the sigma key and row column it needs.
  const int group[kRangeChannels] = {0, 0, 0, 1, 2, 3};
  const char* const key[4] = {"position_m", "phi_deg", "theta_deg", "psi_deg"};
  const char* const column[4] = {"sigma_pos_m", "sigma_phi_deg", "sigma_theta_deg",
                                 "sigma_psi_deg"};
  const char* const accepted[4] = {"position_m", "phi_deg or phi_rad", "theta_deg or theta_rad",
                                   "psi_deg or psi_rad"};
  for (RangeStation& s : data->stations)
    for (int ch = 0; ch < kRangeChannels; ++ch) {
      if (!s.present[ch]) {
        s.sigma[ch] = 0.0;
        continue;
      }
      if (s.sigma[ch] > 0.0) continue;
      const double fallback = c.default_sigma[group[ch]];
      if (!(fallback > 0.0))
        throw InputError(
            root.file(), root.KeyLine("sigmas"), std::string("sigmas.") + key[group[ch]],
            std::string("missing: a default sigma is needed (give ") + accepted[group[ch]] +
                "): " + data->file + " line " + std::to_string(s.line) + " (shot " + data->shot +
                ") measures " + RangeChannelNames()[ch] + " and gives no " + column[group[ch]]);
      s.sigma[ch] = fallback;
    }
}

void CheckEnough(const RangeFile& file, const RangeShotData& data) {
  int measured = 0;
  for (const RangeStation& s : data.stations)
    for (bool p : s.present) measured += p ? 1 : 0;
  const int stations = static_cast<int>(data.stations.size());
  if (stations < kMinStations || measured < kMinMeasuredValues)
    throw InputError(file.path, data.stations.back().line, file.ColumnKey("station"),
                     "shot " + data.shot + " has " + std::to_string(stations) + " station" +
                         (stations == 1 ? "" : "s") + " and " + std::to_string(measured) +
                         " measured values; a shot needs at least " + std::to_string(kMinStations) +
                         " stations and " + std::to_string(kMinMeasuredValues) +
                         " measured values (its initial state alone has 12 free parameters)");
}

}  // namespace

void ReadShots(const YamlMap& root, FitCase* c) {
  if (!root.Has("shots")) root.Fail("shots", "missing (required)");
  const YAML::Node list = root.node()["shots"];
  if (!list.IsSequence() || list.size() == 0)
    root.Fail("shots", "expected a list of shots (- id: NAME, data: FILE.csv), at least one");

  std::vector<ShotEntry> entries;
  std::map<std::string, int> id_lines;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlMap item(root.file(), list[i], "shots[" + std::to_string(i) + "]",
                       root.LineOf("shots"));
    item.CheckKeys({"id", "data", "conditions", "group", "spin"});
    const std::string id = item.String("id");
    if (!IsValidShotId(id))
      item.Fail("id",
                "use letters, digits, '_', '-' and '.' only (it is matched against the "
                "shot column and names output files)");
    case_sections::CheckNameLength(item, "id", id);
    const auto [it, inserted] = id_lines.emplace(id, item.KeyLine("id"));
    if (!inserted) item.Fail("id", "repeated (first at line " + std::to_string(it->second) + ")");
    entries.push_back({item, id, ResolveRelativeTo(root.file(), item.String("data"))});
  }

  // Each data file once, with the shots that read it.
  std::map<std::string, RangeFile> files;
  for (const ShotEntry& e : entries) {
    const auto found = files.find(e.data_path);
    if (found == files.end()) {
      files.emplace(e.data_path, ReadRangeFile(e.data_path, e.id));
    } else if (!found->second.has_shot_column) {
      e.item.Fail("data", e.data_path + " has no shot column, so all its rows belong to shot " +
                              found->second.shots.front().shot +
                              "; add a shot column to share it between shots");
    }
  }
  for (const auto& [path, file] : files)
    for (const RangeShotData& group : file.shots) {
      // path captured by name: clang 14 (the fuzzing build) cannot capture a
      // structured binding implicitly
      const bool named =
          std::any_of(entries.begin(), entries.end(), [&path = path, &group](const ShotEntry& e) {
            return e.data_path == path && e.id == group.shot;
          });
      if (!named)
        throw InputError(path, group.stations.front().line, file.ColumnKey("shot"),
                         "unknown shot id '" + EchoValue(group.shot) + "': no entry of shots in " +
                             root.file() + " reads it from this file");
    }

  for (const ShotEntry& e : entries) {
    const RangeFile& file = files.at(e.data_path);
    const auto group = std::find_if(file.shots.begin(), file.shots.end(),
                                    [&](const RangeShotData& g) { return g.shot == e.id; });
    if (group == file.shots.end())
      e.item.Fail("id", "no rows of shot " + e.id + " in " + e.data_path);
    CheckEnough(file, *group);
    FitShot shot;
    shot.id = e.id;
    shot.line = e.item.line();
    if (e.item.Has("group")) {
      shot.group = e.item.String("group");
      if (!IsValidShotId(shot.group))
        e.item.Fail("group", "use letters, digits, '_', '-' and '.' only (it names output files)");
      case_sections::CheckNameLength(e.item, "group", shot.group);
      shot.group_line = e.item.KeyLine("group");
    }
    shot.data = *group;
    ResolveSigmas(root, *c, &shot.data);
    shot.spin = c->spin;
    if (const std::optional<YamlMap> spin = e.item.OptionalMap("spin")) {
      std::string direction = c->spin.direction;
      shot.spin = ReadSpin(*spin, c->model.aero.reference_length_m, &direction);
    }
    shot.model = c->model;
    if (const std::optional<YamlMap> conditions = e.item.OptionalMap("conditions"))
      ApplyConditions(*conditions, *c, &shot.model);
    std::string error;
    if (!shot.model.IsValid(&error))  // a safety net: the parts were checked above
      throw InputError(root.file(), shot.line, e.item.path(), error);
    c->shots.push_back(std::move(shot));
  }
}

}  // namespace aerofit::data::fit_case_sections

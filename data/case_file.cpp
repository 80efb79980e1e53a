#include "data/case_file.hpp"

#include <cctype>

#include "data/case_sections.hpp"
#include "data/input_error.hpp"
#include "data/numbers.hpp"
#include "data/text_file.hpp"

namespace aerofit::data {
namespace {

// The centre of mass of the case and of the database must agree to this, m.
constexpr double kCentreOfMassTolerance_m = 1e-9;

bool IsSafeName(const std::string& s) {
  if (s.empty() || s.front() == '.') return false;
  for (const char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  return true;
}

std::string VectorText(const Eigen::Vector3d& v) {
  std::string s = "(";  // appended piece by piece: GCC 12 warns falsely on a + chain
  for (int i = 0; i < 3; ++i) {
    s.append(FormatExact(v[i]));
    s.append(i < 2 ? ", " : ")");
  }
  return s;
}

}  // namespace

CaseFile ReadCase(const std::string& path) {
  const YamlMap root(path, LoadYamlFile(path), "", 1);
  root.CheckKeys({"name", "description", "vehicle", "environment", "aero", "initial_state",
                  "output", "settings"});
  CaseFile c;
  c.path = path;
  c.name = root.String("name");
  if (!IsSafeName(c.name))
    root.Fail("name", "use letters, digits, '_', '-' and '.' only (it names the output folder)");
  c.description = root.OptionalString("description").value_or("");

  const YamlMap vehicle = root.Map("vehicle");
  case_sections::ReadVehicle(vehicle, &c.model);
  case_sections::ReadEnvironment(root.Map("environment"), &c.model);

  c.aero_database_path = ResolveRelativeTo(path, root.String("aero"));
  AeroDatabaseFile aero = ReadAeroDatabaseFile(c.aero_database_path);
  c.model.aero = std::move(aero.database);
  c.aero_metadata = std::move(aero.metadata);
  const Eigen::Vector3d& db_cm = c.aero_metadata.centre_of_mass_m;
  if ((c.model.r_cm_m - db_cm).cwiseAbs().maxCoeff() > kCentreOfMassTolerance_m)
    vehicle.Fail("centre_of_mass_m",
                 VectorText(c.model.r_cm_m) + " m differs from the centre of mass " +
                     VectorText(db_cm) + " m of the aero database " + c.aero_database_path +
                     "; dynamic coefficients cannot be moved to another centre of mass");

  case_sections::ReadInitialState(root.Map("initial_state"), &c);
  case_sections::ReadOutput(root.Map("output"), &c);
  const std::optional<YamlMap> settings = root.OptionalMap("settings");
  case_sections::ReadSettings(settings ? *settings : YamlMap(path, YAML::Node(), "settings", 0),
                              &c.settings);

  std::string error;
  if (!c.model.IsValid(&error)) throw InputError(path, 0, "", error);  // a safety net
  return c;
}

}  // namespace aerofit::data

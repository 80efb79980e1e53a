#include "aerofit/data/case_file.hpp"

#include <cctype>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/motor.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/case_sections.hpp"
#include "data/text_file.hpp"

namespace aerofit::data {

CaseFile ReadCase(const std::string& path) {
  const YamlMap root(path, LoadYamlFile(path), "", 1);
  case_sections::CheckCaseKind(root, case_sections::CaseKind::kSimulation);
  root.CheckKeys({"name", "description", "vehicle", "environment", "aero", "initial_state",
                  "output", "settings", "motor"});
  CaseFile c;
  c.path = path;
  case_sections::ReadNameAndDescription(root, &c.name, &c.description);

  const YamlMap vehicle = root.Map("vehicle");
  case_sections::ReadVehicle(vehicle, &c.model);
  case_sections::ReadEnvironment(root.Map("environment"), &c.model);

  case_sections::ReadCaseAeroDatabase(root, vehicle, path, &c.model, &c.aero_database_path,
                                      &c.aero_metadata);

  FlyMotorHeld(root, ReadMotorSpec(root, path),
               "a simulation flies the motor as given: its ignition and thrust scale are held",
               &c.model);

  const YamlMap initial_state = root.Map("initial_state");
  case_sections::ReadInitialState(initial_state, &c);
  case_sections::CheckStartInsideAtmosphere(initial_state, c.model.atmosphere, c.initial_state);
  case_sections::ReadOutput(root.Map("output"), &c);
  const std::optional<YamlMap> settings = root.OptionalMap("settings");
  case_sections::ReadSettings(settings ? *settings : YamlMap(path, YAML::Node(), "settings", 0),
                              &c.settings);

  std::string error;
  if (!c.model.IsValid(&error)) throw InputError(path, 0, "", error);  // a safety net
  return c;
}

}  // namespace aerofit::data

// The blocks a simulate case and a fit case share: name and description, and the
// aero database with its centre-of-mass check against the vehicle.
#include <cctype>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/case_sections.hpp"
#include "data/database_check.hpp"
#include "data/text_file.hpp"

namespace aerofit::data::case_sections {
namespace {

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

void CheckCaseKind(const YamlMap& root, CaseKind wanted) {
  struct Kind {
    CaseKind kind;
    const char* key;
    const char* what;  // "a fit case (shots:), ..."
  };
  static const Kind kKinds[] = {
      {CaseKind::kFit, "shots",
       "a fit case (range shots, `shots:`, docs/fit-case.md), which aerofit fit, lintheory, "
       "replay, validate and disperse --from a fit's folder read"},
      {CaseKind::kFlight, "flights",
       "a flight case (flight data, `flights:`, docs/reconstruct.md), which aerofit "
       "reconstruct, validate and disperse --from a reconstruction's folder read"},
      {CaseKind::kSimulation, "output",
       "a simulation case (`output:`, docs/case-format.md), which aerofit simulate reads"},
  };
  const char* wanted_what = "";
  for (const Kind& k : kKinds)
    if (k.kind == wanted) wanted_what = k.what;
  for (const Kind& k : kKinds) {
    if (k.kind == wanted || !root.Has(k.key)) continue;
    bool also_wanted = false;  // a case that has the wanted kind's block too is that kind
    for (const Kind& w : kKinds) also_wanted = also_wanted || (w.kind == wanted && root.Has(w.key));
    if (also_wanted) continue;
    const std::string wanted_text(wanted_what);
    root.Fail(k.key, std::string("this is ") + k.what + "; this command wants " +
                         wanted_text.substr(0, wanted_text.find(", which")));
  }
}

void ReadNameAndDescription(const YamlMap& root, std::string* name, std::string* description) {
  *name = root.String("name");
  if (!IsSafeName(*name))
    root.Fail("name", "use letters, digits, '_', '-' and '.' only (it names the output folder)");
  CheckNameLength(root, "name", *name);
  *description = root.OptionalString("description").value_or("");
}

void ReadCaseAeroDatabase(const YamlMap& root, const YamlMap& vehicle, const std::string& case_path,
                          dynamics::VehicleModel<double>* model, std::string* database_path,
                          AeroDatabaseMetadata* metadata) {
  *database_path = ResolveRelativeTo(case_path, root.String("aero"));
  AeroDatabaseFile aero = ReadAeroDatabaseFile(*database_path);
  model->aero = std::move(aero.database);
  *metadata = std::move(aero.metadata);
  const Eigen::Vector3d& db_cm = metadata->centre_of_mass_m;
  if ((model->r_cm_m - db_cm).cwiseAbs().maxCoeff() > kCentreOfMassTolerance_m)
    vehicle.Fail("centre_of_mass_m",
                 VectorText(model->r_cm_m) + " m differs from the centre of mass " +
                     VectorText(db_cm) + " m of the aero database " + *database_path +
                     "; dynamic coefficients cannot be moved to another centre of mass");
}

}  // namespace aerofit::data::case_sections

#include "aerofit/data/aero_database_io.hpp"

#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <utility>
#include <vector>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/curve_io.hpp"
#include "data/settings_names.hpp"
#include "data/yaml_map.hpp"
#include "data/yaml_text.hpp"

namespace aerofit::data {
namespace {

using dynamics::AeroDatabase;
using dynamics::Curve;
using dynamics::RateNondim;
using dynamics::StaticModel;

using CurveMember = Curve<double> AeroDatabase<double>::*;
using NamedCurves = std::vector<std::pair<std::string, CurveMember>>;

// The curves of one part of the file, in the registry's order (aerofit/dynamics/aero_curves.hpp).
NamedCurves CurvesOf(std::initializer_list<dynamics::CurveSection> sections) {
  NamedCurves curves;
  for (const dynamics::AeroCurve<double>& c : dynamics::AeroCurves<double>())
    for (const dynamics::CurveSection s : sections)
      if (c.section == s) curves.emplace_back(c.key, c.member);
  return curves;
}
const NamedCurves kAxisymmetricCurves = CurvesOf({dynamics::CurveSection::kAxisymmetricStatic});
const NamedCurves kBodyAxesCurves = CurvesOf({dynamics::CurveSection::kBodyAxesStatic});
// With the rate each one multiplies, for the comments the writer puts beside them.
const NamedCurves kDynamicCurves =
    CurvesOf({dynamics::CurveSection::kDynamic, dynamics::CurveSection::kMagnus});
const char* const kDynamicRates[] = {"p", "(q + alpha_dot)/2", "(r - beta_dot)/2", "q", "r"};
const char* const kDynamicLengths[] = {"roll", "pitch", "yaw", "pitch", "yaw"};
// The Magnus curves (the last two of kDynamicCurves) belong to the axisymmetric model.
const std::size_t kFirstMagnusCurve = CurvesOf({dynamics::CurveSection::kDynamic}).size();

std::vector<std::string> Names(const NamedCurves& curves) {
  std::vector<std::string> n;
  for (const auto& c : curves) n.push_back(c.first);
  return n;
}

double PositiveLength(const YamlMap& m, const std::string& key, double fallback) {
  const double v = m.NumberOr(key, fallback);
  if (!(v > 0.0)) m.Fail(key, "must be positive");
  return v;
}

void ReadReference(const YamlMap& root, AeroDatabaseFile* out) {
  const YamlMap ref = root.Map("reference");
  ref.CheckKeys({"length_m", "area_m2", "roll_length_m", "pitch_length_m", "yaw_length_m",
                 "rate_nondim", "damping_rates", "centre_of_mass_m"});
  AeroDatabase<double>& db = out->database;
  db.reference_length_m = ref.Number("length_m");
  if (!(db.reference_length_m > 0.0)) ref.Fail("length_m", "must be positive");
  db.reference_area_m2 = ref.Number("area_m2");
  if (!(db.reference_area_m2 > 0.0)) ref.Fail("area_m2", "must be positive");
  db.roll_length_m = PositiveLength(ref, "roll_length_m", db.reference_length_m);
  db.pitch_length_m = PositiveLength(ref, "pitch_length_m", db.reference_length_m);
  db.yaw_length_m = PositiveLength(ref, "yaw_length_m", db.reference_length_m);
  db.rate_nondim = ref.Choice("rate_nondim", RateNondimNames());
  if (ref.Has("damping_rates")) db.damping_rates = ref.Choice("damping_rates", DampingRatesNames());
  const YamlMap cm = ref.Map("centre_of_mass_m");
  cm.CheckKeys({"xi_m", "eta_m", "zeta_m"});
  out->metadata.centre_of_mass_m = {cm.Number("xi_m"), cm.Number("eta_m"), cm.Number("zeta_m")};
}

void ReadCurves(const YamlMap& block, const NamedCurves& curves, AeroDatabase<double>* db) {
  for (const auto& [key, member] : curves) {
    if (!block.Has(key)) continue;
    const YamlMap term = block.Map(key);
    if (term.Has("rate_nondim"))
      term.Fail("rate_nondim", "a static term has no rate: only a dynamic term may give its own");
    db->*member = ReadCurve(block, key);
  }
}

// Every coefficient of the curve times `factor` (values, polynomial coefficients and
// their Mach slopes): a rate term moved from one rate form to another.
void ScaleCurve(Curve<double>* c, double factor) {
  for (double& v : c->coefficients) v *= factor;
  for (double& v : c->values) v *= factor;
  for (double& v : c->mach_slopes) v *= factor;
}

// The dynamic block: a term may give its own `rate_nondim` where its source mixes
// forms (docs/aero-database.md, "Rate forms"): its numbers are read as printed and
// held in the database's form, C = C' k / k' for the divisors k (database) and k'
// (the term's) of p D / (k V).
void ReadDynamicCurves(const YamlMap& block, AeroDatabase<double>* db) {
  for (const auto& [key, member] : kDynamicCurves) {
    if (!block.Has(key)) continue;
    const YamlMap term = block.Map(key);
    db->*member = ReadCurve(block, key);
    if (!term.Has("rate_nondim")) continue;
    AeroDatabase<double> own;
    own.rate_nondim = term.Choice("rate_nondim", RateNondimNames());
    ScaleCurve(&(db->*member), db->RateDivisor() / own.RateDivisor());
  }
}

void ReadStatic(const YamlMap& root, AeroDatabase<double>* db) {
  const std::optional<YamlMap> block = root.OptionalMap("static");
  if (!block) return;
  const bool axi = db->static_model == StaticModel::kAxisymmetric;
  const NamedCurves& used = axi ? kAxisymmetricCurves : kBodyAxesCurves;
  const NamedCurves& other = axi ? kBodyAxesCurves : kAxisymmetricCurves;
  for (const auto& [key, member] : other)
    if (block->Has(key))
      block->Fail(key, std::string("belongs to static_model ") +
                           (axi ? "body_axes" : "axisymmetric") + "; this database is " +
                           (axi ? "axisymmetric" : "body_axes"));
  block->CheckKeys(Names(used));
  ReadCurves(*block, used, db);
}

std::string Indent(int n) { return std::string(n, ' '); }

void CheckOnlyModelCurves(const AeroDatabase<double>& db) {
  const bool axi = db.static_model == StaticModel::kAxisymmetric;
  const Curve<double> zero;
  for (const auto& [key, member] : axi ? kBodyAxesCurves : kAxisymmetricCurves) {
    const Curve<double>& c = db.*member;
    if (c.form != zero.form || c.coefficients != zero.coefficients)
      throw std::invalid_argument("the database holds " + key + ", which its static model (" +
                                  (axi ? "axisymmetric" : "body_axes") + ") does not use");
  }
}

// The file name of `yaml_path` without .yaml or .yml: its tables are STEM.KEY.csv.
std::string TableStem(const std::filesystem::path& yaml_path) {
  std::string stem = yaml_path.filename().string();
  for (const char* ext : {".yaml", ".yml"})
    if (stem.size() > std::string(ext).size() && stem.ends_with(ext))
      stem.resize(stem.size() - std::string(ext).size());
  return stem;
}

}  // namespace

AeroDatabaseFile ReadAeroDatabaseFile(const std::string& path) {
  const YamlMap root(path, LoadYamlFile(path), "", 1);
  root.CheckKeys({"format", "version", "name", "description", "source", "reference", "static_model",
                  "static", "dynamic"});
  if (root.Has("format") && root.String("format") != "aerofit-aero-database")
    root.Fail("format", "expected aerofit-aero-database");
  if (root.Integer("version", 1) != 1) root.Fail("version", "only version 1 is known");
  AeroDatabaseFile out;
  out.metadata.name = root.OptionalString("name").value_or("");
  out.metadata.description = root.OptionalString("description").value_or("");
  out.metadata.source = root.OptionalString("source").value_or("");
  ReadReference(root, &out);
  out.database.static_model = root.Choice("static_model", StaticModelNames());
  ReadStatic(root, &out.database);
  if (const std::optional<YamlMap> dyn = root.OptionalMap("dynamic")) {
    dyn->CheckKeys(Names(kDynamicCurves));
    if (out.database.static_model == StaticModel::kBodyAxes)
      for (std::size_t i = kFirstMagnusCurve; i < kDynamicCurves.size(); ++i)
        if (dyn->Has(kDynamicCurves[i].first))
          dyn->Fail(kDynamicCurves[i].first,
                    "a Magnus term belongs to static_model axisymmetric; this database is "
                    "body_axes");
    ReadDynamicCurves(*dyn, &out.database);
  }
  std::string error;
  if (!out.database.IsValid(&error)) throw InputError(path, 0, "", error);
  return out;
}

dynamics::AeroDatabase<double> ReadAeroDatabase(const std::string& path) {
  return ReadAeroDatabaseFile(path).database;
}

void WriteAeroDatabase(const std::string& path, const AeroDatabase<double>& db,
                       const AeroDatabaseMetadata& metadata) {
  AtomicFileSet files;
  WriteAeroDatabase(path, db, metadata, &files);
  files.Commit();
}

void WriteAeroDatabase(const std::string& path, const AeroDatabase<double>& db,
                       const AeroDatabaseMetadata& metadata, AtomicFileSet* files) {
  // Every text is made before the first is staged, so a database that cannot be
  // written leaves nothing in the set; the YAML comes last, so it is renamed into
  // place after its tables.
  for (const FileText& f : AeroDatabaseTexts(path, db, metadata)) files->Write(f.path, f.text);
}

std::vector<FileText> AeroDatabaseTexts(const std::string& path, const AeroDatabase<double>& db,
                                        const AeroDatabaseMetadata& metadata) {
  std::vector<FileText> texts;  // the tables, then the YAML
  std::string error;
  if (!db.IsValid(&error)) throw std::invalid_argument("invalid aero database: " + error);
  CheckOnlyModelCurves(db);
  const std::filesystem::path yaml_path(path);
  const std::string stem = TableStem(yaml_path);

  auto curve_line = [&](const std::string& key, const Curve<double>& c) {
    const std::string table_name = stem + "." + key + ".csv";
    const std::string table_path = (yaml_path.parent_path() / table_name).string();
    std::string csv;
    std::string line = Indent(2) + key + ": " + CurveToYaml(c, table_name, &csv);
    if (!csv.empty()) texts.push_back({table_path, std::move(csv)});
    return line;
  };
  const bool axi = db.static_model == StaticModel::kAxisymmetric;
  const std::string rate = NameOf(RateNondimNames(), db.rate_nondim);
  const Eigen::Vector3d& cm = metadata.centre_of_mass_m;

  std::string y = "# aerofit aero database, format described in docs/aero-database.md\n";
  y += "format: aerofit-aero-database\nversion: 1\n";
  if (!metadata.name.empty()) y += "name: " + YamlQuoted(metadata.name) + "\n";
  if (!metadata.description.empty()) y += "description: " + YamlQuoted(metadata.description) + "\n";
  if (!metadata.source.empty()) y += "source: " + YamlQuoted(metadata.source) + "\n";
  y += "reference:\n";
  y += Indent(2) + "length_m: " + FormatExact(db.reference_length_m) + "\n";
  y += Indent(2) + "area_m2: " + FormatExact(db.reference_area_m2) + "\n";
  y += Indent(2) + "roll_length_m: " + FormatExact(db.roll_length_m) + "\n";
  y += Indent(2) + "pitch_length_m: " + FormatExact(db.pitch_length_m) + "\n";
  y += Indent(2) + "yaw_length_m: " + FormatExact(db.yaw_length_m) + "\n";
  y += Indent(2) + "rate_nondim: " + rate + "\n";
  y += Indent(2) + "damping_rates: " + NameOf(DampingRatesNames(), db.damping_rates) + "\n";
  y += Indent(2) + "centre_of_mass_m: {xi_m: " + FormatExact(cm[0]) +
       ", eta_m: " + FormatExact(cm[1]) + ", zeta_m: " + FormatExact(cm[2]) + "}\n";
  y += "static_model: " + NameOf(StaticModelNames(), db.static_model) + "\n";
  y += "static:\n";
  for (const auto& [key, member] : axi ? kAxisymmetricCurves : kBodyAxesCurves)
    y += curve_line(key, db.*member) + "\n";
  y += std::string("dynamic:  # about the centre of mass above; rates made non-dimensional by ") +
       rate + "\n";
  for (std::size_t i = 0; i < kDynamicCurves.size(); ++i) {
    const auto& [key, member] = kDynamicCurves[i];
    const char* per_v = db.rate_nondim == RateNondim::kHalfLengthOverSpeed ? "/(2V)" : "/V";
    if (i >= kFirstMagnusCurve) {
      if (axi)
        y += curve_line(key, db.*member) + "  # Magnus " +
             (i == kFirstMagnusCurve ? "force" : "moment") +
             " (McCoy's sign), per rad of alpha_T and per unit p D" + per_v + "\n";
      continue;
    }
    y += curve_line(key, db.*member) + "  # per unit " + kDynamicRates[i] + " l_" +
         kDynamicLengths[i] + per_v + "\n";
  }
  texts.push_back({path, std::move(y)});
  return texts;
}

std::vector<std::string> AeroDatabaseFiles(const std::string& path) {
  const std::filesystem::path yaml_path(path);
  const std::string stem = TableStem(yaml_path);
  std::vector<std::string> files = {path};
  for (const NamedCurves* curves : {&kBodyAxesCurves, &kAxisymmetricCurves, &kDynamicCurves})
    for (const auto& [key, member] : *curves)
      files.push_back((yaml_path.parent_path() / (stem + "." + key + ".csv")).string());
  return files;
}

}  // namespace aerofit::data

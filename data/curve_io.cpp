#include "data/curve_io.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/csv_table.hpp"
#include "data/key_suggestion.hpp"
#include "data/text_file.hpp"
#include "data/yaml_text.hpp"

namespace aerofit::data {
namespace {

using dynamics::Curve;
using dynamics::CurveArgument;

const std::vector<std::pair<std::string, CurveArgument>> kArguments = {
    {"alpha", CurveArgument::kAlpha},
    {"beta", CurveArgument::kBeta},
    {"alpha_t", CurveArgument::kAlphaTotal},
    {"mach", CurveArgument::kMach}};

// The argument column of a table: its argument and the factor to radians (1 for Mach).
struct ArgumentColumn {
  CurveArgument argument;
  double to_internal;
};

ArgumentColumn ParseArgumentColumn(const CsvTable& t, int column, bool angle_only) {
  std::vector<std::string> allowed;
  for (const auto& [name, arg] : kArguments) {
    if (arg == CurveArgument::kMach) {
      if (!angle_only) allowed.push_back("mach");
    } else {
      allowed.push_back(name + "_deg");
      allowed.push_back(name + "_rad");
    }
  }
  const std::string& name = t.columns[column];
  if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
    throw InputError(t.path, t.header_line, t.ColumnKey(column),
                     "not a table argument: " + UnknownKeyMessage(name, allowed));
  if (name == "mach") return {CurveArgument::kMach, 1.0};
  const std::string_view base = StripUnitSuffix(name);
  for (const auto& [arg_name, arg] : kArguments)
    if (arg_name == base) return {arg, name.ends_with("_deg") ? kRadPerDeg : 1.0};
  return {CurveArgument::kNone, 1.0};  // not reached: every allowed name has an argument
}

void CheckValueColumn(const CsvTable& t) {
  const int last = static_cast<int>(t.columns.size()) - 1;
  if (t.columns[last] != "value")
    throw InputError(t.path, t.header_line, t.ColumnKey(last),
                     "the last column of a table must be named value");
}

void CheckMachNonNegative(const CsvTable& t, int column) {
  for (const CsvRow& r : t.rows)
    if (r.cells[column] < 0.0)
      throw InputError(t.path, r.line, t.ColumnKey(column), "Mach number must not be negative");
}

Curve<double> ReadOneDimensional(const CsvTable& t) {
  const ArgumentColumn arg = ParseArgumentColumn(t, 0, false);
  if (arg.argument == CurveArgument::kMach) CheckMachNonNegative(t, 0);
  if (t.rows.size() < 2)
    throw InputError(t.path, t.rows.front().line, "", "a table needs at least 2 rows");
  std::vector<double> x, y;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const CsvRow& r = t.rows[i];
    if (i > 0 && !(r.cells[0] > t.rows[i - 1].cells[0]))
      throw InputError(t.path, r.line, t.ColumnKey(0),
                       "not strictly increasing: " + FormatExact(r.cells[0]) + " follows " +
                           FormatExact(t.rows[i - 1].cells[0]) + " (line " +
                           std::to_string(t.rows[i - 1].line) + ")");
    x.push_back(r.cells[0] * arg.to_internal);
    y.push_back(r.cells[1]);
  }
  return Curve<double>::Table(arg.argument, std::move(x), std::move(y));
}

// Long form "mach,ANGLE,value" on a full grid, rows in any order.
Curve<double> ReadMachAngleGrid(const CsvTable& t) {
  if (t.columns[0] != "mach")
    throw InputError(t.path, t.header_line, t.ColumnKey(0),
                     "a two-argument table has columns mach,ANGLE_deg|ANGLE_rad,value");
  const ArgumentColumn angle = ParseArgumentColumn(t, 1, true);
  CheckMachNonNegative(t, 0);
  std::map<std::pair<double, double>, const CsvRow*> cells;
  std::vector<double> machs, angles;
  for (const CsvRow& r : t.rows) {
    const auto [it, inserted] = cells.emplace(std::make_pair(r.cells[0], r.cells[1]), &r);
    if (!inserted)
      throw InputError(t.path, r.line, t.ColumnKey(1),
                       "repeats the grid point of line " + std::to_string(it->second->line));
    machs.push_back(r.cells[0]);
    angles.push_back(r.cells[1]);
  }
  for (std::vector<double>* v : {&machs, &angles}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  if (machs.size() < 2 || angles.size() < 2)
    throw InputError(t.path, t.header_line, "",
                     "a (Mach, angle) table needs at least 2 Mach values and 2 angles");
  Curve<double> c;
  c.form = Curve<double>::Form::kTableMach;
  c.argument = angle.argument;
  c.mach_nodes = machs;
  for (double a : angles) c.nodes.push_back(a * angle.to_internal);
  for (double m : machs) {
    for (double a : angles) {
      const auto it = cells.find({m, a});
      if (it == cells.end())
        throw InputError(t.path, t.header_line, "",
                         "the (Mach, angle) grid is not full: no row for mach = " + FormatExact(m) +
                             ", " + t.columns[1] + " = " + FormatExact(a));
      c.values.push_back(it->second->cells[2]);
    }
  }
  return c;
}

std::string NumberListText(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + FormatExact(v[i]);
  return s + "]";
}

std::string TableCsv(const Curve<double>& c) {
  const std::string angle = std::string(ArgumentName(c.argument)) + "_rad";
  std::string s = "# aerofit coefficient table, written by aerofit\n";
  if (c.form == Curve<double>::Form::kTable) {
    s += (c.argument == CurveArgument::kMach ? std::string("mach") : angle) + ",value\n";
    for (std::size_t i = 0; i < c.nodes.size(); ++i)
      s += FormatExact(c.nodes[i]) + "," + FormatExact(c.values[i]) + "\n";
    return s;
  }
  s += "mach," + angle + ",value\n";
  for (std::size_t m = 0; m < c.mach_nodes.size(); ++m)
    for (std::size_t a = 0; a < c.nodes.size(); ++a)
      s += FormatExact(c.mach_nodes[m]) + "," + FormatExact(c.nodes[a]) + "," +
           FormatExact(c.values[m * c.nodes.size() + a]) + "\n";
  return s;
}

std::string MachRowsText(const Curve<double>& c) {
  const std::size_t per = c.CoefficientsPerMach();
  std::string y = "{mach: " + NumberListText(c.mach_nodes);
  if (c.argument == CurveArgument::kNone) {
    y += ", constant: " + NumberListText(c.coefficients);
  } else {
    y += ", argument: ";
    y += ArgumentName(c.argument);
    y += ", polynomial_rad: [";
    for (std::size_t m = 0; m < c.mach_nodes.size(); ++m) {
      const std::vector<double> row(c.coefficients.begin() + static_cast<long>(m * per),
                                    c.coefficients.begin() + static_cast<long>((m + 1) * per));
      y += (m ? ", " : "") + NumberListText(row);
    }
    y += "]";
  }
  return y + "}";
}

}  // namespace

/// A constant or polynomial whose coefficients are tables in Mach
/// (docs/aero-database.md, "Mach tables of coefficients"): `mach: [M0, M1, ...]`
/// with `constant: [one value per Mach]`, or `polynomial_rad`/`polynomial_deg` as a
/// list of rows, one row of coefficients per Mach node.
static Curve<double> ReadMachRows(const YamlMap& c, const std::string& form) {
  if (form == "table" || form == "polynomial_mach")
    c.Fail("mach", "Mach nodes are for a constant or a polynomial in an angle; " + form +
                       (form == "table" ? " is a table (give a mach column in its CSV)"
                                        : " is already a function of Mach"));
  for (const char* k : {"mach_slopes", "mach_reference"})
    if (c.Has(k)) c.Fail(k, "a Mach table has no Mach slopes (its nodes give them)");
  const NumberList mach = c.Numbers("mach");
  if (mach.values.empty()) c.Fail("mach", "give at least one Mach number");
  for (std::size_t i = 0; i < mach.values.size(); ++i) {
    const std::string where = c.KeyPath("mach") + "[" + std::to_string(i) + "]";
    if (!(mach.values[i] >= 0.0))
      throw InputError(c.file(), mach.lines[i], where, "a Mach number must not be negative");
    if (i > 0 && !(mach.values[i] > mach.values[i - 1]))
      throw InputError(c.file(), mach.lines[i], where,
                       FormatExact(mach.values[i]) + " does not increase on " +
                           FormatExact(mach.values[i - 1]) + " (Mach nodes in increasing order)");
  }
  Curve<double> curve;
  curve.form = Curve<double>::Form::kPolynomialMach;
  curve.mach_nodes = mach.values;
  curve.coefficients.clear();
  const std::size_t n = mach.values.size();
  if (form == "constant") {
    if (c.Has("argument")) c.Fail("argument", "a constant has no argument");
    const NumberList v = c.Numbers("constant");
    if (v.values.size() != n)
      c.Fail("constant", "give one value per Mach node (" + std::to_string(n) + "), got " +
                             std::to_string(v.values.size()));
    curve.argument = CurveArgument::kNone;
    curve.coefficients = v.values;
  } else {
    if (!c.Has("argument")) c.Fail("argument", "missing (required for a polynomial)");
    curve.argument = c.Choice("argument", kArguments);
    if (curve.argument == CurveArgument::kMach)
      c.Fail("argument", "a Mach table's polynomial is in an angle (alpha, beta or alpha_t)");
    const YAML::Node rows = c.node()[form];
    const int form_line = c.LineOf(form);
    if (!rows.IsSequence() || rows.size() != n)
      c.Fail(form, "give one row of coefficients per Mach node (" + std::to_string(n) +
                       " rows), as [[c0, c1, ...], ...]");
    std::size_t per = 0;
    for (std::size_t m = 0; m < n; ++m) {
      const YAML::Node row = rows[m];
      const std::string row_key = c.KeyPath(form) + "[" + std::to_string(m) + "]";
      const int row_line = LineOf(row) > 0 ? LineOf(row) : form_line;
      if (!row.IsSequence() || row.size() == 0)
        throw InputError(c.file(), row_line, row_key, "expected a list of coefficients");
      if (m == 0) per = row.size();
      if (row.size() != per)
        throw InputError(c.file(), row_line, row_key,
                         "has " + std::to_string(row.size()) + " coefficients, the first row " +
                             std::to_string(per) + " (the same number at every Mach node)");
      for (std::size_t k = 0; k < per; ++k) {
        const YAML::Node e = row[k];
        const std::string where = row_key + "[" + std::to_string(k) + "]";
        double v = 0.0;
        if (!e.IsScalar() || !ParseFiniteNumber(e.Scalar(), &v))
          throw InputError(c.file(), LineOf(e) > 0 ? LineOf(e) : row_line, where,
                           "expected a finite number");
        // c_k per deg^k -> per rad^k.
        if (form == "polynomial_deg") v /= std::pow(kRadPerDeg, static_cast<double>(k));
        curve.coefficients.push_back(v);
      }
    }
  }
  std::string error;
  if (!curve.IsValid(&error)) throw InputError(c.file(), c.line(), c.path(), error);
  return curve;
}

const char* ArgumentName(CurveArgument argument) {
  for (const auto& [name, arg] : kArguments)
    if (arg == argument) return name.c_str();
  return "none";
}

Curve<double> ReadCurveTable(const std::string& csv_path) {
  const CsvTable t = ReadCsvTable(csv_path);
  if (t.columns.size() != 2 && t.columns.size() != 3)
    throw InputError(t.path, t.header_line, "",
                     "a table has columns ARG,value (ARG one of alpha_deg, alpha_rad, beta_deg, "
                     "beta_rad, alpha_t_deg, alpha_t_rad, mach) or mach,ANGLE,value");
  CheckValueColumn(t);
  return t.columns.size() == 2 ? ReadOneDimensional(t) : ReadMachAngleGrid(t);
}

Curve<double> ReadCurve(const YamlMap& block, std::string_view key) {
  const YamlMap c = block.Map(key);
  static const std::vector<std::string> kForms = {"constant", "polynomial_rad", "polynomial_deg",
                                                  "polynomial_mach", "table"};
  std::vector<std::string> allowed = kForms;
  allowed.push_back("argument");
  allowed.push_back("mach_slopes");
  allowed.push_back("mach_reference");
  allowed.push_back("mach");
  allowed.push_back("rate_nondim");  // a dynamic term's own (data/aero_database_io.cpp)
  c.CheckKeys(allowed);
  std::vector<std::string> given;
  for (const std::string& f : kForms)
    if (c.Has(f)) given.push_back(f);
  if (given.size() != 1)
    throw InputError(
        c.file(), c.line(), c.path(),
        std::string(given.empty() ? "give" : "give only") +
            " one of constant, polynomial_rad, polynomial_deg, polynomial_mach, table");
  const std::string& form = given.front();
  if (c.Has("mach")) return ReadMachRows(c, form);

  Curve<double> curve;
  if (form == "constant") {
    if (c.Has("argument")) c.Fail("argument", "a constant has no argument");
    curve = Curve<double>::Constant(c.Number("constant"));
  } else if (form == "table") {
    if (c.Has("argument"))
      c.Fail("argument", "a table's argument is named by its CSV header (e.g. alpha_t_deg,value)");
    curve = ReadCurveTable(ResolveRelativeTo(c.file(), c.String("table")));
  } else {
    if (!c.Has("argument")) c.Fail("argument", "missing (required for a polynomial)");
    const CurveArgument arg = c.Choice("argument", kArguments);
    const bool mach = arg == CurveArgument::kMach;
    if (mach != (form == "polynomial_mach"))
      c.Fail("argument", mach ? "Mach is dimensionless: use polynomial_mach"
                              : "polynomial_mach is for argument mach; for an angle use "
                                "polynomial_rad or polynomial_deg");
    NumberList k = c.Numbers(form);
    if (k.values.empty()) c.Fail(form, "a polynomial needs at least one coefficient");
    if (form == "polynomial_deg") {
      // c_k per deg^k -> per rad^k: c_k (180/pi)^k.
      for (std::size_t i = 0; i < k.values.size(); ++i)
        k.values[i] /= std::pow(kRadPerDeg, static_cast<double>(i));
    }
    curve = Curve<double>::Polynomial(arg, k.values);
  }
  // Mach derivatives of the coefficients within a group (docs/aero-database.md).
  if (c.Has("mach_slopes") || c.Has("mach_reference")) {
    if (curve.form != Curve<double>::Form::kConstant &&
        curve.form != Curve<double>::Form::kPolynomial)
      c.Fail(c.Has("mach_slopes") ? "mach_slopes" : "mach_reference",
             "Mach slopes are for a constant or a polynomial");
    if (!c.Has("mach_slopes")) c.Fail("mach_slopes", "missing (mach_reference is given)");
    if (!c.Has("mach_reference")) c.Fail("mach_reference", "missing (mach_slopes is given)");
    NumberList s = c.Numbers("mach_slopes");
    if (s.values.size() != curve.coefficients.size())
      c.Fail("mach_slopes",
             "give one slope per coefficient (" + std::to_string(curve.coefficients.size()) + ")");
    if (form == "polynomial_deg")
      for (std::size_t i = 0; i < s.values.size(); ++i)
        s.values[i] /= std::pow(kRadPerDeg, static_cast<double>(i));
    curve.mach_slopes = s.values;
    curve.mach_reference = c.Number("mach_reference");
    if (!(curve.mach_reference >= 0.0)) c.Fail("mach_reference", "must not be negative");
  }
  std::string error;
  if (!curve.IsValid(&error)) throw InputError(c.file(), c.line(), c.path(), error);
  return curve;
}

std::string CurveToYaml(const Curve<double>& c, const std::string& table_name,
                        const std::string& table_path, AtomicFileSet* files) {
  std::string csv;
  std::string yaml = CurveToYaml(c, table_name, &csv);
  if (!csv.empty()) files->Write(table_path, csv);
  return yaml;
}

std::string CurveToYaml(const Curve<double>& c, const std::string& table_name,
                        std::string* table_csv) {
  table_csv->clear();
  std::string error;
  if (!c.IsValid(&error)) throw std::invalid_argument("invalid curve: " + error);
  std::string slopes;
  if (!c.mach_slopes.empty()) {
    slopes = ", mach_slopes: ";
    slopes += NumberListText(c.mach_slopes);
    slopes += ", mach_reference: ";
    slopes += FormatExact(c.mach_reference);
  }
  switch (c.form) {
    case Curve<double>::Form::kConstant: {
      std::string y = "{constant: ";
      y += FormatExact(c.coefficients[0]);
      y += slopes;
      y += "}";
      return y;
    }
    case Curve<double>::Form::kPolynomial: {
      const bool mach = c.argument == CurveArgument::kMach;
      std::string y = mach ? "{polynomial_mach: " : "{polynomial_rad: ";
      y += NumberListText(c.coefficients);
      y += ", argument: ";
      y += ArgumentName(c.argument);
      y += slopes;
      y += "}";
      return y;
    }
    case Curve<double>::Form::kPolynomialMach:
      return MachRowsText(c);
    case Curve<double>::Form::kTable:
    case Curve<double>::Form::kTableMach:
      if (c.argument == CurveArgument::kNone ||
          (c.form == Curve<double>::Form::kTableMach && c.argument == CurveArgument::kMach))
        throw std::invalid_argument("a table curve needs an angle or Mach argument");
      *table_csv = TableCsv(c);
      return "{table: " + YamlQuoted(table_name) + "}";
  }
  return "{constant: 0}";
}

}  // namespace aerofit::data

// The free coefficients of a fit case (`free:`) and the yaw-pitch tie.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/echo_value.hpp"
#include "data/fit_case_sections.hpp"

namespace aerofit::data {
namespace {

using dynamics::AeroDatabase;
using dynamics::Curve;
using dynamics::CurveArgument;
using dynamics::StaticModel;

using CurveMember = Curve<double> AeroDatabase<double>::*;

enum class Group { kBodyAxes, kAxisymmetric, kDynamic };

struct NamedCurve {
  const char* name;
  CurveMember member;
  Group group;
};

// The database's curves (aerofit/dynamics/aero_curves.hpp) with the model each may be freed in.
const std::vector<NamedCurve>& AllCurves() {
  static const std::vector<NamedCurve> curves = [] {
    std::vector<NamedCurve> all;
    for (const dynamics::AeroCurve<double>& c : dynamics::AeroCurves<double>()) {
      const Group group = c.section == dynamics::CurveSection::kBodyAxesStatic ? Group::kBodyAxes
                          : c.section == dynamics::CurveSection::kDynamic      ? Group::kDynamic
                                                                          : Group::kAxisymmetric;
      all.push_back({c.key, c.member, group});
    }
    return all;
  }();
  return curves;
}

const NamedCurve* FindCurve(const std::string& name) {
  for (const NamedCurve& c : AllCurves())
    if (name == c.name) return &c;
  return nullptr;
}

const std::vector<std::pair<std::string, CurveArgument>> kArguments = {
    {"alpha", CurveArgument::kAlpha},
    {"beta", CurveArgument::kBeta},
    {"alpha_t", CurveArgument::kAlphaTotal},
    {"mach", CurveArgument::kMach}};

// A polynomial of higher degree is a typing mistake, not a model.
constexpr long kMaxDegree = 12;

constexpr char kYawCurve[] = "C_n_r_minus_beta_dot";
constexpr char kPitchCurve[] = "C_m_q_plus_alpha_dot";

/// The numbers of a curve a fit can adjust: coefficients or table values.
std::vector<double>& Numbers(Curve<double>* c) {
  const bool table =
      c->form == Curve<double>::Form::kTable || c->form == Curve<double>::Form::kTableMach;
  return table ? c->values : c->coefficients;
}

std::string DescribeTerms(const Curve<double>& c) {
  const std::string last = std::to_string(
      (c.form == Curve<double>::Form::kTable || c.form == Curve<double>::Form::kTableMach
           ? c.values.size()
           : c.coefficients.size()) -
      1);
  switch (c.form) {
    case Curve<double>::Form::kConstant:
      return "it is a constant in the aero database (term 0 only; to free it as a polynomial, "
             "give form: polynomial, argument and degree)";
    case Curve<double>::Form::kPolynomial:
      return "it is a polynomial of degree " + last + " in the aero database (terms 0 to " + last +
             ")";
    case Curve<double>::Form::kTable:
      return "it is a table of " + std::to_string(c.values.size()) +
             " nodes in the aero database (terms 0 to " + last + ")";
    case Curve<double>::Form::kPolynomialMach:
      return "it is a Mach table of " + std::to_string(c.mach_nodes.size()) + " rows of " +
             std::to_string(c.CoefficientsPerMach()) +
             " coefficients in the aero database (terms 0 to " +
             std::to_string(c.CoefficientsPerMach() - 1) + ", freed at every Mach node)";
    case Curve<double>::Form::kTableMach:
      return "it is a (Mach, angle) table of " + std::to_string(c.mach_nodes.size()) + " x " +
             std::to_string(c.nodes.size()) + " nodes in the aero database (terms 0 to " + last +
             ", row-major by Mach)";
  }
  return "";
}

std::string AllNames() {
  std::string s;
  for (const NamedCurve& c : AllCurves()) s += (s.empty() ? "" : ", ") + std::string(c.name);
  return s;
}

/// The yaw curve of an axisymmetric body from its pitch curve: the same numbers,
/// with beta for alpha (and alpha for beta).
Curve<double> YawFromPitch(const Curve<double>& pitch) {
  Curve<double> yaw = pitch;
  if (pitch.argument == CurveArgument::kAlpha) yaw.argument = CurveArgument::kBeta;
  if (pitch.argument == CurveArgument::kBeta) yaw.argument = CurveArgument::kAlpha;
  return yaw;
}

bool SameCurve(const Curve<double>& a, const Curve<double>& b) {
  return a.form == b.form && a.argument == b.argument && a.coefficients == b.coefficients &&
         a.nodes == b.nodes && a.mach_nodes == b.mach_nodes && a.values == b.values;
}

/// A list of one number per term, or `fallback` when the key is absent; the lines
/// are the elements' (the key's line for a fallback).
NumberList PerTerm(const YamlMap& item, const std::string& key, std::size_t n_terms,
                   double fallback) {
  if (!item.Has(key)) {
    NumberList l;
    l.values.assign(n_terms, fallback);
    l.lines.assign(n_terms, item.line());
    return l;
  }
  NumberList l = item.Numbers(key);
  if (l.values.size() != n_terms)
    item.Fail(key, "gives " + std::to_string(l.values.size()) + " values for " +
                       std::to_string(n_terms) + " terms (one per term)");
  return l;
}

/// Reshapes a constant curve into a polynomial (`form: polynomial`), its constant
/// becoming c0.
void ReadReshape(const YamlMap& item, const std::string& name, Curve<double>* curve) {
  if (!item.Has("form")) {
    for (const char* key : {"argument", "degree"})
      if (item.Has(key)) item.Fail(key, "only with form: polynomial");
    return;
  }
  const std::string form = item.String("form");
  if (form != "polynomial")
    item.Fail("form", "'" + EchoValue(form) +
                          "' is not a form a free coefficient can be given; only polynomial "
                          "(for a curve that is a constant, or missing, in the aero database)");
  if (curve->form != Curve<double>::Form::kConstant)
    item.Fail("form", name + " is not a constant in the aero database, so its form stays; " +
                          DescribeTerms(*curve));
  if (!item.Has("argument")) item.Fail("argument", "missing (required with form: polynomial)");
  const CurveArgument argument = item.Choice("argument", kArguments);
  if (!item.Has("degree")) item.Fail("degree", "missing (required with form: polynomial)");
  const long degree = item.Integer("degree", 0);
  if (degree < 1 || degree > kMaxDegree)
    item.Fail("degree", "must be from 1 to " + std::to_string(kMaxDegree));
  std::vector<double> c(static_cast<std::size_t>(degree) + 1, 0.0);
  c[0] = curve->coefficients[0];
  *curve = Curve<double>::Polynomial(argument, std::move(c));
}

std::vector<int> ReadTerms(const YamlMap& item, const std::string& name, const Curve<double>& curve,
                           std::size_t n_numbers, bool allow_terms_all) {
  std::vector<int> terms;
  const YAML::Node given = item.Has("terms") ? item.node()["terms"] : YAML::Node();
  const bool all = allow_terms_all && given.IsScalar() && given.Scalar() == "all";
  if (allow_terms_all && given.IsScalar() && !all)
    item.Fail("terms", "expected a list of term indices, or all");
  if (!item.Has("terms") || all) {
    for (std::size_t k = 0; k < n_numbers; ++k) terms.push_back(static_cast<int>(k));
    return terms;
  }
  const NumberList list = item.Numbers("terms");
  if (list.values.empty()) item.Fail("terms", "must not be empty (leave the item out instead)");
  std::map<int, std::size_t> seen;
  for (std::size_t i = 0; i < list.values.size(); ++i) {
    const double v = list.values[i];
    const std::string where = item.KeyPath("terms") + "[" + std::to_string(i) + "]";
    if (v != std::floor(v) || v < 0.0)
      throw InputError(item.file(), list.lines[i], where,
                       "a term is an index, a whole number >= 0, got " + FormatExact(v));
    if (!(v < static_cast<double>(n_numbers)))
      throw InputError(
          item.file(), list.lines[i], where,
          "term " + FormatExact(v) + " of " + name + " does not exist: " + DescribeTerms(curve));
    const int k = static_cast<int>(v);
    if (!seen.emplace(k, i).second)
      throw InputError(item.file(), list.lines[i], where,
                       "term " + std::to_string(k) + " given twice");
    terms.push_back(k);
  }
  return terms;
}

FreeCoefficientSpec ReadFreeItem(const YamlMap& item, const fit_case_sections::FreeListContext& c,
                                 std::map<std::string, int>* seen, AeroDatabase<double>* db) {
  item.CheckKeys({"coefficient", "terms", "initial", "lower", "upper", "form", "argument", "degree",
                  "mach_terms"});
  FreeCoefficientSpec spec;
  spec.line = item.line();
  spec.coefficient = item.String("coefficient");
  const NamedCurve* named = FindCurve(spec.coefficient);
  if (!named)
    item.Fail("coefficient",
              "'" + EchoValue(spec.coefficient) +
                  "' is not a coefficient of the aero database; one of: " + AllNames());
  const bool axi = db->static_model == StaticModel::kAxisymmetric;
  if ((named->group == Group::kBodyAxes && axi) || (named->group == Group::kAxisymmetric && !axi))
    item.Fail("coefficient", spec.coefficient + " belongs to static_model " +
                                 (axi ? "body_axes" : "axisymmetric") + "; the aero database " +
                                 c.aero_database_path + " is " +
                                 (axi ? "axisymmetric" : "body_axes"));
  if (c.tie_yaw_to_pitch && spec.coefficient == kYawCurve)
    item.Fail("coefficient", std::string("tie_yaw_to_pitch makes ") + kYawCurve + " the curve " +
                                 kPitchCurve + "; free " + kPitchCurve + " instead");
  const auto [it, inserted] = seen->emplace(spec.coefficient, item.KeyLine("coefficient"));
  if (!inserted)
    item.Fail("coefficient", spec.coefficient + " is already free (line " +
                                 std::to_string(it->second) + "); give all its terms in one item");

  Curve<double>* curve = &(db->*(named->member));
  ReadReshape(item, spec.coefficient, curve);
  std::vector<double>& numbers = Numbers(curve);
  // A Mach table of coefficients: `terms` name coefficients, each freed at every Mach
  // node (term m * per + j); initial, lower and upper are one per named coefficient.
  const bool mach_rows = curve->form == Curve<double>::Form::kPolynomialMach;
  const std::size_t per = curve->CoefficientsPerMach();
  spec.terms = ReadTerms(item, spec.coefficient, *curve, mach_rows ? per : numbers.size(),
                         c.allow_terms_all);
  std::vector<std::size_t> given_of;  // the expanded term's index in the item's lists
  if (mach_rows) {
    if (item.Has("mach_terms"))
      item.Fail("mach_terms",
                spec.coefficient + " is a Mach table: its Mach nodes are fitted, not slopes");
    std::vector<int> expanded;
    for (std::size_t m = 0; m < curve->mach_nodes.size(); ++m)
      for (std::size_t g = 0; g < spec.terms.size(); ++g) {
        expanded.push_back(static_cast<int>(m * per) + spec.terms[g]);
        given_of.push_back(g);
      }
    spec.terms = std::move(expanded);
  } else {
    for (std::size_t g = 0; g < spec.terms.size(); ++g) given_of.push_back(g);
  }

  const std::size_t n_given =
      mach_rows ? spec.terms.size() / curve->mach_nodes.size() : spec.terms.size();
  const std::size_t n = spec.terms.size();
  const double inf = std::numeric_limits<double>::infinity();
  const NumberList initial = PerTerm(item, "initial", n_given, 0.0);
  const NumberList lower = PerTerm(item, "lower", n_given, -inf);
  const NumberList upper = PerTerm(item, "upper", n_given, inf);
  auto element = [&](const std::string& key, std::size_t k) {
    return item.KeyPath(key) + (item.Has(key) ? "[" + std::to_string(k) + "]" : "");
  };
  for (std::size_t t = 0; t < n; ++t) {
    const std::size_t k = given_of[t];
    const double x0 = item.Has("initial") ? initial.values[k] : numbers[spec.terms[t]];
    const double lo = lower.values[k], hi = upper.values[k];
    if (!(lo < hi))
      throw InputError(item.file(), lower.lines[k], element("lower", k),
                       FormatExact(lo) + " must be below upper " + FormatExact(hi) +
                           " (to hold a term fixed, leave it out of terms)");
    if (!(x0 >= lo && x0 <= hi)) {
      const std::string range = "[" + FormatExact(lo) + ", " + FormatExact(hi) + "]";
      if (item.Has("initial"))
        throw InputError(item.file(), initial.lines[k], element("initial", k),
                         FormatExact(x0) + " is outside the bounds " + range);
      const bool below = x0 < lo;
      throw InputError(item.file(), below ? lower.lines[k] : upper.lines[k],
                       element(below ? "lower" : "upper", k),
                       "the aero database's value " + FormatExact(x0) + " of term " +
                           std::to_string(spec.terms[t]) + " is outside " + range +
                           "; give initial");
    }
    numbers[spec.terms[t]] = x0;
    spec.initial.push_back(x0);
    spec.lower.push_back(lo);
    spec.upper.push_back(hi);
  }
  // Mach slopes of coefficients (docs/fit-case.md, "Groups"): started from the
  // database's slope (0 when it has none), unbounded.
  if (item.Has("mach_terms")) {
    const bool simple = curve->form == Curve<double>::Form::kConstant ||
                        curve->form == Curve<double>::Form::kPolynomial;
    if (!simple)
      item.Fail("mach_terms", "Mach slopes are for a constant or polynomial curve; " +
                                  spec.coefficient + " is a table (give it Mach nodes instead)");
    const NumberList m = item.Numbers("mach_terms");
    if (curve->mach_slopes.size() != curve->coefficients.size())
      curve->mach_slopes.resize(curve->coefficients.size(), 0.0);
    for (std::size_t i = 0; i < m.values.size(); ++i) {
      const double v = m.values[i];
      const std::string where = item.KeyPath("mach_terms") + "[" + std::to_string(i) + "]";
      if (v != std::floor(v) || v < 0 || v >= static_cast<double>(curve->coefficients.size()))
        throw InputError(item.file(), m.lines[i], where,
                         FormatExact(v) + " is not a coefficient index of " + spec.coefficient +
                             " (0 to " + std::to_string(curve->coefficients.size() - 1) + ")");
      const int term = dynamics::kMachSlopeTerm + static_cast<int>(v);
      if (std::find(spec.terms.begin(), spec.terms.end(), term) != spec.terms.end())
        throw InputError(item.file(), m.lines[i], where, "given twice");
      spec.terms.push_back(term);
      spec.initial.push_back(curve->mach_slopes[static_cast<std::size_t>(v)]);
      spec.lower.push_back(-inf);
      spec.upper.push_back(inf);
    }
  }
  return spec;
}

}  // namespace

const std::vector<std::string>& FreeableCoefficientNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const NamedCurve& c : AllCurves()) n.emplace_back(c.name);
    return n;
  }();
  return names;
}

dynamics::Curve<double>* CurveByName(dynamics::AeroDatabase<double>* database,
                                     const std::string& name) {
  const NamedCurve* c = FindCurve(name);
  return c ? &(database->*(c->member)) : nullptr;
}

const dynamics::Curve<double>* CurveByName(const dynamics::AeroDatabase<double>& database,
                                           const std::string& name) {
  const NamedCurve* c = FindCurve(name);
  return c ? &(database.*(c->member)) : nullptr;
}

namespace fit_case_sections {

std::vector<FreeCoefficientSpec> ReadFreeList(const YamlMap& root, const FreeListContext& context,
                                              dynamics::AeroDatabase<double>* db) {
  std::vector<FreeCoefficientSpec> free;
  const AeroDatabase<double> starting = *db;
  if (root.Has("free")) {
    const YAML::Node list = root.node()["free"];
    if (!list.IsNull() && !list.IsSequence())
      root.Fail("free", "expected a list of free coefficients (- coefficient: NAME ...)");
    std::map<std::string, int> seen;
    for (std::size_t i = 0; list.IsSequence() && i < list.size(); ++i) {
      const YamlMap item(root.file(), list[i], "free[" + std::to_string(i) + "]",
                         root.LineOf("free"));
      free.push_back(ReadFreeItem(item, context, &seen, db));
    }
  }
  if (context.tie_yaw_to_pitch) {
    const Curve<double>& yaw = starting.c_n_r_minus_beta_dot;
    if (!yaw.IsZero() && !SameCurve(yaw, YawFromPitch(starting.c_m_q_plus_alpha_dot)))
      root.Fail("tie_yaw_to_pitch", std::string("the aero database ") + context.aero_database_path +
                                        " gives " + kYawCurve + " different from " + kPitchCurve +
                                        " (with beta for alpha); remove it there "
                                        "or set tie_yaw_to_pitch: false");
    db->c_n_r_minus_beta_dot = YawFromPitch(db->c_m_q_plus_alpha_dot);
  }
  return free;
}

void ReadFree(const YamlMap& root, FitCase* c) {
  c->tie_yaw_to_pitch = root.Bool("tie_yaw_to_pitch", false);
  c->free = ReadFreeList(root, {c->aero_database_path, c->tie_yaw_to_pitch, false}, &c->model.aero);
}

}  // namespace fit_case_sections
}  // namespace aerofit::data

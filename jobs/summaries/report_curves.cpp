#include "aerofit/jobs/summaries/report_curves.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/estimation/toolkit/free_coefficients.hpp"
#include "data/csv_table.hpp"

namespace aerofit::jobs {
namespace {

using estimation::CurveId;
using Form = dynamics::Curve<double>::Form;

// Points of each coefficient curve, over the argument range the data covered and a
// quarter of its width beyond each end (drawn as extrapolation).
constexpr int kCurvePoints = 241;
constexpr double kExtrapolationFraction = 0.25;

std::string Numbers(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + data::JsonNumberText(v[k]);
  return s + "]";
}

std::string Quoted(const std::string& s) {
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

// The curves of the database's static model and the dynamic ones.
std::vector<CurveId> CurvesOf(const dynamics::AeroDatabase<double>& db) {
  std::vector<CurveId> ids;
  const bool axi = db.static_model == dynamics::StaticModel::kAxisymmetric;
  if (axi)
    ids = {CurveId::kCAT, CurveId::kCNT, CurveId::kCl0T, CurveId::kCm0T};
  else
    ids = {CurveId::kCA, CurveId::kCY, CurveId::kCN, CurveId::kCl, CurveId::kCm, CurveId::kCn};
  for (CurveId id : {CurveId::kClp, CurveId::kCmqPlusAlphaDot, CurveId::kCnrMinusBetaDot,
                     CurveId::kCmq, CurveId::kCnr})
    ids.push_back(id);
  if (axi) {
    ids.push_back(CurveId::kCYpAlpha);
    ids.push_back(CurveId::kCnpAlpha);
  }
  return ids;
}

// One curve as JSON: its value and its derivative with respect to each of its terms,
// and where each term's node lies on the drawing's axis (term_x, null for a term
// that is not a node on it). `slice_angle_rad` (finite): a (Mach, angle) table
// drawn against Mach at that angle node.
std::string CurveJson(CurveId id, const dynamics::Curve<double>& curve, const DataRanges& ranges,
                      double slice_angle_rad) {
  const bool slice = curve.form == Form::kTableMach && std::isfinite(slice_angle_rad);
  const dynamics::CurveArgument arg = slice ? dynamics::CurveArgument::kMach : curve.argument;
  const bool is_mach = arg == dynamics::CurveArgument::kMach;
  const ArgumentRange& range = ranges.Of(arg);
  const double lo = range.lo, hi = range.hi;
  const double width = hi - lo;
  double x0 = lo - kExtrapolationFraction * width, x1 = hi + kExtrapolationFraction * width;
  if (!(width > 0)) {  // a single value: a degree (or 0.1 Mach) either side
    x0 = lo - (is_mach ? 0.1 : 1.0);
    x1 = hi + (is_mach ? 0.1 : 1.0);
  }
  if (arg == dynamics::CurveArgument::kAlphaTotal || arg == dynamics::CurveArgument::kNone ||
      is_mach)
    x0 = std::max(x0, 0.0);
  const double mean_mach = ranges.mach.Empty() ? 0.0 : ranges.mach.sum / ranges.mach.count;

  std::vector<double> x(kCurvePoints), value(kCurvePoints);
  dynamics::Curve<double> unit = curve;
  std::vector<double>& unit_terms = estimation::TermsOf(unit);
  const std::size_t terms = unit_terms.size();
  std::vector<std::vector<double>> basis(terms, std::vector<double>(kCurvePoints));
  for (int i = 0; i < kCurvePoints; ++i) {
    x[i] = x0 + (x1 - x0) * i / (kCurvePoints - 1);
    dynamics::CurvePoint<double> p{0.0, 0.0, 0.0, mean_mach};
    const double a = x[i] * data::kRadPerDeg;
    if (slice) {
      // The table's angle is its curve argument: alpha, beta or alpha_T alike.
      p.alpha_rad = p.beta_rad = p.alpha_total_rad = slice_angle_rad;
      p.mach = x[i];
    } else {
      switch (arg) {
        case dynamics::CurveArgument::kAlpha:
          p.alpha_rad = a;
          break;
        case dynamics::CurveArgument::kBeta:
          p.beta_rad = a;
          break;
        case dynamics::CurveArgument::kMach:
          p.mach = x[i];
          break;
        case dynamics::CurveArgument::kAlphaTotal:
        case dynamics::CurveArgument::kNone:
          p.alpha_total_rad = a;
          break;
      }
    }
    value[i] = curve.Evaluate(p);
    for (std::size_t k = 0; k < terms; ++k) {
      std::fill(unit_terms.begin(), unit_terms.end(), 0.0);
      unit_terms[k] = 1.0;
      basis[k][i] = unit.Evaluate(p);
    }
  }
  // The nodes on the drawing's axis, and the node of each term on it.
  std::vector<double> nodes, term_x;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (slice) {
    nodes = curve.mach_nodes;
    for (std::size_t k = 0; k < terms; ++k)
      term_x.push_back(curve.nodes[k % curve.nodes.size()] == slice_angle_rad
                           ? curve.mach_nodes[k / curve.nodes.size()]
                           : nan);
  } else if (curve.form == Form::kTable) {
    for (double n : curve.nodes) nodes.push_back(is_mach ? n : n * data::kDegPerRad);
    term_x = nodes;
  } else if (curve.form == Form::kTableMach) {
    for (double n : curve.nodes) nodes.push_back(n * data::kDegPerRad);
    term_x.assign(terms, nan);
  } else if (curve.form == Form::kPolynomialMach) {
    term_x.assign(terms, nan);  // drawn against the angle at the data's mean Mach
  }
  std::string s = "    {\"key\": " + Quoted(estimation::CurveKey(id));
  s += ", \"argument\": " + Quoted(CurveArgumentName(arg));
  s += ", \"form\": " + Quoted(CurveFormName(curve.form));
  s += ", \"unit\": " + Quoted(is_mach ? "" : "deg");
  s += ", \"data_range\": " + (range.Empty() ? std::string("null") : Numbers({lo, hi}));
  s += ", \"at_mach\": " + data::JsonNumberText(mean_mach);
  s += ", \"at_angle_deg\": " +
       (slice ? data::JsonNumberText(slice_angle_rad * data::kDegPerRad) : "null");
  s += ", \"nodes\": " + Numbers(nodes);
  s += ", \"term_x\": " + Numbers(term_x);
  s += ",\n     \"x\": " + Numbers(x);
  s += ",\n     \"value\": " + Numbers(value);
  s += ",\n     \"basis\": [";
  for (std::size_t k = 0; k < terms; ++k) s += (k ? ",\n       " : "\n       ") + Numbers(basis[k]);
  return s + "]}";
}

}  // namespace

ArgumentRange::ArgumentRange()
    : lo(std::numeric_limits<double>::infinity()),
      hi(-std::numeric_limits<double>::infinity()),
      sum(0.0) {}

void ArgumentRange::Add(double v) {
  if (!std::isfinite(v)) return;
  lo = std::min(lo, v);
  hi = std::max(hi, v);
  sum += v;
  ++count;
}

const ArgumentRange& DataRanges::Of(dynamics::CurveArgument a) const {
  switch (a) {
    case dynamics::CurveArgument::kAlpha:
      return alpha_deg;
    case dynamics::CurveArgument::kBeta:
      return beta_deg;
    case dynamics::CurveArgument::kMach:
      return mach;
    case dynamics::CurveArgument::kAlphaTotal:
    case dynamics::CurveArgument::kNone:  // a constant is drawn against alpha_t
      break;
  }
  return alpha_t_deg;
}

DataRanges ReadDataRanges(const std::vector<std::string>& trajectory_files) {
  DataRanges r;
  data::CsvOptions options;
  options.allow_empty_cells = true;  // the station column between stations, missing sigmas
  for (const std::string& f : trajectory_files) {
    const data::CsvTable t = data::ReadCsvTable(f, options);
    const char* names[] = {"mach", "alpha_t_deg", "alpha_deg", "beta_deg"};
    ArgumentRange* ranges[] = {&r.mach, &r.alpha_t_deg, &r.alpha_deg, &r.beta_deg};
    for (int k = 0; k < 4; ++k) {
      const int c = t.Find(names[k]);
      if (c < 0 && k < 2)
        throw data::InputError(f, t.header_line, "",
                               std::string("no column ") + names[k] +
                                   " (not a trajectory file of aerofit fit or reconstruct)");
      if (c < 0) continue;
      for (const auto& row : t.rows) ranges[k]->Add(row.cells[c]);
    }
  }
  return r;
}

std::string CurvesJson(const dynamics::AeroDatabase<double>& db, const DataRanges& ranges,
                       const std::map<std::string, double>& mach_slice_angle_rad) {
  std::string s = "{\n  \"format\": \"aerofit-report-curves\",\n  \"curves\": [\n";
  const std::vector<CurveId> ids = CurvesOf(db);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const auto at = mach_slice_angle_rad.find(estimation::CurveKey(ids[k]));
    const double angle =
        at == mach_slice_angle_rad.end() ? std::numeric_limits<double>::quiet_NaN() : at->second;
    s += (k ? ",\n" : "") + CurveJson(ids[k], estimation::CurveOf(db, ids[k]), ranges, angle);
  }
  return s + "\n  ]\n}\n";
}

const char* CurveArgumentName(dynamics::CurveArgument argument) {
  switch (argument) {
    case dynamics::CurveArgument::kAlpha:
      return "alpha";
    case dynamics::CurveArgument::kBeta:
      return "beta";
    case dynamics::CurveArgument::kAlphaTotal:
      return "alpha_t";
    case dynamics::CurveArgument::kMach:
      return "mach";
    case dynamics::CurveArgument::kNone:
      break;
  }
  return "none";
}

const char* CurveFormName(dynamics::Curve<double>::Form form) {
  switch (form) {
    case Form::kConstant:
      return "constant";
    case Form::kPolynomial:
      return "polynomial";
    case Form::kTable:
      return "table";
    case Form::kTableMach:
      return "table_mach";
    case Form::kPolynomialMach:
      return "mach_table_of_coefficients";
  }
  return "?";
}

}  // namespace aerofit::jobs

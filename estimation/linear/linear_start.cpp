#include "estimation/linear/linear_start.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace aerofit::estimation {
namespace {

// The linear-theory estimate that a term of a curve is, or null.
const Estimate LinearReduction::*EstimateFor(CurveId id, int term) {
  switch (id) {
    case CurveId::kCAT:
      return term == 0 ? &LinearReduction::c_drag : nullptr;
    case CurveId::kCNT:
      return term == 1 ? &LinearReduction::c_n_alpha : nullptr;
    case CurveId::kCm0T:
      return term == 1 ? &LinearReduction::c_m_alpha : nullptr;
    case CurveId::kCmqPlusAlphaDot:
      return term == 0 ? &LinearReduction::c_mq_alpha_dot : nullptr;
    case CurveId::kCnpAlpha:
      return term == 0 ? &LinearReduction::c_n_p_alpha : nullptr;
    case CurveId::kClp:
      return term == 0 ? &LinearReduction::c_lp : nullptr;
    default:
      return nullptr;
  }
}

std::size_t NearestNode(const std::vector<double>& nodes, double x) {
  std::size_t best = 0;
  for (std::size_t m = 1; m < nodes.size(); ++m)
    if (std::abs(nodes[m] - x) < std::abs(nodes[best] - x)) best = m;
  return best;
}

// A group's start of one term from its shots' linear-theory values: a weighted mean
// that no single shot dominates. The plain inverse-variance mean let one shot with a
// tiny sigma (a tricyclic fit that took noise for an arm) set the group's C_lp start
// to -1.13 where the truth was -22.35. Here:
// - outliers named and left out: beyond 3 sigma (its own, and the shots' scatter
//   about their median, 1.4826 MAD) of the median, with 3 shots or more;
// - the weights 1/(sigma^2 + tau^2), tau^2 the scatter between shots beyond their
//   sigmas (DerSimonian and Laird's moment estimate), so that sigmas far smaller than
//   the shots' disagreement do not decide the mean;
// - no weight above the sum of the others' (half the total) where there are two or
//   more shots.
struct RobustMean {
  double value = 0.0;
  std::vector<std::string> outliers;  // "shot (value)"
};

bool WeightedMeanOf(const std::vector<const LinearReduction*>& shots,
                    const Estimate LinearReduction::*member, RobustMean* out) {
  std::vector<double> v, s;
  std::vector<std::string> id;
  for (const LinearReduction* r : shots) {
    const Estimate& e = r->*member;
    if (!e.Measured() || !(e.sigma > 0) || !std::isfinite(e.sigma)) continue;
    v.push_back(e.value);
    s.push_back(e.sigma);
    id.push_back(r->shot);
  }
  if (v.empty()) return false;
  auto median = [](std::vector<double> x) {
    std::sort(x.begin(), x.end());
    const std::size_t n = x.size();
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
  };
  const double m = median(v);
  std::vector<double> dev;
  for (double x : v) dev.push_back(std::abs(x - m));
  const double scatter = 1.4826 * median(dev);
  std::vector<double> w;
  std::vector<double> kept;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v.size() >= 3 && std::abs(v[i] - m) > 3 * std::hypot(s[i], scatter)) {
      char b[120];
      std::snprintf(b, sizeof b, "%s (%.4g)", id[i].c_str(), v[i]);
      out->outliers.push_back(b);
      continue;
    }
    kept.push_back(v[i]);
    w.push_back(1.0 / (s[i] * s[i]));
  }
  // tau^2 = max(0, (Q - (k - 1)) / (sum w - sum w^2 / sum w)).
  double sw = 0, swv = 0, sw2 = 0;
  for (std::size_t i = 0; i < w.size(); ++i) sw += w[i], swv += w[i] * kept[i], sw2 += w[i] * w[i];
  double q = 0;
  for (std::size_t i = 0; i < w.size(); ++i) q += w[i] * std::pow(kept[i] - swv / sw, 2);
  const double k = static_cast<double>(w.size());
  const double tau2 = k > 1 ? std::max(0.0, (q - (k - 1)) / (sw - sw2 / sw)) : 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = 1.0 / (1.0 / w[i] + tau2);
  for (int pass = 0; pass < 4 && w.size() >= 2; ++pass) {
    double total = 0;
    for (double x : w) total += x;
    for (double& x : w)
      if (x > 0.5 * total) x = total - x;  // the sum of the others
  }
  double num = 0, den = 0;
  for (std::size_t i = 0; i < w.size(); ++i) num += w[i] * kept[i], den += w[i];
  out->value = num / den;
  return den > 0;
}

}  // namespace

std::vector<std::string> StartFromLinearTheory(const dynamics::AeroDatabase<double>& start,
                                               const std::vector<LinearReduction>& shots,
                                               std::vector<FreeCoefficient>* free) {
  std::vector<std::string> notes;
  for (FreeCoefficient& f : *free) {
    using Form = dynamics::Curve<double>::Form;
    const dynamics::Curve<double>& curve = CurveOf(start, f.curve);
    const bool in_angle = curve.argument == dynamics::CurveArgument::kAlphaTotal ||
                          curve.argument == dynamics::CurveArgument::kAlpha;
    const bool mach_rows = curve.form == Form::kPolynomialMach &&
                           (in_angle || curve.argument == dynamics::CurveArgument::kNone);
    const bool simple =
        curve.form == Form::kConstant || (curve.form == Form::kPolynomial && in_angle) || mach_rows;
    if (!simple) continue;
    const std::size_t per = curve.CoefficientsPerMach();
    for (std::size_t k = 0; k < f.terms.size(); ++k) {
      // A Mach table's term m * per + j starts from the shots whose launch Mach is
      // nearest to its node m.
      const int j = mach_rows ? f.terms[k] % static_cast<int>(per) : f.terms[k];
      const std::size_t node = mach_rows ? static_cast<std::size_t>(f.terms[k]) / per : 0;
      const auto member = EstimateFor(f.curve, j);
      if (!member) continue;
      std::vector<const LinearReduction*> at_node;
      for (const LinearReduction& r : shots)
        if (!mach_rows || NearestNode(curve.mach_nodes, r.mach) == node) at_node.push_back(&r);
      RobustMean mean;
      if (!WeightedMeanOf(at_node, member, &mean)) continue;
      const double value = mean.value;
      const double now = f.initial[k];
      const bool missing = now == 0.0;
      const bool far = std::abs(now - value) > 0.5 * std::abs(value);
      if (!missing && !far) continue;
      if (!(value >= f.lower[k] && value <= f.upper[k])) continue;
      char line[200];
      std::snprintf(line, sizeof line, "%s starts from linear theory: %.6g (%s %.6g)",
                    f.Name(k).c_str(), value,
                    missing ? "start missing, was" : "start 50 % off:", now);
      std::string note = line;
      if (!mean.outliers.empty()) {
        note += "; outliers left out:";
        for (const std::string& o : mean.outliers) note += " " + o;
      }
      notes.push_back(note);
      f.initial[k] = value;
    }
  }
  return notes;
}

}  // namespace aerofit::estimation

// One aerodynamic coefficient as a function of a wind angle and/or Mach number:
// a constant, a polynomial in the angle, a C1 table in the angle or in Mach, a
// C1 table in (Mach, angle), or a polynomial in the angle whose coefficients are
// C1 tables in Mach (a campaign's shared Mach table). Templated on the scalar of its values, so the
// polynomial coefficients and table nodes can be fitted parameters.
#pragma once

#include <string>
#include <vector>

#include "aerofit/dynamics/hermite.hpp"
#include "aerofit/dynamics/scalar.hpp"

namespace aerofit::dynamics {

/// A fit's term index from this on names the Mach slope of coefficient
/// (index - kMachSlopeTerm) of a constant or polynomial (Curve::mach_slopes).
inline constexpr int kMachSlopeTerm = 1000;

/// The independent variable of a coefficient curve. Angles are in radians.
enum class CurveArgument { kNone, kAlpha, kBeta, kAlphaTotal, kMach };

/// The flow quantities a curve may be evaluated at.
template <typename T>
struct CurvePoint {
  T alpha_rad;
  T beta_rad;
  T alpha_total_rad;
  T mach;
};

template <typename T>
struct Curve {
  enum class Form { kConstant, kPolynomial, kTable, kTableMach, kPolynomialMach };

  Form form = Form::kConstant;
  CurveArgument argument = CurveArgument::kNone;
  /// kConstant: one value; kPolynomial: c0, c1, ... in powers of the argument (rad).
  /// kPolynomialMach: one row c0, c1, ... per Mach node, row-major (mach_nodes.size()
  /// x coefficients_per_mach); argument kNone for a constant of Mach.
  std::vector<T> coefficients{T(0)};
  /// kTable: nodes of the argument (rad, or Mach); kTableMach: nodes of the angle.
  std::vector<double> nodes;
  /// kTableMach and kPolynomialMach: Mach nodes.
  std::vector<double> mach_nodes;
  /// Table values: nodes.size() of them, or mach_nodes.size() x nodes.size()
  /// row-major (one row per Mach node) for kTableMach.
  std::vector<T> values;
  /// Mach derivatives of a constant's or polynomial's coefficients within a Mach
  /// group (DREV-TM-9703's C_XM, C_maM): coefficient k is
  /// coefficients[k] + mach_slopes[k] (M - mach_reference). Empty: none.
  std::vector<T> mach_slopes;
  double mach_reference = 0.0;

  static Curve Constant(const T& c) {
    Curve k;
    k.coefficients = {c};
    return k;
  }
  static Curve Polynomial(CurveArgument arg, std::vector<T> c) {
    Curve k;
    k.form = Form::kPolynomial;
    k.argument = arg;
    k.coefficients = std::move(c);
    return k;
  }
  static Curve Table(CurveArgument arg, std::vector<double> x, std::vector<T> y) {
    Curve k;
    k.form = Form::kTable;
    k.argument = arg;
    k.nodes = std::move(x);
    k.values = std::move(y);
    return k;
  }

  /// kPolynomialMach: the number of polynomial coefficients at each Mach node.
  std::size_t CoefficientsPerMach() const {
    return mach_nodes.empty() ? coefficients.size() : coefficients.size() / mach_nodes.size();
  }

  /// Structurally zero (a double constant or polynomial of zeros), so the term can be
  /// skipped. Never true for Jet values: a fitted coefficient that starts at zero
  /// still carries a derivative.
  bool IsZero() const {
    if constexpr (!std::is_same_v<T, double>) return false;
    if (form != Form::kConstant && form != Form::kPolynomial) return false;
    for (const T& c : coefficients)
      if (ScalarPart(c) != 0.0) return false;
    for (const T& c : mach_slopes)
      if (ScalarPart(c) != 0.0) return false;
    return true;
  }

  template <typename X>
  static X ArgumentValue(CurveArgument arg, const CurvePoint<X>& p) {
    switch (arg) {
      case CurveArgument::kAlpha:
        return p.alpha_rad;
      case CurveArgument::kBeta:
        return p.beta_rad;
      case CurveArgument::kAlphaTotal:
        return p.alpha_total_rad;
      case CurveArgument::kMach:
        return p.mach;
      case CurveArgument::kNone:
        break;
    }
    return X(0);
  }

  /// Value at the flow point. X is the scalar of the state (T itself, or double
  /// state with Jet-valued coefficients promoted by the caller).
  template <typename X>
  AEROFIT_ALWAYS_INLINE T Evaluate(const CurvePoint<X>& p) const {
    // The constant and polynomial paths are kept small so they inline into the
    // right-hand side; tables go through an out-of-line call.
    if (!mach_slopes.empty()) return EvaluateWithMachSlopes(p);
    if (form == Form::kConstant) return coefficients[0];
    if (form == Form::kPolynomial) {
      const X x = ArgumentValue(argument, p);
      const T* c = coefficients.data();
      std::size_t k = coefficients.size() - 1;
      T acc = c[k];
      while (k-- > 0) acc = acc * x + c[k];
      return acc;
    }
    return EvaluateTable(p);
  }

  /// The constant or polynomial with each coefficient moved by its Mach slope.
  template <typename X>
  [[gnu::noinline]] T EvaluateWithMachSlopes(const CurvePoint<X>& p) const {
    const X dm = p.mach - mach_reference;
    if (form == Form::kConstant) return coefficients[0] + mach_slopes[0] * dm;
    const X x = ArgumentValue(argument, p);
    std::size_t k = coefficients.size() - 1;
    T acc = coefficients[k] + mach_slopes[k] * dm;
    while (k-- > 0) acc = acc * x + (coefficients[k] + mach_slopes[k] * dm);
    return acc;
  }

  template <typename X>
  [[gnu::noinline]] T EvaluateTable(const CurvePoint<X>& p) const {
    const X x = ArgumentValue(argument, p);
    if (form == Form::kTable) return HermiteEvaluate(nodes, values.data(), x);
    if (form == Form::kPolynomialMach) return EvaluatePolynomialMach(p, x);
    // kTableMach: tensor-product C1 Hermite, along the angle at every Mach node,
    // then along Mach.
    std::vector<T> at_mach(mach_nodes.size());
    for (std::size_t m = 0; m < mach_nodes.size(); ++m)
      at_mach[m] = HermiteEvaluate(nodes, values.data() + m * nodes.size(), x);
    return HermiteEvaluate(mach_nodes, at_mach.data(), p.mach);
  }

  /// kPolynomialMach: the polynomial at the Mach nodes the C1 interpolation reads
  /// (the interval's two ends and the neighbours of their slope estimates), then
  /// interpolated in Mach. Interpolation is linear in the node values, so this equals
  /// the polynomial of the interpolated coefficients. Outside the Mach nodes the end
  /// row is held, as for every table.
  template <typename X>
  T EvaluatePolynomialMach(const CurvePoint<X>& p, const X& x) const {
    const std::size_t n = mach_nodes.size(), per = CoefficientsPerMach();
    auto at_node = [&](std::size_t m) {
      const T* c = coefficients.data() + m * per;
      std::size_t k = per - 1;
      T acc = c[k];
      while (k-- > 0) acc = acc * x + c[k];
      return acc;
    };
    if (n == 1) return at_node(0);
    const double ms = ScalarPart(p.mach);
    if (ms <= mach_nodes.front()) return at_node(0);
    if (ms >= mach_nodes.back()) return at_node(n - 1);
    const std::size_t i = HermiteInterval(mach_nodes, ms);
    // HermiteSlope at i reads i-1..i+1 (0..2 at the first node), at i+1 reads
    // i..i+2 (n-3..n-1 at the last).
    const std::size_t first = (i == 0 || n < 3) ? 0 : std::min(i - 1, n - 3);
    const std::size_t last = std::min(n - 1, std::max<std::size_t>(i + 2, n < 3 ? 1 : 2));
    std::vector<T> row(n, T(0));
    for (std::size_t m = first; m <= last; ++m) row[m] = at_node(m);
    return HermiteEvaluate(mach_nodes, row.data(), p.mach);
  }

  /// The same curve with values in another scalar type (double -> Jet).
  template <typename U>
  Curve<U> cast() const {
    Curve<U> k;
    k.form = static_cast<typename Curve<U>::Form>(form);
    k.argument = argument;
    k.coefficients.clear();
    for (const T& c : coefficients) k.coefficients.push_back(U(c));
    k.nodes = nodes;
    k.mach_nodes = mach_nodes;
    for (const T& v : values) k.values.push_back(U(v));
    for (const T& v : mach_slopes) k.mach_slopes.push_back(U(v));
    k.mach_reference = mach_reference;
    return k;
  }

  /// Checks shape: non-empty coefficients, strictly increasing nodes, sizes match.
  bool IsValid(std::string* error) const {
    auto fail = [&](const char* m) {
      if (error) *error = m;
      return false;
    };
    auto increasing = [](const std::vector<double>& x) {
      for (std::size_t i = 1; i < x.size(); ++i)
        if (!(x[i] > x[i - 1])) return false;
      return true;
    };
    if (!mach_slopes.empty() && ((form != Form::kConstant && form != Form::kPolynomial) ||
                                 mach_slopes.size() != coefficients.size()))
      return fail("Mach slopes need a constant or polynomial, one slope per coefficient");
    switch (form) {
      case Form::kConstant:
      case Form::kPolynomial:
        if (coefficients.empty()) return fail("no coefficients");
        if (form == Form::kPolynomial && argument == CurveArgument::kNone)
          return fail("polynomial without an argument");
        return true;
      case Form::kTable:
        if (nodes.size() < 2) return fail("a table needs at least 2 nodes");
        if (!increasing(nodes)) return fail("table nodes are not strictly increasing");
        if (values.size() != nodes.size()) return fail("table values and nodes differ in number");
        return true;
      case Form::kTableMach:
        if (nodes.size() < 2 || mach_nodes.size() < 2)
          return fail("a (Mach, angle) table needs at least 2 nodes in each");
        if (!increasing(nodes)) return fail("angle nodes are not strictly increasing");
        if (!increasing(mach_nodes)) return fail("Mach nodes are not strictly increasing");
        if (values.size() != nodes.size() * mach_nodes.size())
          return fail("table values do not fill the (Mach, angle) grid");
        return true;
      case Form::kPolynomialMach:
        if (mach_nodes.empty()) return fail("a Mach table of coefficients needs Mach nodes");
        if (!increasing(mach_nodes)) return fail("Mach nodes are not strictly increasing");
        if (coefficients.empty() || coefficients.size() % mach_nodes.size() != 0)
          return fail("give the same number of coefficients at every Mach node");
        if (argument == CurveArgument::kMach) return fail("a Mach table of a polynomial in Mach");
        if (argument == CurveArgument::kNone && CoefficientsPerMach() != 1)
          return fail("a polynomial without an argument");
        return true;
    }
    return true;
  }
};

}  // namespace aerofit::dynamics

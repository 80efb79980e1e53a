// Smoothness regularisation of a fitted table: for every three neighbouring free
// nodes v_{i-1}, v_i, v_{i+1} along Mach (or along the angle of a table in an
// angle), the residual
//     w * h_mean * ((v_{i+1} - v_i) / h_i - (v_i - v_{i-1}) / h_{i-1}),
// h the node spacings, h_mean their mean: w times the second difference (v'' h^2
// for a uniform table), so a straight run of nodes costs nothing and a node the
// data cannot see takes the value its neighbours' line gives. Linear in the
// parameters: the Jacobian is a constant matrix.
#pragma once

#include <ceres/ceres.h>

#include <vector>

#include "aerofit/estimation/toolkit/free_coefficients.hpp"

namespace aerofit::estimation {

/// One row of the regularisation: three positions in the free block and weights.
struct SmoothnessRow {
  int k[3];
  double weight[3];
};

/// The rows for free curve `f` of `db` (none for a polynomial or constant), w the
/// regularisation weight. For a (Mach, angle) table the rows run along Mach at each
/// angle node.
inline std::vector<SmoothnessRow> SmoothnessRows(const FreeCoefficient& f,
                                                 const dynamics::AeroDatabase<double>& db,
                                                 double w) {
  using Form = dynamics::Curve<double>::Form;
  const auto& curve = CurveOf(db, f.curve);
  std::vector<SmoothnessRow> rows;
  if (curve.form != Form::kTable && curve.form != Form::kTableMach) return rows;
  const bool two_d = curve.form == Form::kTableMach;
  const std::vector<double>& along = two_d ? curve.mach_nodes : curve.nodes;
  const int stride = two_d ? static_cast<int>(curve.nodes.size()) : 1;
  const int inner = two_d ? static_cast<int>(curve.nodes.size()) : 1;
  auto position = [&](int term) {
    for (std::size_t k = 0; k < f.terms.size(); ++k)
      if (f.terms[k] == term) return static_cast<int>(k);
    return -1;
  };
  for (int j = 0; j < inner; ++j)
    for (std::size_t i = 1; i + 1 < along.size(); ++i) {
      const int a = position(static_cast<int>((i - 1) * stride + j));
      const int b = position(static_cast<int>(i * stride + j));
      const int c = position(static_cast<int>((i + 1) * stride + j));
      if (a < 0 || b < 0 || c < 0) continue;
      const double h0 = along[i] - along[i - 1], h1 = along[i + 1] - along[i];
      const double hm = 0.5 * (h0 + h1);
      rows.push_back({{a, b, c}, {w * hm / h0, -w * hm * (1.0 / h0 + 1.0 / h1), w * hm / h1}});
    }
  return rows;
}

/// The rows for a block that is a whole profile at `nodes` (increasing): a wind's
/// north, east or down values in altitude, w the weight (1 / the second
/// difference's 1-sigma).
inline std::vector<SmoothnessRow> ProfileSmoothnessRows(const std::vector<double>& nodes,
                                                        double w) {
  std::vector<SmoothnessRow> rows;
  for (std::size_t i = 1; i + 1 < nodes.size(); ++i) {
    const double h0 = nodes[i] - nodes[i - 1], h1 = nodes[i + 1] - nodes[i];
    const double hm = 0.5 * (h0 + h1);
    const int k = static_cast<int>(i);
    rows.push_back(
        {{k - 1, k, k + 1}, {w * hm / h0, -w * hm * (1.0 / h0 + 1.0 / h1), w * hm / h1}});
  }
  return rows;
}

class SmoothnessResidual final : public ceres::CostFunction {
 public:
  SmoothnessResidual(std::vector<SmoothnessRow> rows, int block_size) : rows_(std::move(rows)) {
    mutable_parameter_block_sizes()->push_back(block_size);
    set_num_residuals(static_cast<int>(rows_.size()));
  }
  bool Evaluate(double const* const* p, double* r, double** jacobians) const override {
    const int n = parameter_block_sizes()[0];
    for (std::size_t i = 0; i < rows_.size(); ++i) {
      r[i] = 0.0;
      for (int t = 0; t < 3; ++t) r[i] += rows_[i].weight[t] * p[0][rows_[i].k[t]];
    }
    if (jacobians && jacobians[0]) {
      std::fill(jacobians[0], jacobians[0] + rows_.size() * n, 0.0);
      for (std::size_t i = 0; i < rows_.size(); ++i)
        for (int t = 0; t < 3; ++t) jacobians[0][i * n + rows_[i].k[t]] = rows_[i].weight[t];
    }
    return true;
  }

 private:
  std::vector<SmoothnessRow> rows_;
};

}  // namespace aerofit::estimation

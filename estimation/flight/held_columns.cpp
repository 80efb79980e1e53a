#include "estimation/flight/held_columns.hpp"

#include <algorithm>

namespace aerofit::estimation {

HeldLayout LayoutWithoutHeld(const ceres::Problem& problem, const std::vector<double*>& order,
                             const std::map<const double*, std::vector<int>>& held) {
  HeldLayout l;
  for (double* b : order) {
    const auto it = held.find(b);
    const std::vector<int> h = it == held.end() ? std::vector<int>{} : it->second;
    l.first_column[b] = l.full_size;
    if (problem.IsParameterBlockConstant(b)) {
      // Held whole: no manifold (a segment state is never held whole).
      const int size = problem.ParameterBlockSize(b);
      for (int i = 0; i < size; ++i) l.held.push_back(true);
      l.full_size += size;
      continue;
    }
    // A held component's tangent coordinate is its index: a SubsetManifold on a plain
    // block, or on the first 9 (Euclidean) of a state's 12.
    const int full = problem.ParameterBlockTangentSize(b) + static_cast<int>(h.size());
    std::vector<int>& cols = l.block_columns[b];
    for (int i = 0; i < full; ++i) {
      const bool is_held = std::find(h.begin(), h.end(), i) != h.end();
      l.held.push_back(is_held);
      if (!is_held) {
        cols.push_back(l.full_size + i);
        l.full_column.push_back(l.full_size + i);
      }
    }
    l.full_size += full;
    l.free_blocks.push_back(b);
  }
  return l;
}

Identifiability ExpandToFullLayout(const Identifiability& r, const HeldLayout& l) {
  if (!r.ok) return r;
  Identifiability a;
  a.ok = true;
  const int n = l.full_size;
  a.null.assign(n, false);
  a.sigma.assign(n, 0.0);
  const int m = static_cast<int>(l.full_column.size());
  for (int j = 0; j < m; ++j) {
    a.null[l.full_column[j]] = r.null[j];
    a.sigma[l.full_column[j]] = r.sigma[j];
  }
  if (r.covariance.size() > 0) {
    a.covariance = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j)
        a.covariance(l.full_column[i], l.full_column[j]) = r.covariance(i, j);
  }
  return a;
}

}  // namespace aerofit::estimation

// The covariance's layout with held components (ReconstructOptions::priors with
// held): Ceres' tangent space has no column for a component on a SubsetManifold or
// a block set constant, so the Jacobian is analysed without them and the result put
// back in the full layout (12 per segment state, 3 per bias...), a held component
// determined with no variance. Internal to the estimation library.
#pragma once

#include <ceres/problem.h>

#include <map>
#include <vector>

#include "estimation/toolkit/identifiability.hpp"

namespace aerofit::estimation {

struct HeldLayout {
  std::vector<double*> free_blocks;  // the blocks of the order that are not constant
  std::vector<int> full_column;      // per column of their tangent space, its full column
  int full_size = 0;
  std::vector<bool> held;  // per full column
  /// Per block of the order: its first full column, and the full column of each of
  /// its tangent coordinates in the problem (none for a constant block).
  std::map<const double*, int> first_column;
  std::map<const double*, std::vector<int>> block_columns;
};

/// The layout of `order` (each block with its tangent size before the holds) in
/// `problem`, whose blocks carry the holds `held` (components per block).
HeldLayout LayoutWithoutHeld(const ceres::Problem& problem, const std::vector<double*>& order,
                             const std::map<const double*, std::vector<int>>& held);

/// An analysis of `layout.free_blocks` in the full layout: a held column determined,
/// sigma 0, no covariance.
Identifiability ExpandToFullLayout(const Identifiability& reduced, const HeldLayout& layout);

}  // namespace aerofit::estimation

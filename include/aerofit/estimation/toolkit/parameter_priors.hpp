// Holds and Gaussian priors on the reconstruction's named scalar parameters
// (docs/reconstruct.md, "Priors and holds"): a free term, a gyro or accelerometer
// bias component, the density scale, a wind node, a component of a flight's initial
// state. A prior is one residual row (value - prior)/sigma in its own residual block,
// in the covariance like the smoothing rows and never a data degree of freedom; a
// hold fixes the parameter at its value (SetParameterBlockConstant, or a
// SubsetManifold for one component of a block).
#pragma once

#include <string>
#include <vector>

namespace aerofit::estimation {

struct ParameterPrior {
  std::string name;  // as PriorTargets names it, SI ("descent gyro bias q_rad_s")
  bool held = false;
  double value = 0.0;  // SI: the held value, or the prior's mean
  double sigma = 0.0;  // SI: the prior's 1-sigma (> 0, finite) unless held
};

/// Which determined a prior's parameter, from the posterior 1-sigma against the
/// prior's (both unscaled by the reduced chi-square): the data's share of the
/// information is 1 - (posterior/prior)^2. "data" when the ratio is below
/// kDataDeterminedRatio (the data carry more than 3/4 of the information), "prior"
/// above kPriorDeterminedRatio (less than 1/4), "data and prior" between.
inline constexpr double kDataDeterminedRatio = 0.5;
inline constexpr double kPriorDeterminedRatio = 0.8660254037844386;  // sqrt(3)/2

/// What became of one prior (not a hold) at the reconstruction's end point.
struct PriorOutcome {
  std::string name;
  double prior_value = 0.0, prior_sigma = 0.0;
  double value = 0.0;  // the estimate
  double sigma = 0.0;  // its 1-sigma as the other sigmas (scaled or not); NaN without covariance
  double sigma_ratio = 0.0;   // posterior/prior 1-sigma, unscaled; NaN without covariance
  std::string determined_by;  // "data", "prior", "data and prior"; empty without covariance
};

/// A parameter a prior or hold may name: its name (SI) and whether it can be held (an
/// Euler angle of the initial attitude cannot: it is no component of a block).
struct PriorTarget {
  std::string name;
  bool holdable = true;
};

}  // namespace aerofit::estimation

// Draws from a multivariate normal distribution N(mean, C), for Monte Carlo
// dispersions (`aerofit disperse`): x = mean + P^T L sqrt(D) z, z standard normal,
// from the pivoted LDL^T factorisation P C P^T = L D L^T. A positive semi-definite C
// (a fit's covariance with a term that only its correlations determine) has zero
// pivots, which draw nothing along their direction.
//
// Each sample has its own generator, seeded by (seed, sample index) only, so that
// sample i is the same numbers on any number of threads or MPI ranks.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <cstdint>
#include <random>
#include <string>

namespace aerofit::estimation {

/// A pivot below -kNegativePivotTolerance times the largest diagonal entry makes a
/// covariance "not positive semi-definite"; smaller negative pivots are rounding
/// (a covariance printed to 17 digits and read back) and are drawn as zero.
inline constexpr double kNegativePivotTolerance = 1e-12;

class GaussianDraws {
 public:
  GaussianDraws() = default;

  /// Factors `covariance` (symmetric). Returns false, with the reason in `error`,
  /// when it is not square, not finite, not symmetric (to 1e-12 of its scale) or
  /// not positive semi-definite.
  bool Factor(const Eigen::MatrixXd& covariance, std::string* error);

  int size() const { return static_cast<int>(sqrt_d_.size()); }

  /// mean + factor * z for z drawn standard normal from `rng`, size() of them.
  Eigen::VectorXd Draw(const Eigen::VectorXd& mean, std::mt19937_64* rng) const;

  /// The deviation for a given z (what Draw adds to the mean).
  Eigen::VectorXd Deviation(const Eigen::VectorXd& z) const;

 private:
  Eigen::MatrixXd l_;       // unit lower triangular
  Eigen::VectorXd sqrt_d_;  // sqrt of the pivots (0 for rounding-negative ones)
  Eigen::Transpositions<Eigen::Dynamic> transpositions_;  // P: C = P^T L D L^T P
};

/// The generator of sample `index` of a study seeded by `seed`.
std::mt19937_64 SampleGenerator(std::uint64_t seed, std::uint64_t index);

/// A standard normal draw. std::normal_distribution's algorithm is the library's
/// choice; this is the Box-Muller transform on the generator's own 53-bit uniforms,
/// so that a seed means the same numbers with any standard library.
double StandardNormal(std::mt19937_64* rng);

}  // namespace aerofit::estimation

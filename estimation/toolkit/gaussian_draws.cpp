#include "estimation/toolkit/gaussian_draws.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>

namespace aerofit::estimation {

bool GaussianDraws::Factor(const Eigen::MatrixXd& covariance, std::string* error) {
  const auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (covariance.rows() != covariance.cols()) return fail("the covariance is not square");
  if (!covariance.allFinite()) return fail("the covariance has a number that is not finite");
  const Eigen::Index n = covariance.rows();
  const double scale = n ? covariance.diagonal().cwiseAbs().maxCoeff() : 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (covariance(i, i) < 0.0)
      return fail("the covariance is not positive semi-definite: diagonal entry " +
                  std::to_string(i + 1) + " is negative");
  if ((covariance - covariance.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    return fail("the covariance is not symmetric");
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(covariance);
  if (ldlt.info() != Eigen::Success) return fail("the covariance could not be factored");
  const Eigen::VectorXd d = ldlt.vectorD();
  sqrt_d_.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    if (d(k) < -kNegativePivotTolerance * scale)
      return fail("the covariance is not positive semi-definite (a pivot of " +
                  std::to_string(d(k) / scale) + " times its largest variance)");
    sqrt_d_(k) = d(k) > 0.0 ? std::sqrt(d(k)) : 0.0;
  }
  l_ = ldlt.matrixL();
  // Eigen: C = P^T L D L^T P, P the product of the transpositions.
  transpositions_ = ldlt.transpositionsP();
  return true;
}

Eigen::VectorXd GaussianDraws::Deviation(const Eigen::VectorXd& z) const {
  // y = L sqrt(D) z as plain loops in one order: Eigen's vectorised product peels the
  // rows before a 32-byte boundary, so its sums (and fused multiply-adds) would
  // depend on where malloc put the vectors (docs/decisions.md, "Last digits of a
  // fit"), and the same seed must give the same draws in any process.
  const Eigen::Index n = z.size();
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double sum = 0.0;
    for (Eigen::Index k = 0; k <= i; ++k) sum += l_(i, k) * (sqrt_d_(k) * z(k));
    y(i) = sum;
  }
  return transpositions_.transpose() * y;  // covariance P^T L D L^T P = C
}

Eigen::VectorXd GaussianDraws::Draw(const Eigen::VectorXd& mean, std::mt19937_64* rng) const {
  Eigen::VectorXd z(size());
  for (int k = 0; k < size(); ++k) z(k) = StandardNormal(rng);
  return mean + Deviation(z);
}

std::mt19937_64 SampleGenerator(std::uint64_t seed, std::uint64_t index) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32)};
  return std::mt19937_64(seq);
}

namespace {
// A uniform in (0, 1): 53 random bits, never 0 (the logarithm below).
double OpenUniform(std::mt19937_64* rng) {
  return (static_cast<double>((*rng)() >> 11) + 0.5) * 0x1.0p-53;
}
}  // namespace

double StandardNormal(std::mt19937_64* rng) {
  // Box-Muller, one of the pair: simpler than keeping the second, and the cost of a
  // draw is nothing against a replay.
  const double u1 = OpenUniform(rng), u2 = OpenUniform(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace aerofit::estimation

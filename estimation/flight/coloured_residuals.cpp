#include "estimation/flight/coloured_residuals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "estimation/toolkit/parallel_for.hpp"

namespace aerofit::estimation {

SeriesColour AnalyseSeriesColour(const std::vector<double>& v, int max_lag) {
  SeriesColour c;
  const int n = static_cast<int>(v.size());
  c.count = n;
  auto r = [&](int k) {
    double s = 0.0;
    for (int i = 0; i + k < n; ++i) s += v[i] * v[i + k];
    return s / n;  // the biased estimate: its Toeplitz matrix is positive semi-definite
  };
  if (n == 0) {
    c.lag1_autocorrelation = std::numeric_limits<double>::quiet_NaN();
    return c;
  }
  const double r0 = r(0);
  c.autocovariance.push_back(r0);
  if (n < 2 || !(r0 > 0.0)) {
    c.lag1_autocorrelation = n < 2 ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    return c;
  }
  c.lag1_autocorrelation = r(1) / r0;
  // Lags up to the first inside the white band: a white series' sample
  // autocorrelations are ~N(0, 1/N), so |r(k)| < 2/sqrt(N) is indistinguishable
  // from zero at 95 %; summing further lags adds only their sampling noise.
  const double band = 2.0 / std::sqrt(static_cast<double>(n));
  const int last = std::min(max_lag, n - 1);
  for (int k = 1; k <= last; ++k) {
    const double rk = r(k);
    if (std::abs(rk / r0) < band) break;
    c.autocovariance.push_back(rk);
    c.lags = k;
    c.mean_variance_factor += 2.0 * rk / r0;
  }
  return c;
}

ColouredVariances ColouredResidualVariances(const ceres::CRSMatrix& jacobian,
                                            const Eigen::MatrixXd& p,
                                            const std::vector<int>& columns,
                                            const std::vector<ResidualSeries>& series,
                                            double white_rows_variance, int threads) {
  const int m = static_cast<int>(columns.size());
  const int n_series = static_cast<int>(series.size());
  ColouredVariances out;
  out.variance.assign(m, std::numeric_limits<double>::quiet_NaN());
  out.dominant_series.assign(m, -1);
  if (m == 0 || p.rows() != jacobian.num_cols) return out;
  // The rows of P asked for, as columns of ps (P is symmetric): the influence of row
  // i on the parameters is g_i = P_S J_i^T, a sum over the row's non-zeros.
  Eigen::MatrixXd ps(m, p.cols());
  for (int a = 0; a < m; ++a) ps.row(a) = p.row(columns[a]);
  auto influence = [&](const std::vector<int>& rows, Eigen::MatrixXd* g) {
    g->setZero(m, static_cast<Eigen::Index>(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i)
      for (int e = jacobian.rows[rows[i]]; e < jacobian.rows[rows[i] + 1]; ++e)
        g->col(static_cast<Eigen::Index>(i)).noalias() +=
            jacobian.values[e] * ps.col(jacobian.cols[e]);
  };
  // The white rows: every row in no series.
  std::vector<char> in_series(jacobian.num_rows, 0);
  for (const auto& s : series)
    for (int r : s.rows) in_series[r] = 1;
  std::vector<int> white;
  for (int r = 0; r < jacobian.num_rows; ++r)
    if (!in_series[r]) white.push_back(r);
  // Per series (and the white rows last) its contribution to every variance.
  std::vector<Eigen::VectorXd> part(n_series + 1, Eigen::VectorXd::Zero(m));
  ParallelFor(n_series + 1, threads, [&](int s) {
    Eigen::MatrixXd g;
    if (s == n_series) {
      influence(white, &g);
      part[s] = white_rows_variance * g.array().square().rowwise().sum().matrix();
      return;
    }
    const ResidualSeries& rs = series[s];
    const std::vector<double>& r = rs.colour.autocovariance;
    if (rs.rows.empty() || r.empty()) return;
    influence(rs.rows, &g);
    const Eigen::Index n = g.cols();
    Eigen::VectorXd c = r[0] * g.array().square().rowwise().sum().matrix();
    for (int k = 1; k < static_cast<int>(r.size()) && k < n; ++k)
      c += (2.0 * r[k]) *
           (g.leftCols(n - k).array() * g.rightCols(n - k).array()).rowwise().sum().matrix();
    part[s] = c.cwiseMax(0.0);
  });
  for (int a = 0; a < m; ++a) {
    double sum = 0.0, largest = -1.0;
    for (int s = 0; s <= n_series; ++s) {
      sum += part[s][a];
      if (part[s][a] > largest) {
        largest = part[s][a];
        out.dominant_series[a] = s == n_series ? -1 : s;
      }
    }
    out.variance[a] = sum;
  }
  return out;
}

}  // namespace aerofit::estimation

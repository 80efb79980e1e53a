// Parameter variances corrected for coloured (autocorrelated) residuals, by Morelli
// and Klein's method (Aircraft System Identification: Theory and Practice, 2006,
// ch. 6; SIDPAC's m_colores):
//   Cov = M^-1 [ sum_i sum_j J_i^T R_vv(i - j) J_j ] M^-1,   M = J^T W J,
// with J_i the Jacobian row of the i-th (normalised) residual and R_vv the residuals'
// autocorrelation, estimated from the residuals themselves, per series (one channel
// of one flight in time order), series taken as uncorrelated with one another. The
// FFT-free O(N * max lag) form: the lag sum is truncated per series at the first lag
// whose sample autocorrelation is inside the 95 % band of a white series,
// |r(k)| < 2 / sqrt(N), and never beyond kColouredMaxLag (docs/reconstruct.md,
// "Verdict per channel").
#pragma once

#include <ceres/crs_matrix.h>

#include <Eigen/Core>
#include <vector>

namespace aerofit::estimation {

/// The most lags summed per series: 1 s at 100 Hz. An AR(1) series of coefficient
/// 0.95 (correlation time 20 samples) falls inside the white band (2 / sqrt(6000))
/// after 70 lags; a residual correlated over more than this is a misfit that the
/// RMS and lag-1 autocorrelation already show, and its truncated correction is a
/// lower bound.
inline constexpr int kColouredMaxLag = 100;

/// One series' colour: the biased autocovariance estimate
/// R(k) = (1/N) sum_{i} v_i v_{i+k} (k = 0 .. lags; not mean-removed: a residual
/// with a mean is a misfit and should look coloured), the lag-1 autocorrelation
/// R(1)/R(0), and the factor by which the variance of the series' mean grows for its
/// colour, 1 + 2 sum_{k=1}^{lags} R(k)/R(0) ((1 + rho)/(1 - rho) for AR(1)).
struct SeriesColour {
  int count = 0;
  int lags = 0;                        // lags 1 .. lags summed (0: white at lag 1)
  std::vector<double> autocovariance;  // R(0) .. R(lags)
  double lag1_autocorrelation = 0.0;   // NaN with fewer than 2 samples
  double mean_variance_factor = 1.0;
};

/// The colour of the series `v` (in time order), truncated as above at `max_lag`.
SeriesColour AnalyseSeriesColour(const std::vector<double>& v, int max_lag = kColouredMaxLag);

/// One series: the rows of the Jacobian its residuals are, in time order, and its
/// colour (AnalyseSeriesColour of those residuals).
struct ResidualSeries {
  std::vector<int> rows;
  SeriesColour colour;
};

struct ColouredVariances {
  std::vector<double> variance;  // per column asked for; NaN where p gives none
  /// Per column: the series contributing most to it (-1: the white rows).
  std::vector<int> dominant_series;
};

/// The corrected variances of the parameters `columns` of `jacobian` (normalised
/// residual rows, tangent-space columns). `p` is the (pseudo-)inverse of the whole
/// J^T J (n x n, unscaled). Rows in no series (continuity, smoothing) count as white
/// with variance `white_rows_variance` (the scale the white-noise covariance applies
/// to every row), so that white series of that variance give exactly the white-noise
/// covariance. A series' contribution that the truncated autocovariance makes
/// negative is taken as zero. Runs the series on `threads` threads.
ColouredVariances ColouredResidualVariances(const ceres::CRSMatrix& jacobian,
                                            const Eigen::MatrixXd& p,
                                            const std::vector<int>& columns,
                                            const std::vector<ResidualSeries>& series,
                                            double white_rows_variance, int threads);

}  // namespace aerofit::estimation

// The reconstruction's covariance and estimates: every parameter in the tangent
// space (the free terms, then per flight its biases, the IMU's scale factors and time
// offsets, density scale, wind nodes and segment states), which ones the data alone or only the
// smoothing determine, and the reported values, sigmas and correlations.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "estimation/flight/flight_stages.hpp"
#include "estimation/flight/held_columns.hpp"
#include "estimation/flight/named_scalars.hpp"
#include "estimation/toolkit/identifiability.hpp"
#include "estimation/toolkit/parallel_for.hpp"
#include "estimation/toolkit/parameter_estimates.hpp"

namespace aerofit::estimation {

namespace {

/// Each prior's estimate and posterior 1-sigma: the residual row r = (g - value)/sigma
/// has the gradient J_r in its block's tangent space, so var(g) = sigma^2 J_r C J_r^T.
/// `cov` is the full-layout covariance (scaled by `scale` = the reduced chi-square when
/// the sigmas are), null without one.
std::vector<PriorOutcome> PriorOutcomes(const ReconstructOptions& o, FlightProblem& p,
                                        const HeldLayout& layout, const Eigen::MatrixXd* cov,
                                        double scale) {
  std::vector<PriorOutcome> out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const FlightProblem::PriorBlock& pb : p.prior_blocks) {
    const ParameterPrior& pr = o.priors[pb.prior];
    PriorOutcome po;
    po.name = pr.name;
    po.prior_value = pr.value;
    po.prior_sigma = pr.sigma;
    po.sigma = po.sigma_ratio = nan;
    const auto cols = layout.block_columns.find(pb.block);
    const int t = cols == layout.block_columns.end() ? 0 : static_cast<int>(cols->second.size());
    std::vector<double> row(std::max(1, t), 0.0);
    double* jacobians[1] = {row.data()};
    double r = 0.0;
    const bool ok =
        p.problem->EvaluateResidualBlock(pb.id, false, nullptr, &r, t > 0 ? jacobians : nullptr);
    po.value = pr.value + pr.sigma * r;  // g itself (an angle: the prior's value + the wrap)
    if (ok && cov != nullptr && t > 0) {
      double var = 0.0;
      for (int a = 0; a < t; ++a)
        for (int b = 0; b < t; ++b)
          var += row[a] * (*cov)(cols->second[a], cols->second[b]) * row[b];
      var = std::max(0.0, var);
      po.sigma = pr.sigma * std::sqrt(var);
      po.sigma_ratio = std::sqrt(var / scale);
      po.determined_by = po.sigma_ratio < kDataDeterminedRatio    ? "data"
                         : po.sigma_ratio > kPriorDeterminedRatio ? "prior"
                                                                  : "data and prior";
    }
    out.push_back(po);
  }
  return out;
}

}  // namespace

FlightCovariance FlightEstimates(FlightStart& s, const std::vector<FreeCoefficient>& free,
                                 const ReconstructOptions& o, FlightProblem& p,
                                 ReconstructResult* result) {
  ReconstructResult& res = *result;
  const std::vector<FlightMeasurements>& flights = s.flights;
  std::vector<FlightBlocks>& fb = s.blocks;
  const auto cov0 = std::chrono::steady_clock::now();
  FlightCovariance out;
  std::vector<double*> order;
  std::vector<std::string> names;
  out.density_column.assign(flights.size(), -1);
  out.wind_first_column.assign(flights.size(), {-1, -1, -1});
  out.state_first_column.resize(flights.size());
  for (std::size_t f = 0; f < free.size(); ++f) {
    order.push_back(s.aero[f].data());
    for (std::size_t k = 0; k < free[f].terms.size(); ++k) names.push_back(free[f].Name(k));
  }
  for (std::size_t f = 0; f < flights.size(); ++f) {
    const std::string id = flights[f].id;
    if (o.gyro_bias) {
      order.push_back(fb[f].gyro.data());
      for (const char* a : {"p", "q", "r"}) names.push_back(id + " gyro bias " + a + "_rad_s");
    }
    if (o.accel_bias) {
      order.push_back(fb[f].accel.data());
      for (const char* a : {"x", "y", "z"}) names.push_back(id + " accel bias " + a + "_m_s2");
    }
    // The IMU's scale factors and time offsets (sensor axes), as the summary names
    // them.
    if (o.imu.gyro_scale_free) {
      order.push_back(fb[f].gyro_scale.data());
      for (const char* a : {"p", "q", "r"}) names.push_back(id + " gyro scale " + a);
    }
    if (o.imu.accel_scale_free) {
      order.push_back(fb[f].accel_scale.data());
      for (const char* a : {"x", "y", "z"}) names.push_back(id + " accel scale " + a);
    }
    if (o.imu.gyro_time_offset.free) {
      order.push_back(&fb[f].gyro_time_offset_s);
      names.push_back(id + " gyro time offset_s");
    }
    if (o.imu.accel_time_offset.free) {
      order.push_back(&fb[f].accel_time_offset_s);
      names.push_back(id + " accel time offset_s");
    }
    if (o.density_scale) {
      out.density_column[f] = static_cast<int>(names.size());
      order.push_back(&fb[f].density);
      names.push_back(id + " density scale");
    }
    for (int c = 0; c < 3 && FreeWindComponents(o) > 0; ++c) {
      if (!o.wind_free[c]) continue;
      out.wind_first_column[f][c] = static_cast<int>(names.size());
      order.push_back(fb[f].wind[c].data());
      for (double h : o.wind_altitude_m) names.push_back(WindNodeName(id, c, h));
    }
    if (o.static_k_free) {
      order.push_back(fb[f].static_k.data());
      for (int k = 0; k < StaticKParameters(o); ++k)
        names.push_back(StaticSourceKName(id, StaticSourceOf(o), k));
    }
    if (o.gnss_latency_free) {
      order.push_back(&fb[f].gnss_latency);
      names.push_back(id + " GNSS latency_s");
    }
    for (std::size_t k = 0; k < fb[f].states.size(); ++k) {
      out.state_first_column[f].push_back(static_cast<int>(names.size()));
      order.push_back(fb[f].states[k].data());
      for (int i = 0; i < 12; ++i)
        names.push_back(id + " segment " + std::to_string(k + 1) + " state " + std::to_string(i));
    }
  }
  // The held components have no column in the problem's tangent space: the analysis
  // is of the others, and its result put back in the full layout, a held component
  // determined with no variance (held_columns.hpp).
  const HeldLayout layout = LayoutWithoutHeld(*p.problem, order, s.held);
  // With the smoothing and the priors (all residual blocks) and from the data alone:
  // a term only the smoothing determines is "held by the regularisation", one only
  // its prior determines "held by its prior". The Jacobian is kept for the
  // coloured-residual correction (flight_verdict.cpp), its columns put in the full
  // layout too (a held column is empty).
  const ResidualSeriesSet series = ResidualSeriesOf(s, p, &res);
  ceres::CRSMatrix jacobian;
  WithAndWithoutSmoothing analyses = AnalyseJacobianWithAndWithoutSmoothing(
      *p.problem, layout.free_blocks, p.data_blocks, ThreadCount(o.threads), &jacobian);
  analyses.with_smoothing = ExpandToFullLayout(analyses.with_smoothing, layout);
  analyses.data_alone = ExpandToFullLayout(analyses.data_alone, layout);
  if (jacobian.num_cols > 0) {
    for (int& col : jacobian.cols) col = layout.full_column[col];
    jacobian.num_cols = layout.full_size;
  }
  Identifiability& with_smoothing = analyses.with_smoothing;
  const Identifiability& data_alone = analyses.data_alone;
  const bool have_j = with_smoothing.ok && data_alone.ok;
  Eigen::MatrixXd& cov = with_smoothing.covariance;
  if (have_j) {
    res.sigmas_scaled = o.sigmas_nominal && res.dof > 0;
    if (res.sigmas_scaled) cov *= res.reduced_chi_square;
  }
  // The covariance is the optimum's: a reconstruction that did not converge has none,
  // and so no sigma, no correlation and no trajectory band (flags and numbers agree).
  const bool cov_ok = have_j && res.converged;
  if (!res.converged)
    res.covariance_not_computed = "the reconstruction did not converge";
  else if (!have_j)
    res.covariance_not_computed = "the Jacobian at the end point could not be evaluated";
  res.covariance_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - cov0).count();
  // The columns of the priors on a component (an Euler angle's is no column), and a
  // held component's name is listed as held, not as an estimate.
  std::vector<std::string> ids;
  for (const auto& fl : flights) ids.push_back(fl.id);
  const std::vector<NamedScalar> named = NamedScalars(ids, free, o, &s);
  std::vector<bool> prior_column(layout.full_size, false);
  for (const ParameterPrior& pr : o.priors) {
    const NamedScalar* n = FindNamedScalar(named, pr.name);
    if (n == nullptr || pr.held || n->euler) continue;
    const auto it = layout.first_column.find(n->block);
    if (it != layout.first_column.end()) prior_column[it->second + n->index] = true;
  }
  for (const ParameterPrior& pr : o.priors)
    if (pr.held) res.held.push_back(pr.name);
  // Determined from the data alone, or only with the rows that are not data: a prior's
  // own parameter is held by its prior, any other by the regularisation.
  auto label_held = [&](int col, const std::string& name) {
    if (!have_j || !data_alone.null[col] || layout.held[col]) return;
    if (prior_column[col])
      res.held_by_prior.push_back(name);
    else
      res.held_by_regularisation.push_back(name);
  };
  auto undetermined = [&](int col) { return have_j && with_smoothing.null[col]; };
  auto sigma_of = [&](int col) {
    return cov_ok ? std::sqrt(std::max(0.0, cov(col, col)))
                  : std::numeric_limits<double>::quiet_NaN();
  };
  int col = 0;
  std::vector<bool> determined;
  for (std::size_t f = 0; f < free.size(); ++f)
    for (std::size_t k = 0; k < free[f].terms.size(); ++k, ++col) {
      const ParameterEstimate e = MakeParameterEstimate(
          free[f].Name(k), s.aero[f][k], sigma_of(col), have_j && !undetermined(col), cov_ok);
      if (!e.determined)
        res.undetermined.push_back(e.name);
      else
        label_held(col, e.name);
      determined.push_back(e.determined);
      res.aero.push_back(e);
    }
  out.aero_terms = col;
  res.aero_correlation = CorrelationOf(
      cov_ok ? Eigen::MatrixXd(cov.topLeftCorner(col, col)) : Eigen::MatrixXd::Zero(col, col),
      determined);
  auto bias_sigma = [&](int c) {
    if (undetermined(c))
      res.undetermined.push_back(names[c]);
    else
      label_held(c, names[c]);  // by its prior, or (only a wind node) the smoothing
    return undetermined(c) ? std::numeric_limits<double>::quiet_NaN() : sigma_of(c);
  };
  for (std::size_t f = 0; f < flights.size(); ++f) {
    FlightEstimate e;
    e.id = flights[f].id;
    if (o.gyro_bias) {
      for (int i = 0; i < 3; ++i, ++col) {
        e.gyro_bias_rad_s[i] = fb[f].gyro[i];
        e.gyro_bias_sigma[i] = bias_sigma(col);
      }
    }
    if (o.accel_bias) {
      for (int i = 0; i < 3; ++i, ++col) {
        e.accel_bias_m_s2[i] = fb[f].accel[i];
        e.accel_bias_sigma[i] = bias_sigma(col);
      }
    }
    if (o.imu.gyro_scale_free)
      for (int i = 0; i < 3; ++i, ++col) {
        e.gyro_scale[i] = fb[f].gyro_scale[i];
        e.gyro_scale_sigma[i] = bias_sigma(col);
      }
    if (o.imu.accel_scale_free)
      for (int i = 0; i < 3; ++i, ++col) {
        e.accel_scale[i] = fb[f].accel_scale[i];
        e.accel_scale_sigma[i] = bias_sigma(col);
      }
    e.gyro_time_offset_s = fb[f].gyro_time_offset_s;  // the held value when held
    if (o.imu.gyro_time_offset.free) e.gyro_time_offset_sigma_s = bias_sigma(col++);
    e.accel_time_offset_s = fb[f].accel_time_offset_s;
    if (o.imu.accel_time_offset.free) e.accel_time_offset_sigma_s = bias_sigma(col++);
    if (o.density_scale) {
      e.density_scale = fb[f].density;
      e.density_scale_sigma = bias_sigma(col);
      ++col;
    }
    if (FreeWindComponents(o) > 0) {
      // Every component's profile: the free ones fitted, the held ones as flown.
      const dynamics::Wind<double>& flown = flights[f].model.wind;
      const std::vector<double>* held[3] = {&flown.north_m_s, &flown.east_m_s, &flown.down_m_s};
      e.wind_altitude_m = o.wind_altitude_m;
      for (int c = 0; c < 3; ++c) {
        const std::size_t n = o.wind_altitude_m.size();
        e.wind_sigma_m_s[c].assign(n, std::numeric_limits<double>::quiet_NaN());
        if (!o.wind_free[c]) {
          e.wind_m_s[c] = *held[c];
          continue;
        }
        e.wind_m_s[c] = fb[f].wind[c];
        for (std::size_t k = 0; k < n; ++k, ++col) e.wind_sigma_m_s[c][k] = bias_sigma(col);
      }
    }
    e.static_k = fb[f].static_k;
    e.static_k_sigma.assign(e.static_k.size(), std::numeric_limits<double>::quiet_NaN());
    if (o.static_k_free)
      for (std::size_t k = 0; k < e.static_k.size(); ++k, ++col)
        e.static_k_sigma[k] = bias_sigma(col);
    e.gnss_latency_s = fb[f].gnss_latency;
    e.gnss_latency_sigma_s = std::numeric_limits<double>::quiet_NaN();
    if (o.gnss_latency_free) e.gnss_latency_sigma_s = bias_sigma(col++);
    e.segment_start_s = fb[f].segment_start_s;
    for (const auto& st : fb[f].states) {
      dynamics::QuaternionState<double> x;
      for (int i = 0; i < kFlightStateSize; ++i) x[i] = st[i];
      e.segment_states.push_back(x);
    }
    col += 12 * static_cast<int>(fb[f].states.size());
    res.flights.push_back(e);
  }
  res.priors = PriorOutcomes(o, p, layout, cov_ok ? &cov : nullptr,
                             res.sigmas_scaled ? res.reduced_chi_square : 1.0);
  // A prior's parameter that the data hardly see is held by its prior too (an Euler
  // angle has no column for the test above).
  for (const PriorOutcome& po : res.priors)
    if (po.determined_by == "prior" && std::find(res.held_by_prior.begin(), res.held_by_prior.end(),
                                                 po.name) == res.held_by_prior.end())
      res.held_by_prior.push_back(po.name);
  if (cov_ok) {
    // Every reported parameter (not the segment states): its white-noise 1-sigma and
    // the one corrected for coloured residuals (Morelli and Klein).
    std::vector<bool> state(names.size(), false);
    for (const auto& firsts : out.state_first_column)
      for (int first : firsts)
        for (int i = 0; i < 12; ++i) state[first + i] = true;
    std::vector<int> columns;
    std::vector<std::string> reported;
    std::vector<double> white;
    for (int c = 0; c < static_cast<int>(names.size()); ++c) {
      if (state[c]) continue;
      columns.push_back(c);
      reported.push_back(names[c]);
      white.push_back(undetermined(c) ? std::numeric_limits<double>::quiet_NaN() : sigma_of(c));
    }
    const double scale = res.sigmas_scaled ? res.reduced_chi_square : 1.0;
    CorrectForColouredResiduals(s, jacobian, cov, scale, columns, reported, white, series,
                                ThreadCount(o.threads), &res);
  }
  res.usable = res.converged && have_j;
  out.ok = cov_ok;
  if (cov_ok) out.matrix = std::move(cov);
  return out;
}

}  // namespace aerofit::estimation

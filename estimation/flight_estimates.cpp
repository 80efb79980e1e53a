// The reconstruction's covariance and estimates: every parameter in the tangent
// space (the free terms, then per flight its biases, density scale, wind nodes and
// segment states), which ones the data alone or only the smoothing determine, and the
// reported values, sigmas and correlations.
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "estimation/flight_stages.hpp"
#include "estimation/identifiability.hpp"
#include "estimation/parallel_for.hpp"
#include "estimation/parameter_estimates.hpp"

namespace aerofit::estimation {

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
  // With the smoothing (all residual blocks) and from the data alone: a term only
  // the smoothing determines is "held by the regularisation".
  WithAndWithoutSmoothing analyses = AnalyseJacobianWithAndWithoutSmoothing(
      *p.problem, order, p.data_blocks, ThreadCount(o.threads));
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
  auto undetermined = [&](int col) { return have_j && with_smoothing.null[col]; };
  auto sigma_of = [&](int col) {
    return cov_ok ? std::sqrt(std::max(0.0, cov(col, col)))
                  : std::numeric_limits<double>::quiet_NaN();
  };
  int col = 0;
  std::vector<bool> determined;
  for (std::size_t f = 0; f < free.size(); ++f)
    for (std::size_t k = 0; k < free[f].terms.size(); ++k, ++col) {
      const ParameterEstimate e = Estimate(free[f].Name(k), s.aero[f][k], sigma_of(col),
                                           have_j && !undetermined(col), cov_ok);
      if (!e.determined)
        res.undetermined.push_back(e.name);
      else if (data_alone.null[col])
        res.held_by_regularisation.push_back(e.name);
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
    else if (have_j && data_alone.null[c])
      res.held_by_regularisation.push_back(names[c]);  // only a wind node can be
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
  res.usable = res.converged && have_j;
  out.ok = cov_ok;
  if (cov_ok) out.matrix = std::move(cov);
  return out;
}

}  // namespace aerofit::estimation

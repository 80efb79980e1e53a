// The reconstruction's verdict per channel (aerofit/estimation/flight/flight_verdict.hpp,
// docs/reconstruct.md "Verdict per channel"): the residual series of every fitted
// channel and their colour, the 1-sigma corrected for it (Morelli and Klein,
// estimation/flight/coloured_residuals.hpp), the nodes outside the flown range, and the
// warnings that make a converged result suspect.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "estimation/flight/coloured_residuals.hpp"
#include "estimation/flight/flight_stages.hpp"
#include "estimation/toolkit/free_term_mach.hpp"
#include "estimation/toolkit/parameter_estimates.hpp"

namespace aerofit::estimation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

/// The Mach of a free term's node: a Mach table's node, the Mach row of a Mach
/// table of angle tables or of polynomial coefficients; NaN for any other term.
double NodeMach(const FreeCoefficient& f, std::size_t k, const dynamics::AeroDatabase<double>& db) {
  return FreeTermMach(f, k, db);
}

}  // namespace

const ColouredSigma* FindColouredSigma(const ReconstructResult& r, const std::string& name) {
  for (const auto& c : r.coloured_sigmas)
    if (c.name == name) return &c;
  return nullptr;
}

std::string OutsideFlownRangeReason(const ReconstructResult& r, const std::string& name) {
  for (const auto& o : r.outside_flown_range)
    if (o.name == name) return o.reason;
  return {};
}

ResidualSeriesSet ResidualSeriesOf(const FlightStart& s, const FlightProblem& p,
                                   ReconstructResult* res) {
  const std::vector<FlightMeasurements>& flights = s.flights;
  ResidualSeriesSet out;
  std::map<std::pair<int, int>, int> index;  // (flight, channel) -> series
  std::vector<std::vector<double>> z;
  int row = 0;
  std::size_t output = 0;
  for (const SegmentCost* seg : p.segments) {
    const SegmentModel& m = seg->model();
    int f = 0;
    while (f + 1 < static_cast<int>(flights.size()) && &flights[f] != m.flight) ++f;
    for (const auto& sc : m.outputs) {
      const int c = sc.second;
      auto [it, fresh] = index.try_emplace({f, c}, static_cast<int>(out.series.size()));
      if (fresh) {
        out.series.emplace_back();
        out.flight.push_back(f);
        out.channel.push_back(c);
        z.emplace_back();
      }
      out.series[it->second].rows.push_back(row++);
      const FlightResidualRow& rr = res->residuals[output++];
      z[it->second].push_back(rr.residual / rr.sigma);
    }
    if (m.with_end_state) row += kFlightStateSize;  // continuity: white rows
  }
  res->channel_verdicts.assign(flights.size(), {});
  for (std::size_t k = 0; k < out.series.size(); ++k) {
    out.series[k].colour = AnalyseSeriesColour(z[k]);
    ChannelVerdict& v = res->channel_verdicts[out.flight[k]][out.channel[k]];
    v.lag1_autocorrelation = out.series[k].colour.lag1_autocorrelation;
    v.colour_sigma_ratio = std::sqrt(std::max(0.0, out.series[k].colour.mean_variance_factor));
    v.lags = out.series[k].colour.lags;
  }
  return out;
}

void CorrectForColouredResiduals(const FlightStart& s, const ceres::CRSMatrix& jacobian,
                                 const Eigen::MatrixXd& covariance, double scale,
                                 const std::vector<int>& columns,
                                 const std::vector<std::string>& names,
                                 const std::vector<double>& white_sigma,
                                 const ResidualSeriesSet& series, int threads,
                                 ReconstructResult* res) {
  const auto t0 = std::chrono::steady_clock::now();
  // covariance = scale P: P B P = covariance B covariance / scale^2.
  const ColouredVariances cv =
      ColouredResidualVariances(jacobian, covariance, columns, series.series, scale, threads);
  for (std::size_t a = 0; a < columns.size(); ++a) {
    ColouredSigma c;
    c.name = names[a];
    c.white = white_sigma[a];
    if (std::isfinite(c.white)) c.coloured = std::sqrt(std::max(0.0, cv.variance[a])) / scale;
    const int d = cv.dominant_series[a];
    if (d < 0) {
      c.dominant_channel = "continuity and smoothing rows";
    } else {
      c.dominant_flight = series.flight[d];
      c.dominant_channel_index = series.channel[d];
      c.dominant_channel =
          s.flights[c.dominant_flight].id + " " + kFlightChannelSiNames[series.channel[d]];
    }
    res->coloured_sigmas.push_back(c);
  }
  res->coloured_sigma_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res->covariance_time_s += res->coloured_sigma_time_s;
}

void FlightVerdict(const FlightStart& s, const std::vector<FreeCoefficient>& free,
                   const ReconstructOptions& o, ReconstructResult* result) {
  ReconstructResult& res = *result;
  const std::vector<FlightMeasurements>& flights = s.flights;
  res.channel_verdicts.resize(flights.size());
  // The flown ranges, from the best-estimate trajectories.
  res.flown_ranges.assign(flights.size(), {});
  double mach_min = kNaN, mach_max = kNaN;
  for (std::size_t f = 0; f < flights.size() && f < res.trajectories.size(); ++f) {
    FlownRange& fr = res.flown_ranges[f];
    for (const TrajectoryPoint& pt : res.trajectories[f]) {
      fr.mach_min = std::isnan(fr.mach_min) ? pt.mach : std::min(fr.mach_min, pt.mach);
      fr.mach_max = std::isnan(fr.mach_max) ? pt.mach : std::max(fr.mach_max, pt.mach);
      fr.altitude_min_m = std::isnan(fr.altitude_min_m)
                              ? pt.altitude_m
                              : std::min(fr.altitude_min_m, pt.altitude_m);
      fr.altitude_max_m = std::isnan(fr.altitude_max_m)
                              ? pt.altitude_m
                              : std::max(fr.altitude_max_m, pt.altitude_m);
    }
    if (!std::isnan(fr.mach_min)) {
      mach_min = std::isnan(mach_min) ? fr.mach_min : std::min(mach_min, fr.mach_min);
      mach_max = std::isnan(mach_max) ? fr.mach_max : std::max(mach_max, fr.mach_max);
    }
  }
  // Mach nodes outside every flight's Mach range: the data say nothing at the node
  // itself (what they determine there is the interpolation's reach into the range).
  if (!std::isnan(mach_min))
    for (const FreeCoefficient& f : free)
      for (std::size_t k = 0; k < f.terms.size(); ++k) {
        const double mach = NodeMach(f, k, res.database);
        if (std::isnan(mach) || (mach >= mach_min && mach <= mach_max)) continue;
        res.outside_flown_range.push_back(
            {f.Name(k), Format("Mach node %.4g outside the flown range Mach %.3f-%.3f", mach,
                               mach_min, mach_max)});
      }
  // Wind nodes outside the flight's altitude range: no number at all.
  for (std::size_t f = 0; f < res.flights.size() && f < res.flown_ranges.size(); ++f) {
    FlightEstimate& fe = res.flights[f];
    const FlownRange& fr = res.flown_ranges[f];
    const std::size_t n = fe.wind_altitude_m.size();
    fe.wind_outside_flown_range.assign(n, false);
    for (int c = 0; c < 3; ++c) fe.wind_poorly_determined[c].assign(n, false);
    for (std::size_t k = 0; k < n; ++k) {
      const double h = fe.wind_altitude_m[k];
      const bool outside =
          !std::isnan(fr.altitude_min_m) && (h < fr.altitude_min_m || h > fr.altitude_max_m);
      fe.wind_outside_flown_range[k] = outside;
      for (int c = 0; c < 3; ++c) {
        if (!o.wind_free[c]) continue;
        const std::string name = WindNodeName(fe.id, c, h);
        if (outside) {
          fe.wind_m_s[c][k] = kNaN;
          fe.wind_sigma_m_s[c][k] = kNaN;
          res.outside_flown_range.push_back(
              {name, Format("wind node at %.6g m outside the flown altitude range %.0f-%.0f m", h,
                            fr.altitude_min_m, fr.altitude_max_m)});
          for (auto& cs : res.coloured_sigmas)
            if (cs.name == name) cs.white = cs.coloured = kNaN;
          continue;
        }
        // As ParameterEstimate's rule (Estimate): 1-sigma > 50 % of |value|.
        const double sigma = fe.wind_sigma_m_s[c][k];
        fe.wind_poorly_determined[c][k] =
            std::isfinite(sigma) &&
            sigma > kPoorlyDeterminedSigmaRatio * std::abs(fe.wind_m_s[c][k]);
      }
    }
  }
  // Each flight's coloured-residual 1-sigma beside its white-noise ones.
  auto coloured = [&](const std::string& name) {
    const ColouredSigma* c = FindColouredSigma(res, name);
    return c ? c->coloured : kNaN;
  };
  static const char* const kGyro[3] = {"p", "q", "r"};
  static const char* const kAccel[3] = {"x", "y", "z"};
  for (FlightEstimate& fe : res.flights) {
    for (int i = 0; i < 3; ++i) {
      fe.gyro_bias_sigma_coloured[i] =
          o.gyro_bias ? coloured(fe.id + " gyro bias " + kGyro[i] + "_rad_s") : kNaN;
      fe.accel_bias_sigma_coloured[i] =
          o.accel_bias ? coloured(fe.id + " accel bias " + kAccel[i] + "_m_s2") : kNaN;
    }
    fe.density_scale_sigma_coloured = o.density_scale ? coloured(fe.id + " density scale") : kNaN;
    for (int c = 0; c < 3; ++c) {
      fe.wind_sigma_coloured_m_s[c].clear();
      for (double h : fe.wind_altitude_m)
        fe.wind_sigma_coloured_m_s[c].push_back(o.wind_free[c] ? coloured(WindNodeName(fe.id, c, h))
                                                               : kNaN);
    }
  }
  // The channels.
  for (std::size_t f = 0; f < flights.size() && f < res.statistics.size(); ++f)
    for (int c = 0; c < kFlightChannels; ++c) {
      ChannelVerdict& v = res.channel_verdicts[f][c];
      const ResidualStatistics& st = res.statistics[f][c];
      if (st.count == 0) continue;
      const std::string where = flights[f].id + " " + kFlightChannelSiNames[c];
      v.coloured = v.colour_sigma_ratio > kVerdictColourLimit;
      if (st.rms_normalized > kVerdictRmsLimit) {
        v.verdict = "misfit";
        res.warnings.push_back(where + ": normalised residual RMS " +
                               Format("%.3g", st.rms_normalized) + " > " +
                               Format("%.2g", kVerdictRmsLimit));
      } else if (v.colour_sigma_ratio > kVerdictColourLimit) {
        v.verdict = "coloured";
        res.warnings.push_back(
            where + ": residuals coloured (lag-1 autocorrelation " +
            Format("%.3f", v.lag1_autocorrelation) + "): the 1-sigma of their mean " +
            Format("%.3g", v.colour_sigma_ratio) + " times the white-noise one (> " +
            Format("%.2g", kVerdictColourLimit) + ")");
      } else {
        v.verdict = "ok";
      }
    }
  for (const ColouredSigma& cs : res.coloured_sigmas) {
    if (!(cs.coloured > kVerdictColourLimit * cs.white)) continue;
    res.warnings.push_back(cs.name + ": 1-sigma corrected for coloured residuals " +
                           Format("%.3g", cs.coloured / cs.white) +
                           " times the white-noise one (> " + Format("%.2g", kVerdictColourLimit) +
                           "), mostly from " + cs.dominant_channel);
    if (cs.dominant_flight >= 0) {
      ChannelVerdict& v = res.channel_verdicts[cs.dominant_flight][cs.dominant_channel_index];
      v.coloured = true;
      if (v.verdict == "ok") v.verdict = "coloured";
    }
  }
  // A wind profile whose residuals are coloured: its spacing may be too coarse.
  for (std::size_t f = 0; f < res.flights.size(); ++f) {
    FlightEstimate& fe = res.flights[f];
    if (fe.wind_altitude_m.size() < 2 || FreeWindComponents(o) == 0) continue;
    std::string channels;
    double worst_lag1 = 0.0;
    for (int c = 0; c < kFlightChannels; ++c)
      if (res.channel_verdicts[f][c].coloured) {
        channels += std::string(channels.empty() ? "" : ", ") + kFlightChannelSiNames[c];
        worst_lag1 = std::max(worst_lag1, res.channel_verdicts[f][c].lag1_autocorrelation);
      }
    if (channels.empty()) continue;
    double spacing = 0.0;
    for (std::size_t k = 1; k < fe.wind_altitude_m.size(); ++k)
      spacing = std::max(spacing, fe.wind_altitude_m[k] - fe.wind_altitude_m[k - 1]);
    fe.wind_spacing_note = "residuals coloured in " + channels + " (lag-1 autocorrelation up to " +
                           Format("%.2f", worst_lag1) +
                           ") with the wind free: the wind nodes, up to " +
                           Format("%.6g", spacing) +
                           " m apart, may be too coarse for the data (try nodes closer together)";
    res.warnings.push_back(fe.id + ": " + fe.wind_spacing_note);
  }
  res.suspect = res.converged && !res.warnings.empty();
}

}  // namespace aerofit::estimation

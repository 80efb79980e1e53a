#include "aerofit/jobs/summaries/reconstruct_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "aerofit/data/numbers.hpp"
#include "aerofit/dynamics/rotation.hpp"
#include "aerofit/estimation/toolkit/free_coefficients.hpp"
#include "aerofit/jobs/summaries/flight_estimates_json.hpp"
#include "aerofit/jobs/summaries/json.hpp"
#include "aerofit/jobs/summaries/reference_json.hpp"
#include "aerofit/jobs/summaries/report_curves.hpp"
#include "estimation/flight/coloured_residuals.hpp"
#include "jobs/summaries/sensor_summary.hpp"

namespace aerofit::jobs {
namespace {

using estimation::kFlightChannels;
using estimation::kFlightChannelSiNames;

/// The case's flight of that id (null for one made in code without a case flight).
const data::FlightCaseFlight* FlightOf(const data::FlightCase& c, const std::string& id) {
  for (const auto& f : c.flights)
    if (f.id == id) return &f;
  return nullptr;
}

Json Parameter(const estimation::ParameterEstimate& e, const estimation::FreeCoefficient& f,
               std::size_t k, const dynamics::AeroDatabase<double>& db, bool held) {
  const dynamics::Curve<double>& curve = estimation::CurveOf(db, f.curve);
  const double initial = f.initial[k];
  Json j = Json::Object();
  j.Set("name", Json::String(e.name));
  j.Set("coefficient", Json::String(estimation::CurveKey(f.curve)));
  j.Set("term", Json::Integer(static_cast<int>(f.terms[k])));
  j.Set("argument", Json::String(CurveArgumentName(curve.argument)));
  j.Set("form", Json::String(CurveFormName(curve.form)));
  j.Set("initial", Json::Number(initial));
  j.Set("value", Json::Number(e.value));
  j.Set("sigma", e.determined ? Json::Number(e.sigma) : Json::Null());
  j.Set("determined", Json::Bool(e.determined));
  j.Set("poorly_determined", Json::Bool(e.poorly_determined));
  j.Set("held_by_regularisation", Json::Bool(held));
  return j;
}

bool Contains(const std::vector<std::string>& list, const std::string& name) {
  return std::find(list.begin(), list.end(), name) != list.end();
}

// A prior's outcome (docs/reconstruct.md, "Priors and holds"), SI.
Json PriorJson(const estimation::PriorOutcome& po) {
  auto number = [](double v) { return std::isfinite(v) ? Json::Number(v) : Json::Null(); };
  Json j = Json::Object();
  j.Set("parameter", Json::String(po.name));
  j.Set("prior_value", Json::Number(po.prior_value));
  j.Set("prior_sigma", Json::Number(po.prior_sigma));
  j.Set("value", Json::Number(po.value));
  j.Set("sigma", number(po.sigma));
  j.Set("sigma_ratio", number(po.sigma_ratio));
  j.Set("determined_by", po.determined_by.empty() ? Json::Null() : Json::String(po.determined_by));
  return j;
}

// The verdict's keys of a parameter (docs/reconstruct.md, "Verdict per channel"):
// its 1-sigma corrected for coloured residuals and the channel most behind it, and
// whether its node is outside the flown range.
void SetVerdictKeys(const estimation::ReconstructResult& r, const std::string& name, Json* j) {
  const estimation::ColouredSigma* c = estimation::FindColouredSigma(r, name);
  j->Set("sigma_coloured", c ? Json::Number(c->coloured) : Json::Null());
  j->Set("sigma_coloured_from",
         c && std::isfinite(c->coloured) ? Json::String(c->dominant_channel) : Json::Null());
  const std::string why = estimation::OutsideFlownRangeReason(r, name);
  j->Set("outside_flown_range", Json::Bool(!why.empty()));
  j->Set("outside_flown_range_reason", why.empty() ? Json::Null() : Json::String(why));
}

const char* Verdict(const estimation::ReconstructResult& r) {
  return !r.converged ? "not converged" : r.suspect ? "suspect" : "converged";
}

// The 1-sigma of the dynamic pressure q = k rho(h) V^2 / 2 from those of the speed,
// the altitude and the density scale k, taken as independent (the reconstruction
// gives their variances, not their covariances): (sigma_q / q)^2 = (2 sigma_V / V)^2
// + (d ln rho/dh sigma_h)^2 + (sigma_k / k)^2.
double DynamicPressureSigma(const estimation::TrajectoryPoint& p,
                            const dynamics::Atmosphere& atmosphere, double k, double k_sigma) {
  constexpr double kStep_m = 1.0;  // central difference of ln rho
  const double h = p.altitude_m;
  const double dlnrho_dh = (std::log(atmosphere.Evaluate(h + kStep_m).density_kg_m3) -
                            std::log(atmosphere.Evaluate(h - kStep_m).density_kg_m3)) /
                           (2 * kStep_m);
  const double v = p.airspeed_m_s;
  const double rel_v = 2 * p.speed_sigma_m_s / v, rel_h = dlnrho_dh * p.altitude_sigma_m;
  const double rel_k = k_sigma / k;
  return p.dynamic_pressure_pa * std::sqrt(rel_v * rel_v + rel_h * rel_h + rel_k * rel_k);
}

}  // namespace

std::string ReconstructTrajectoryCsv(const std::vector<estimation::TrajectoryPoint>& points,
                                     const dynamics::Atmosphere& atmosphere, double k,
                                     double k_sigma) {
  std::ostringstream s;
  s << "t_s,x_m,y_m,z_m,u_m_s,v_m_s,w_m_s,p_rad_s,q_rad_s,r_rad_s,e1,e2,e3,e4,"
       "psi_deg,theta_deg,phi_deg,h_m,h_sigma_m,speed_m_s,speed_sigma_m_s,mach,mach_sigma,"
       "q_inf_pa,q_inf_sigma_pa,alpha_t_deg,alpha_t_sigma_deg\n";
  for (const auto& p : points) {
    s << data::CsvCell(p.t_s);
    for (int i = 0; i < 13; ++i) s << "," << data::CsvCell(p.x[i]);
    const auto e = dynamics::EulerFromBodyToPlanet<double>(dynamics::BodyToPlanet<double, 13>(p.x));
    s << "," << data::CsvCell(e.psi_rad * data::kDegPerRad) << ","
      << data::CsvCell(e.theta_rad * data::kDegPerRad) << ","
      << data::CsvCell(e.phi_rad * data::kDegPerRad) << "," << data::CsvCell(p.altitude_m) << ","
      << data::CsvCell(p.altitude_sigma_m) << "," << data::CsvCell(p.airspeed_m_s) << ","
      << data::CsvCell(p.speed_sigma_m_s) << "," << data::CsvCell(p.mach) << ","
      << data::CsvCell(p.mach_sigma) << "," << data::CsvCell(p.dynamic_pressure_pa) << ","
      << data::CsvCell(DynamicPressureSigma(p, atmosphere, k, k_sigma)) << ","
      << data::CsvCell(p.alpha_total_rad * data::kDegPerRad) << ","
      << data::CsvCell(p.alpha_total_sigma_rad * data::kDegPerRad) << "\n";
  }
  return s.str();
}

std::string FlightResidualsCsv(const std::vector<estimation::FlightResidualRow>& rows) {
  std::ostringstream s;
  s << "flight,line,t_s,channel,measured,simulated,residual,sigma,normalized_residual\n";
  for (const auto& r : rows)
    s << r.flight << "," << r.line << "," << data::CsvCell(r.t_s) << ","
      << kFlightChannelSiNames[r.channel] << "," << data::CsvCell(r.measured) << ","
      << data::CsvCell(r.simulated) << "," << data::CsvCell(r.residual) << ","
      << data::CsvCell(r.sigma) << "," << data::CsvCell(r.residual / r.sigma) << "\n";
  return s.str();
}

std::string ReconstructSummaryJson(const data::FlightCase& c, const ReconstructInputs& in,
                                   const estimation::ReconstructResult& r,
                                   const std::string& time_utc,
                                   const std::string& fitted_database) {
  const auto& o = in.options;
  Json j = Json::Object();
  j.Set("format", Json::String("aerofit-reconstruct-summary"));
  j.Set("version", Json::Integer(1));
  j.Set("case", Json::String(c.name));
  j.Set("case_file", Json::String(c.path));
  j.Set("description", Json::String(c.description));
  j.Set("time_utc", Json::String(time_utc));
  j.Set("starting_database", Json::String(c.aero_database_path));
  j.Set("fitted_database", r.converged ? Json::String(fitted_database) : Json::Null());
  j.Set("converged", Json::Bool(r.converged));
  // "converged" only without a warning: a converged end point with a misfit or
  // strongly coloured channel is "suspect" (docs/reconstruct.md, "Verdict per channel").
  j.Set("verdict", Json::String(Verdict(r)));
  j.Set("suspect", Json::Bool(r.suspect));
  j.Set("warnings", Json::Strings(r.warnings));
  Json limits = Json::Object();
  limits.Set("rms_normalised", Json::Number(estimation::kVerdictRmsLimit));
  limits.Set("sigma_coloured_ratio", Json::Number(estimation::kVerdictColourLimit));
  limits.Set("autocorrelation_max_lag", Json::Integer(estimation::kColouredMaxLag));
  j.Set("verdict_limits", limits);
  // The second start of a suspect result (null when none was tried): both costs.
  if (r.restart.tried) {
    const auto& rs = r.restart;
    Json restart = Json::Object();
    restart.Set("first_chi_square", Json::Number(rs.first_chi_square));
    restart.Set("first_converged", Json::Bool(rs.first_converged));
    restart.Set("first_suspect", Json::Bool(rs.first_suspect));
    restart.Set("second_chi_square", Json::Number(rs.second_chi_square));
    restart.Set("second_converged", Json::Bool(rs.second_converged));
    restart.Set("second_suspect", Json::Bool(rs.second_suspect));
    restart.Set("kept", Json::String(rs.kept_second ? "second" : "first"));
    j.Set("restart", restart);
  } else {
    j.Set("restart", Json::Null());
  }
  j.Set("covariance_computed", Json::Bool(r.usable));
  j.Set("covariance_not_computed",
        r.covariance_not_computed.empty() ? Json::Null() : Json::String(r.covariance_not_computed));
  const auto& db = c.model.aero;
  j.Set("reference", ReferenceJson(db, c.aero_metadata.centre_of_mass_m));
  Json settings = Json::Object();
  settings.Set("segments", Json::Integer(o.segments));
  settings.Set("regularisation_weight", Json::Number(o.regularisation_weight));
  settings.Set("gyro_bias", Json::Bool(o.gyro_bias));
  settings.Set("accelerometer_bias", Json::Bool(o.accel_bias));
  {
    // The IMU as mounted (docs/flight-case.md, "imu").
    Json imu = Json::Object();
    std::vector<double> rows;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) rows.push_back(o.imu.body_from_sensor(i, k));
    imu.Set("body_from_sensor", Json::Numbers(rows));
    imu.Set("lever_arm_body_m", Json::Numbers({o.imu.lever_arm_body_m[0], o.imu.lever_arm_body_m[1],
                                               o.imu.lever_arm_body_m[2]}));
    imu.Set("gyro_scale_free", Json::Bool(o.imu.gyro_scale_free));
    imu.Set("accelerometer_scale_free", Json::Bool(o.imu.accel_scale_free));
    imu.Set("gyro_time_offset_free", Json::Bool(o.imu.gyro_time_offset.free));
    imu.Set("gyro_time_offset_s", Json::Number(o.imu.gyro_time_offset.value_s));
    imu.Set("accelerometer_time_offset_free", Json::Bool(o.imu.accel_time_offset.free));
    imu.Set("accelerometer_time_offset_s", Json::Number(o.imu.accel_time_offset.value_s));
    settings.Set("imu", std::move(imu));
  }
  settings.Set("density_scale_free", Json::Bool(o.density_scale));
  settings.Set("wind_nodes", Json::Integer(static_cast<long>(o.wind_altitude_m.size())));
  settings.Set("wind_smoothness_m_s",
               o.wind_smoothness_m_s > 0 ? Json::Number(o.wind_smoothness_m_s) : Json::Null());
  settings.Set("relative_tolerance", Json::Number(o.integration.relative_tolerance));
  settings.Set("absolute_tolerance", Json::Number(o.integration.absolute_tolerance));
  settings.Set(
      "jacobian_relative_tolerance",
      Json::Number(std::max(o.jacobian_relative_tolerance, o.integration.relative_tolerance)));
  settings.Set("max_iterations", Json::Integer(o.max_iterations));
  settings.Set("trust_region", Json::String(estimation::TrustRegionName(o.trust_region)));
  j.Set("settings", settings);
  j.Set("sigmas_nominal", Json::Bool(o.sigmas_nominal));
  j.Set("sigmas_scaled_by_reduced_chi_square", Json::Bool(r.sigmas_scaled));
  Json params = Json::Array();
  std::size_t p = 0;
  for (const auto& f : in.free)
    for (std::size_t k = 0; k < f.terms.size(); ++k, ++p) {
      const auto& e = r.aero[p];
      const bool held = std::find(r.held_by_regularisation.begin(), r.held_by_regularisation.end(),
                                  e.name) != r.held_by_regularisation.end();
      Json pj = Parameter(e, f, k, c.model.aero, held);
      pj.Set("held_by_prior", Json::Bool(Contains(r.held_by_prior, e.name)));
      pj.Set("held", Json::Bool(Contains(r.held, e.name)));
      SetVerdictKeys(r, e.name, &pj);
      params.Push(std::move(pj));
    }
  j.Set("parameters", params);
  Json corr = Json::Object();
  std::vector<std::string> names;
  for (const auto& e : r.aero) names.push_back(e.name);
  corr.Set("names", Json::Strings(names));
  Json rows = Json::Array();
  for (int a = 0; a < r.aero_correlation.rows(); ++a) {
    std::vector<double> row;
    for (int b = 0; b < r.aero_correlation.cols(); ++b) row.push_back(r.aero_correlation(a, b));
    rows.Push(Json::Numbers(row));
  }
  corr.Set("matrix", rows);
  j.Set("correlation", corr);
  j.Set("undetermined", Json::Strings(r.undetermined));
  j.Set("held_by_regularisation", Json::Strings(r.held_by_regularisation));
  j.Set("held_by_prior", Json::Strings(r.held_by_prior));
  j.Set("held", Json::Strings(r.held));
  Json priors = Json::Array();
  for (const auto& po : r.priors) priors.Push(PriorJson(po));
  j.Set("priors", priors);
  Json flights = Json::Array();
  for (std::size_t f = 0; f < r.flights.size(); ++f) {
    const auto& fe = r.flights[f];
    Json fj = Json::Object();
    fj.Set("id", Json::String(fe.id));
    SetFlightEstimates(fe, o, &fj);
    if (f < r.flown_ranges.size()) {
      const auto& fr = r.flown_ranges[f];
      Json range = Json::Object();
      range.Set("mach_min", Json::Number(fr.mach_min));
      range.Set("mach_max", Json::Number(fr.mach_max));
      range.Set("altitude_min_m", Json::Number(fr.altitude_min_m));
      range.Set("altitude_max_m", Json::Number(fr.altitude_max_m));
      fj.Set("flown_range", range);
    }
    SetSensorEstimates(c, FlightOf(c, fe.id), fe, o, &fj);
    if (const data::FlightCaseFlight* fl = FlightOf(c, fe.id); fl && !fl->exclusions.empty())
      fj.Set("exclusions", ExclusionsJson(c, *fl));
    fj.Set("segment_start_s", Json::Numbers(fe.segment_start_s));
    fj.Set("trajectory", Json::String("trajectory_" + fe.id + ".csv"));
    Json stats = Json::Object();
    for (int ch = 0; ch < kFlightChannels; ++ch) {
      const auto& st = r.statistics[f][ch];
      if (st.count == 0) continue;
      Json s = Json::Object();
      s.Set("count", Json::Integer(st.count));
      s.Set("rms", Json::Number(st.rms));
      s.Set("max_abs", Json::Number(st.max_abs));
      s.Set("rms_normalised", Json::Number(st.rms_normalized));
      s.Set("worst_t_s", Json::Number(st.worst_t_s));
      s.Set("worst_line", Json::Integer(st.worst_line));
      if (f < r.channel_verdicts.size()) {
        const auto& v = r.channel_verdicts[f][ch];
        s.Set("lag1_autocorrelation", Json::Number(v.lag1_autocorrelation));
        s.Set("colour_sigma_ratio", Json::Number(v.colour_sigma_ratio));
        s.Set("autocorrelation_lags", Json::Integer(v.lags));
        s.Set("verdict", v.verdict.empty() ? Json::Null() : Json::String(v.verdict));
        s.Set("coloured", Json::Bool(v.coloured));
      }
      stats.Set(kFlightChannelSiNames[ch], s);
    }
    fj.Set("channels", stats);
    flights.Push(fj);
  }
  j.Set("flights", flights);
  Json st = Json::Object();
  st.Set("chi_square", Json::Number(r.chi_square));
  st.Set("measurements", Json::Integer(r.measurements));
  st.Set("parameters", Json::Integer(r.parameters));
  st.Set("dof", Json::Integer(r.dof));
  st.Set("reduced_chi_square", Json::Number(r.reduced_chi_square));
  j.Set("statistics", st);
  Json solver = Json::Object();
  solver.Set("termination", Json::String(r.termination));
  solver.Set("iterations", Json::Integer(r.iterations));
  solver.Set("wall_time_s", Json::Number(r.wall_time_s));
  solver.Set("jacobian_time_s", Json::Number(r.jacobian_time_s));
  solver.Set("residual_time_s", Json::Number(r.residual_time_s));
  solver.Set("linear_solver_time_s", Json::Number(r.linear_solver_time_s));
  solver.Set("covariance_time_s", Json::Number(r.covariance_time_s));
  solver.Set("coloured_sigma_time_s", Json::Number(r.coloured_sigma_time_s));
  j.Set("solver", solver);
  return j.Text() + "\n";
}

std::string ReconstructReport(const data::FlightCase& c, const ReconstructInputs& in,
                              const estimation::ReconstructResult& r) {
  std::ostringstream out;
  out << "aerofit reconstruct: " << c.name << ": " << r.measurements << " measured values, "
      << r.parameters << " parameters (single-shooting equivalent)\n";
  char line[256];
  std::size_t p = 0;
  out << "  parameter                         start              fitted   1-sigma   "
         "[coloured-residual 1-sigma]\n";
  for (const auto& f : in.free)
    for (std::size_t k = 0; k < f.terms.size(); ++k, ++p) {
      const auto& e = r.aero[p];
      const bool held = std::find(r.held_by_regularisation.begin(), r.held_by_regularisation.end(),
                                  e.name) != r.held_by_regularisation.end();
      if (Contains(r.held, e.name))
        std::snprintf(line, sizeof line, "  %-28s %10.4g %19.10g   held\n", e.name.c_str(),
                      f.initial[k], e.value);
      else if (Contains(r.held_by_prior, e.name))
        std::snprintf(line, sizeof line, "  %-28s %10.4g %19.10g   held by its prior\n",
                      e.name.c_str(), f.initial[k], e.value);
      else if (e.determined && !std::isfinite(e.sigma))
        std::snprintf(line, sizeof line, "  %-28s %10.4g %19.10g   1-sigma not computed\n",
                      e.name.c_str(), f.initial[k], e.value);
      else if (e.determined)
        std::snprintf(line, sizeof line, "  %-28s %10.4g %19.10g ± %.3g%s\n", e.name.c_str(),
                      f.initial[k], e.value, e.sigma, held ? "  (held by the regularisation)" : "");
      else
        std::snprintf(line, sizeof line, "  %-28s %10.4g %19.10g   undetermined\n", e.name.c_str(),
                      f.initial[k], e.value);
      std::string text = line;
      text.pop_back();  // the newline, after the verdict's notes
      if (const auto* cs = estimation::FindColouredSigma(r, e.name);
          cs && std::isfinite(cs->coloured)) {
        std::snprintf(line, sizeof line, "   [%.3g]", cs->coloured);
        text += line;
      }
      const std::string outside = estimation::OutsideFlownRangeReason(r, e.name);
      if (!outside.empty()) text += "  (" + outside + ")";
      out << text << "\n";
    }
  // "value ± sigma", or "value (1-sigma not computed)" without a covariance.
  auto pm = [](double value, double sigma, const char* value_format) {
    char buf[96];
    std::snprintf(buf, sizeof buf, value_format, value);
    std::string t = buf;
    if (sigma == 0.0) return t + " (held)";
    if (std::isfinite(sigma)) {
      std::snprintf(buf, sizeof buf, " ± %.2g", sigma);
      return t + buf;
    }
    return t + " (1-sigma not computed)";
  };
  // The coloured-residual 1-sigma, "  [a, b, c]", when computed.
  auto coloured = [](const std::array<double, 3>& v, double factor) {
    if (!std::isfinite(v[0])) return std::string();
    char buf[96];
    std::snprintf(buf, sizeof buf, "  [%.2g, %.2g, %.2g]", v[0] * factor, v[1] * factor,
                  v[2] * factor);
    return std::string(buf);
  };
  for (const auto& fe : r.flights) {
    if (in.options.gyro_bias)
      out << "  " << fe.id << " gyro bias (deg/s): "
          << pm(fe.gyro_bias_rad_s[0] * data::kDegPerRad, fe.gyro_bias_sigma[0] * data::kDegPerRad,
                "%.4g")
          << ", "
          << pm(fe.gyro_bias_rad_s[1] * data::kDegPerRad, fe.gyro_bias_sigma[1] * data::kDegPerRad,
                "%.4g")
          << ", "
          << pm(fe.gyro_bias_rad_s[2] * data::kDegPerRad, fe.gyro_bias_sigma[2] * data::kDegPerRad,
                "%.4g")
          << coloured(fe.gyro_bias_sigma_coloured, data::kDegPerRad) << "\n";
    if (in.options.accel_bias)
      out << "  " << fe.id << " accelerometer bias (m/s^2): "
          << pm(fe.accel_bias_m_s2[0], fe.accel_bias_sigma[0], "%.4g") << ", "
          << pm(fe.accel_bias_m_s2[1], fe.accel_bias_sigma[1], "%.4g") << ", "
          << pm(fe.accel_bias_m_s2[2], fe.accel_bias_sigma[2], "%.4g")
          << coloured(fe.accel_bias_sigma_coloured, 1.0) << "\n";
    {
      // The IMU's scale factors and time offsets, by the names of the covariance
      // (estimation/flight/flight_estimates.cpp); one the data cannot see is named, not printed.
      const auto& imu = in.options.imu;
      auto imu_line = [&](const std::string& name, double value, double sigma, double unit,
                          const char* unit_name) {
        const bool undetermined = std::find(r.undetermined.begin(), r.undetermined.end(),
                                            fe.id + " " + name) != r.undetermined.end();
        out << "  " << fe.id << " " << name << unit_name << ": "
            << (undetermined ? std::string("undetermined") : pm(value * unit, sigma * unit, "%.4g"))
            << "\n";
      };
      const char* const gyro_axes[3] = {"p", "q", "r"};
      const char* const accel_axes[3] = {"x", "y", "z"};
      for (int a = 0; a < 3 && imu.gyro_scale_free; ++a)
        imu_line(std::string("gyro scale ") + gyro_axes[a], fe.gyro_scale[a],
                 fe.gyro_scale_sigma[a], 1.0, "");
      for (int a = 0; a < 3 && imu.accel_scale_free; ++a)
        imu_line(std::string("accel scale ") + accel_axes[a], fe.accel_scale[a],
                 fe.accel_scale_sigma[a], 1.0, "");
      if (imu.gyro_time_offset.free)
        imu_line("gyro time offset_s", fe.gyro_time_offset_s, fe.gyro_time_offset_sigma_s, 1.0, "");
      if (imu.accel_time_offset.free)
        imu_line("accel time offset_s", fe.accel_time_offset_s, fe.accel_time_offset_sigma_s, 1.0,
                 "");
    }
    if (in.options.density_scale)
      out << "  " << fe.id
          << " density scale: " << pm(fe.density_scale, fe.density_scale_sigma, "%.5g") << "\n";
    out << SensorReportLines(c, FlightOf(c, fe.id), fe, in.options);
    if (!fe.wind_altitude_m.empty()) {
      // The free components' nodes (held ones are the case's wind).
      const char* const names[3] = {"north", "east", "down"};
      out << "  " << fe.id << " wind (m/s) at altitude_m:";
      for (int c = 0; c < 3; ++c)
        if (in.options.wind_free[c]) out << " " << names[c];
      out << "\n";
      for (std::size_t k = 0; k < fe.wind_altitude_m.size(); ++k) {
        std::snprintf(line, sizeof line, "  %12.6g", fe.wind_altitude_m[k]);
        out << line;
        if (k < fe.wind_outside_flown_range.size() && fe.wind_outside_flown_range[k]) {
          out << "   outside the flown altitude range (no estimate)\n";
          continue;
        }
        for (int c = 0; c < 3; ++c)
          if (in.options.wind_free[c])
            out << "   " << pm(fe.wind_m_s[c][k], fe.wind_sigma_m_s[c][k], "%.3f");
        out << "\n";
      }
      if (!fe.wind_spacing_note.empty())
        out << "  " << fe.id << " wind: " << fe.wind_spacing_note << "\n";
    }
  }
  if (!r.usable)
    std::snprintf(line, sizeof line, "  sigmas not computed: %s\n",
                  r.covariance_not_computed.c_str());
  else if (r.sigmas_scaled)
    std::snprintf(
        line, sizeof line,
        "  sigmas scaled by sqrt(reduced chi-square) = %.3f (the stated sigmas are nominal)\n",
        std::sqrt(r.reduced_chi_square));
  else
    std::snprintf(line, sizeof line, "  sigmas as stated (not scaled)\n");
  out << line;
  for (std::size_t f = 0; f < r.flights.size(); ++f) {
    out << "  " << r.flights[f].id
        << ": channel   count      RMS  RMS/sigma      max     lag-1  colour  verdict\n";
    for (int ch = 0; ch < kFlightChannels; ++ch) {
      const auto& st = r.statistics[f][ch];
      if (st.count == 0) continue;
      const estimation::ChannelVerdict v =
          f < r.channel_verdicts.size() ? r.channel_verdicts[f][ch] : estimation::ChannelVerdict{};
      std::snprintf(line, sizeof line, "    %-14s %6d %9.3g %9.3f %9.3g %9.3f %7.2f  %s\n",
                    kFlightChannelSiNames[ch], st.count, st.rms, st.rms_normalized, st.max_abs,
                    v.lag1_autocorrelation, v.colour_sigma_ratio, v.verdict.c_str());
      out << line;
    }
  }
  std::snprintf(
      line, sizeof line,
      "  chi-square %.6g, %d dof, reduced %.4g\n  %d iterations, %.2f s (Jacobians %.2f s, "
      "residuals %.2f s, linear solver %.2f s, covariance %.2f s of which coloured-residual "
      "sigmas %.2f s)\n",
      r.chi_square, r.dof, r.reduced_chi_square, r.iterations, r.wall_time_s, r.jacobian_time_s,
      r.residual_time_s, r.linear_solver_time_s, r.covariance_time_s, r.coloured_sigma_time_s);
  out << line << "  termination: " << r.termination << "\n";
  if (!r.priors.empty()) {
    // In the unit the case gave each prior in.
    std::snprintf(line, sizeof line, "  %-30s %12s   %-9s %12s   %-9s %s\n", "prior on", "value",
                  "1-sigma", "posterior", "1-sigma", "determined by");
    out << line;
    for (const auto& po : r.priors) {
      std::string name = po.name;
      double to_si = 1.0;
      for (const auto& spec : c.priors)
        if (spec.name == po.name) {
          name = spec.given_name;
          to_si = spec.to_si;
        }
      std::snprintf(line, sizeof line, "  %-30s %12.7g ± %-9.3g %12.7g ± %-9.3g %s\n", name.c_str(),
                    po.prior_value / to_si, po.prior_sigma / to_si, po.value / to_si,
                    po.sigma / to_si,
                    po.determined_by.empty() ? "(no covariance)" : po.determined_by.c_str());
      out << line;
    }
  }
  if (!r.held.empty()) {
    out << "  held (fixed, not estimated):";
    for (const auto& n : r.held) out << " " << n;
    out << "\n";
  }
  if (!r.held_by_prior.empty()) {
    out << "  held by their priors (the data alone do not determine them):";
    for (const auto& n : r.held_by_prior) out << " " << n;
    out << "\n";
  }
  if (!r.undetermined.empty()) {
    out << "  undetermined (the data cannot see them):";
    for (const auto& n : r.undetermined) out << " " << n;
    out << "\n";
  }
  // The verdict last, where the eye lands: "converged" only without a warning.
  if (!r.converged)
    out << "  verdict: not converged\n";
  else if (r.suspect)
    out << "  verdict: SUSPECT: converged, but " << r.warnings.size() << " warning"
        << (r.warnings.size() == 1 ? "" : "s") << " (a wrong minimum or a model error?)\n";
  else
    out << "  verdict: converged, every channel's residuals as white noise of their sigma\n";
  for (const auto& w : r.warnings) out << "  warning: " << w << "\n";
  if (r.restart.tried) {
    const auto& rs = r.restart;
    std::snprintf(line, sizeof line,
                  "  second start (the free terms 20 %% up and down): chi-square %.6g%s, the "
                  "first's %.6g%s; kept the %s\n",
                  rs.second_chi_square, rs.second_converged ? "" : " (not converged)",
                  rs.first_chi_square, rs.first_converged ? "" : " (not converged)",
                  rs.kept_second ? "second" : "first");
    out << line;
  }
  return out.str();
}

}  // namespace aerofit::jobs

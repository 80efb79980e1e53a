#include "jobs/reconstruct_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "data/numbers.hpp"
#include "dynamics/rotation.hpp"
#include "estimation/free_coefficients.hpp"
#include "jobs/flight_estimates_json.hpp"
#include "jobs/json.hpp"
#include "jobs/reference_json.hpp"
#include "jobs/report_curves.hpp"
#include "jobs/sensor_summary.hpp"

namespace aerofit::jobs {
namespace {

using estimation::kFlightChannels;
using estimation::kFlightChannelSiNames;
constexpr double kDeg = 180.0 / M_PI;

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
    s << "," << data::CsvCell(e.psi_rad * kDeg) << "," << data::CsvCell(e.theta_rad * kDeg) << ","
      << data::CsvCell(e.phi_rad * kDeg) << "," << data::CsvCell(p.altitude_m) << ","
      << data::CsvCell(p.altitude_sigma_m) << "," << data::CsvCell(p.airspeed_m_s) << ","
      << data::CsvCell(p.speed_sigma_m_s) << "," << data::CsvCell(p.mach) << ","
      << data::CsvCell(p.mach_sigma) << "," << data::CsvCell(p.dynamic_pressure_pa) << ","
      << data::CsvCell(DynamicPressureSigma(p, atmosphere, k, k_sigma)) << ","
      << data::CsvCell(p.alpha_total_rad * kDeg) << ","
      << data::CsvCell(p.alpha_total_sigma_rad * kDeg) << "\n";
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
      params.Push(Parameter(e, f, k, c.model.aero, held));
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
  Json flights = Json::Array();
  for (std::size_t f = 0; f < r.flights.size(); ++f) {
    const auto& fe = r.flights[f];
    Json fj = Json::Object();
    fj.Set("id", Json::String(fe.id));
    SetFlightEstimates(fe, o, &fj);
    SetSensorEstimates(c, FlightOf(c, fe.id), fe, o, &fj);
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
  out << "  parameter                         start              fitted   1-sigma\n";
  for (const auto& f : in.free)
    for (std::size_t k = 0; k < f.terms.size(); ++k, ++p) {
      const auto& e = r.aero[p];
      const bool held = std::find(r.held_by_regularisation.begin(), r.held_by_regularisation.end(),
                                  e.name) != r.held_by_regularisation.end();
      if (e.determined && !std::isfinite(e.sigma))
        std::snprintf(line, sizeof line, "  %-28s %10.4g %19.10g   1-sigma not computed\n",
                      e.name.c_str(), f.initial[k], e.value);
      else if (e.determined)
        std::snprintf(line, sizeof line, "  %-28s %10.4g %19.10g ± %.3g%s\n", e.name.c_str(),
                      f.initial[k], e.value, e.sigma, held ? "  (held by the regularisation)" : "");
      else
        std::snprintf(line, sizeof line, "  %-28s %10.4g %19.10g   undetermined\n", e.name.c_str(),
                      f.initial[k], e.value);
      out << line;
    }
  // "value ± sigma", or "value (1-sigma not computed)" without a covariance.
  auto pm = [](double value, double sigma, const char* value_format) {
    char buf[96];
    std::snprintf(buf, sizeof buf, value_format, value);
    std::string t = buf;
    if (std::isfinite(sigma)) {
      std::snprintf(buf, sizeof buf, " ± %.2g", sigma);
      return t + buf;
    }
    return t + " (1-sigma not computed)";
  };
  for (const auto& fe : r.flights) {
    if (in.options.gyro_bias)
      out << "  " << fe.id << " gyro bias (deg/s): "
          << pm(fe.gyro_bias_rad_s[0] * kDeg, fe.gyro_bias_sigma[0] * kDeg, "%.4g") << ", "
          << pm(fe.gyro_bias_rad_s[1] * kDeg, fe.gyro_bias_sigma[1] * kDeg, "%.4g") << ", "
          << pm(fe.gyro_bias_rad_s[2] * kDeg, fe.gyro_bias_sigma[2] * kDeg, "%.4g") << "\n";
    if (in.options.accel_bias)
      out << "  " << fe.id << " accelerometer bias (m/s^2): "
          << pm(fe.accel_bias_m_s2[0], fe.accel_bias_sigma[0], "%.4g") << ", "
          << pm(fe.accel_bias_m_s2[1], fe.accel_bias_sigma[1], "%.4g") << ", "
          << pm(fe.accel_bias_m_s2[2], fe.accel_bias_sigma[2], "%.4g") << "\n";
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
        for (int c = 0; c < 3; ++c)
          if (in.options.wind_free[c])
            out << "   " << pm(fe.wind_m_s[c][k], fe.wind_sigma_m_s[c][k], "%.3f");
        out << "\n";
      }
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
    out << "  " << r.flights[f].id << ": channel   count      RMS  RMS/sigma      max\n";
    for (int ch = 0; ch < kFlightChannels; ++ch) {
      const auto& st = r.statistics[f][ch];
      if (st.count == 0) continue;
      std::snprintf(line, sizeof line, "    %-14s %6d %9.3g %9.3f %9.3g\n",
                    kFlightChannelSiNames[ch], st.count, st.rms, st.rms_normalized, st.max_abs);
      out << line;
    }
  }
  std::snprintf(
      line, sizeof line,
      "  chi-square %.6g, %d dof, reduced %.4g\n  %d iterations, %.2f s (Jacobians %.2f s, "
      "residuals %.2f s, linear solver %.2f s, covariance %.2f s)\n",
      r.chi_square, r.dof, r.reduced_chi_square, r.iterations, r.wall_time_s, r.jacobian_time_s,
      r.residual_time_s, r.linear_solver_time_s, r.covariance_time_s);
  out << line << "  termination: " << r.termination << "\n";
  if (!r.undetermined.empty()) {
    out << "  undetermined (the data cannot see them):";
    for (const auto& n : r.undetermined) out << " " << n;
    out << "\n";
  }
  return out.str();
}

}  // namespace aerofit::jobs

#include "aerofit/jobs/summaries/fit_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <map>
#include <memory>
#include <system_error>
#include <utility>

#include "aerofit/data/fitted_states.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/dynamics/rotation.hpp"
#include "aerofit/dynamics/state.hpp"
#include "aerofit/jobs/summaries/json.hpp"
#include "aerofit/jobs/summaries/reference_json.hpp"
#include "aerofit/jobs/summaries/report_curves.hpp"
#include "data/settings_names.hpp"
#include "jobs/summaries/published_names.hpp"
#include "jobs/summaries/table_text.hpp"

namespace aerofit::jobs {
namespace {

using estimation::kRangeChannels;

constexpr const char* kChannelNamesWithUnit[kRangeChannels] = {"x_m",     "y_m",       "z_m",
                                                               "phi_deg", "theta_deg", "psi_deg"};

// The 12 tangent-space names of a shot's state estimates, without "shot ID ".
std::string StateParameterName(const std::string& full, const std::string& shot) {
  const std::string prefix = "shot " + shot + " ";
  return full.rfind(prefix, 0) == 0 ? full.substr(prefix.size()) : full;
}

Json ChannelStatistics(const estimation::ShotStatistics& st) {
  Json ch = Json::Object();
  for (int c = 0; c < kRangeChannels; ++c) {
    Json one = Json::Object();
    const estimation::ResidualStatistics& s = st.channels[c];
    one.Set("count", Json::Integer(s.count));
    one.Set("rms", s.count ? Json::Number(InChannelUnit(c, s.rms)) : Json::Null());
    one.Set("max_abs", s.count ? Json::Number(InChannelUnit(c, s.max_abs)) : Json::Null());
    ch.Set(kChannelNamesWithUnit[c], std::move(one));
  }
  return ch;
}

Json StateJson(double t0_s, const Eigen::Matrix<double, 13, 1>& x) {
  const auto e = dynamics::EulerFromBodyToPlanet<double>(dynamics::BodyToPlanet<double, 13>(x));
  Json s = Json::Object();
  s.Set("t0_s", Json::Number(t0_s));
  s.Set("position_m", Json::Numbers({x[0], x[1], x[2]}));
  s.Set("velocity_body_m_s", Json::Numbers({x[3], x[4], x[5]}));
  s.Set("rates_rad_s", Json::Numbers({x[6], x[7], x[8]}));
  s.Set("quaternion", Json::Numbers({x[9], x[10], x[11], x[12]}));
  Json euler = Json::Object();
  euler.Set("phi", Json::Number(e.phi_rad / data::kRadPerDeg));
  euler.Set("theta", Json::Number(e.theta_rad / data::kRadPerDeg));
  euler.Set("psi", Json::Number(e.psi_rad / data::kRadPerDeg));
  s.Set("euler_deg", std::move(euler));
  return s;
}

// A reason string, null when empty (the statistic was computed).
Json Reason(const std::string& why) { return why.empty() ? Json::Null() : Json::String(why); }

std::string Fixed(double v, int significant) {
  return std::isfinite(v) ? data::FormatG(v, significant) : "-";
}

}  // namespace

Json RangeFitSettingsJson(const estimation::FitOptions& o) {
  Json settings = Json::Object();
  settings.Set("integrator", Json::String("dop853"));
  settings.Set("relative_tolerance", Json::Number(o.integration.relative_tolerance));
  settings.Set("absolute_tolerance", Json::Number(o.integration.absolute_tolerance));
  settings.Set("max_step_s", Json::Number(o.integration.max_step_s));
  settings.Set("max_steps", Json::Integer(o.integration.max_steps));
  settings.Set("max_iterations", Json::Integer(o.max_iterations));
  settings.Set("function_tolerance", Json::Number(o.function_tolerance));
  settings.Set("gradient_tolerance", Json::Number(o.gradient_tolerance));
  settings.Set("parameter_tolerance", Json::Number(o.parameter_tolerance));
  settings.Set("trust_region", Json::String(estimation::TrustRegionName(o.trust_region)));
  settings.Set("attitude_initial_guess_stations", Json::Integer(o.initial_guess_stations));
  settings.Set("integration_frame",
               Json::String(o.frame == dynamics::IntegrationFrame::kBody         ? "body"
                            : o.frame == dynamics::IntegrationFrame::kNonRolling ? "non_rolling"
                                                                                 : "auto"));
  return settings;
}

std::string NowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

const char* ChannelNameWithUnit(int channel) { return kChannelNamesWithUnit[channel]; }

double InChannelUnit(int channel, double value_si) {
  return channel >= estimation::kRangePhi ? value_si / data::kRadPerDeg : value_si;
}

std::string FitSummaryJson(const data::FitCase& c, const FitInputs& in,
                           const estimation::FitResult& r, const FitRunInfo& info) {
  const auto& db = c.model.aero;
  Json top = Json::Object();
  top.Set("format", Json::String("aerofit-fit-summary"));
  top.Set("version", Json::Integer(1));
  top.Set("case", Json::String(c.name));
  top.Set("case_file", Json::String(c.path));
  top.Set("description", Json::String(c.description));
  top.Set("time_utc", Json::String(info.time_utc));
  top.Set("starting_database", Json::String(c.aero_database_path));
  top.Set("fitted_database",
          info.fitted_database.empty() ? Json::Null() : Json::String(info.fitted_database));
  top.Set("converged", Json::Bool(r.converged));
  top.Set("covariance_computed", Json::Bool(r.usable));
  top.Set("covariance_not_computed", Reason(r.covariance_not_computed));
  top.Set("failure", Reason(r.failure));

  // The settings that define the coefficients.
  top.Set("reference", ReferenceJson(db, c.aero_metadata.centre_of_mass_m));
  top.Set("tie_yaw_to_pitch", Json::Bool(c.tie_yaw_to_pitch));

  Json loss = Json::Object();
  loss.Set("type", Json::String(c.loss));
  loss.Set("scale_sigma", c.loss == "none" ? Json::Null() : Json::Number(in.options.loss_scale));
  top.Set("loss", std::move(loss));
  top.Set("sigmas_nominal", Json::Bool(c.sigmas_nominal));
  top.Set("sigmas_scaled_by_reduced_chi_square", Json::Bool(r.sigmas_scaled));
  top.Set("sigma_scale_factor",
          Json::Number(r.sigmas_scaled ? std::sqrt(r.scaling_chi_square) : 1.0));

  const estimation::FitOptions& o = in.options;
  Json settings = RangeFitSettingsJson(o);
  settings.Set("early_stage_max_iterations", Json::Integer(o.early_stage_max_iterations));
  settings.Set("early_stage_function_tolerance", Json::Number(o.early_stage_function_tolerance));
  settings.Set("early_stage_relative_tolerance", Json::Number(o.early_stage_relative_tolerance));
  // The loss above is the last stage's; the stages before it fit by least squares
  // unless early_stage_robust_loss (aerofit/estimation/range/range_fit.hpp).
  settings.Set("early_stage_robust_loss", Json::Bool(o.early_stage_robust_loss));
  settings.Set(
      "jacobian_relative_tolerance",
      Json::Number(std::max(o.jacobian_relative_tolerance, o.integration.relative_tolerance)));
  settings.Set("outlier_threshold_sigma", Json::Number(o.outlier_threshold_sigma));
  top.Set("settings", std::move(settings));

  // The free aero parameters, in block order (as FitResult::aero).
  Json params = Json::Array();
  std::vector<std::string> names;
  std::size_t i = 0;
  for (std::size_t f = 0; f < in.free.size(); ++f)
    for (std::size_t k = 0; k < in.free[f].terms.size(); ++k, ++i) {
      Json p = Json::Object();
      const estimation::ParameterEstimate* e = i < r.aero.size() ? &r.aero[i] : nullptr;
      const std::string name = e ? e->name : in.free[f].Name(k);
      names.push_back(name);
      p.Set("name", Json::String(name));
      p.Set("coefficient", Json::String(estimation::CurveKey(in.free[f].curve)));
      p.Set("term", Json::Integer(in.free[f].terms[k]));
      const dynamics::Curve<double>& curve = estimation::CurveOf(db, in.free[f].curve);
      p.Set("form", Json::String(CurveFormName(curve.form)));
      p.Set("argument", Json::String(CurveArgumentName(curve.argument)));
      p.Set("initial", Json::Number(in.free[f].initial[k]));
      p.Set("value", e ? Json::Number(e->value) : Json::Null());
      p.Set("sigma", e && e->determined ? Json::Number(e->sigma) : Json::Null());
      p.Set("determined", Json::Bool(e && e->determined));
      p.Set("poorly_determined", Json::Bool(e && e->poorly_determined));
      // A rate term also in the other rate form (McCoy prints D/V, DREV D/(2V)).
      if (e)
        if (Json other = OtherRateFormJson(db, estimation::CurveKey(in.free[f].curve), e->value,
                                           e->determined ? e->sigma : NAN);
            !other.IsNull())
          p.Set("in_other_rate_form", std::move(other));
      p.Set("lower", Json::Number(in.free[f].lower[k]));
      p.Set("upper", Json::Number(in.free[f].upper[k]));
      params.Push(std::move(p));
    }
  top.Set("parameters", std::move(params));
  Json corr = Json::Object();
  corr.Set("names", Json::Strings(names));
  Json matrix = Json::Array();
  for (Eigen::Index a = 0; a < r.aero_correlation.rows(); ++a) {
    std::vector<double> row;
    for (Eigen::Index b = 0; b < r.aero_correlation.cols(); ++b)
      row.push_back(r.aero_correlation(a, b));
    matrix.Push(Json::Numbers(row));
  }
  corr.Set("matrix", std::move(matrix));
  top.Set("correlation", std::move(corr));
  top.Set("undetermined", Json::Strings(r.undetermined));

  Json shots = Json::Array();
  for (std::size_t s = 0; s < r.shot_ids.size(); ++s) {
    Json shot = Json::Object();
    shot.Set("id", Json::String(r.shot_ids[s]));
    shot.Set("t0_s", Json::Number(r.t0_s[s]));
    shot.Set(
        "stations",
        Json::Integer(s < in.shots.size() ? static_cast<long>(in.shots[s].stations.size()) : 0));
    shot.Set("stations_used", Json::Integer(s < r.shots.size() ? r.shots[s].stations_used : 0));
    shot.Set("stations_evaluated",
             Json::Integer(s < r.shots.size() ? r.shots[s].stations_evaluated : 0));
    shot.Set("failure", Reason(s < r.shots.size() ? r.shots[s].failure : ""));
    // The frame its flight was integrated in (settings.integration_frame).
    shot.Set("integration_frame",
             Json::String(s < r.non_rolling.size() && r.non_rolling[s] ? "non_rolling" : "body"));
    shot.Set("initial_state", StateJson(r.t0_s[s], r.initial_states[s]));
    Json sig = Json::Object();
    if (s < r.states.size())
      for (const auto& p : r.states[s])
        sig.Set(StateParameterName(p.name, r.shot_ids[s]),
                p.determined ? Json::Number(p.sigma) : Json::Null());
    shot.Set("state_sigmas", std::move(sig));
    if (s < r.shots.size()) shot.Set("residuals", ChannelStatistics(r.shots[s]));
    shots.Push(std::move(shot));
  }
  top.Set("shots", std::move(shots));

  Json stats = Json::Object();
  stats.Set("chi_square", Json::Number(r.chi_square));
  stats.Set("measurements", Json::Integer(r.measurements));
  stats.Set("parameters", r.parameters_counted ? Json::Integer(r.parameters) : Json::Null());
  stats.Set("dof", r.parameters_counted ? Json::Integer(r.dof) : Json::Null());
  stats.Set("reduced_chi_square", Json::Number(r.reduced_chi_square));
  stats.Set("not_computed", Reason(r.statistics_not_computed));
  top.Set("statistics", std::move(stats));

  Json solver = Json::Object();
  solver.Set("converged", Json::Bool(r.converged));
  solver.Set("termination", Json::String(r.termination));
  solver.Set("iterations", Json::Integer(r.iterations));
  solver.Set("initial_cost", Json::Number(r.initial_cost));
  solver.Set("final_cost", Json::Number(r.final_cost));
  solver.Set("cost_not_computed", Reason(r.cost_not_computed));
  solver.Set("failure", Reason(r.failure));
  solver.Set("wall_time_s", Json::Number(r.wall_time_s));
  solver.Set("residual_time_s", Json::Number(r.residual_time_s));
  solver.Set("jacobian_time_s", Json::Number(r.jacobian_time_s));
  solver.Set("linear_solver_time_s", Json::Number(r.linear_solver_time_s));
  solver.Set("residual_evaluations", Json::Integer(r.residual_evaluations));
  solver.Set("jacobian_evaluations", Json::Integer(r.jacobian_evaluations));
  solver.Set("memory_estimate_bytes",
             info.memory_estimate_bytes > 0
                 ? Json::Integer(static_cast<long>(info.memory_estimate_bytes))
                 : Json::Null());
  top.Set("solver", std::move(solver));

  Json outliers = Json::Array();
  for (const auto& ol : r.outliers) {
    Json one = Json::Object();
    one.Set("shot", Json::String(ol.shot));
    one.Set("station", Json::Integer(ol.station));
    one.Set("line", Json::Integer(ol.line));
    one.Set("channel", Json::String(kChannelNamesWithUnit[ol.channel]));
    one.Set("normalized_residual", Json::Number(ol.normalized_residual));
    outliers.Push(std::move(one));
  }
  top.Set("outliers", std::move(outliers));
  return top.Text() + "\n";
}

std::string ResidualsCsv(const std::vector<estimation::ResidualRow>& rows) {
  std::string s =
      "shot,station,line,t_s,channel,measured,simulated,residual,sigma,normalized_residual\n";
  // Appended cell by cell: GCC 12 warns falsely (-Wrestrict) on a + chain.
  auto cell = [&s](const std::string& text, char end = ',') {
    s.append(text);
    s.push_back(end);
  };
  for (const auto& row : rows) {
    const int c = row.channel;
    cell(row.shot);
    cell(std::to_string(row.station));
    cell(std::to_string(row.line));
    cell(data::FormatExact(row.t_s));
    cell(kChannelNamesWithUnit[c]);
    cell(row.present ? data::CsvCell(InChannelUnit(c, row.measured)) : "");
    cell(data::CsvCell(InChannelUnit(c, row.simulated)));
    cell(row.present ? data::CsvCell(InChannelUnit(c, row.residual)) : "");
    cell(row.present ? data::CsvCell(InChannelUnit(c, row.sigma)) : "");
    cell(row.present ? data::CsvCell(row.residual / row.sigma) : "", '\n');
  }
  return s;
}

std::string FittedStatesYaml(const data::FitCase& c, const estimation::FitResult& r) {
  std::vector<data::FittedShotState> shots;
  for (std::size_t s = 0; s < r.shot_ids.size(); ++s)
    shots.push_back({r.shot_ids[s], r.t0_s[s], r.initial_states[s]});
  return data::FittedStatesYaml(c.name, shots);
}

void PrintShotTable(const std::vector<estimation::ShotStatistics>& shots, std::ostream& out) {
  std::size_t w = 4;
  for (const auto& s : shots) w = std::max(w, s.id.size());
  out << "  " << Pad("shot", w, false) << "  stations  RMS residual:";
  for (int c = 0; c < kRangeChannels; ++c) out << Pad(kChannelNamesWithUnit[c], 11);
  out << "\n";
  for (const auto& s : shots) {
    out << "  " << Pad(s.id, w, false) << "  " << Pad(std::to_string(s.stations_used), 8)
        << "               ";
    for (int c = 0; c < kRangeChannels; ++c)
      out << Pad(s.channels[c].count ? Fixed(InChannelUnit(c, s.channels[c].rms), 3) : "-", 11);
    out << "\n";
  }
}

void PrintFitReport(const data::FitCase& c, const FitInputs& in, const estimation::FitResult& r,
                    std::ostream& out) {
  out << "aerofit fit: " << c.name << ": " << r.shot_ids.size() << " shot"
      << (r.shot_ids.size() == 1 ? "" : "s") << ", " << r.measurements << " measured values, "
      << (r.parameters_counted ? std::to_string(r.parameters) + " determined parameters"
                               : "determined parameters not computed: " + r.statistics_not_computed)
      << "\n";
  if (!r.failure.empty()) out << "  failed: " << r.failure << "\n";
  std::size_t w = 9;
  for (const auto& p : r.aero) w = std::max(w, p.name.size());
  if (!r.aero.empty()) {
    out << "  " << Pad("parameter", w, false) << Pad("start", 16) << Pad("fitted", 20) << "   "
        << "1-sigma\n";
    std::size_t i = 0;
    for (const auto& f : in.free)
      for (std::size_t k = 0; k < f.terms.size() && i < r.aero.size(); ++k, ++i) {
        const auto& p = r.aero[i];
        out << "  " << Pad(p.name, w, false) << Pad(Fixed(f.initial[k], 8), 16)
            << Pad(Fixed(p.value, 10), 20) << " ± "
            << (!p.determined            ? "UNDETERMINED (the data cannot see it)"
                : std::isfinite(p.sigma) ? Fixed(p.sigma, 3)
                                         : "not computed: " + r.covariance_not_computed)
            << (p.poorly_determined ? "   poorly determined (1-sigma > 50 % of the value)" : "")
            << "\n";
      }
    if (!r.usable)
      out << "  sigmas not computed: " << r.covariance_not_computed << "\n";
    else if (r.sigmas_scaled)
      out << "  sigmas scaled by sqrt(reduced chi-square) = "
          << Fixed(std::sqrt(r.reduced_chi_square), 4) << " (the stated sigmas are nominal)\n";
    else
      out << "  sigmas from the stated measurement sigmas (not scaled)\n";
  }
  if (!r.undetermined.empty()) {
    out << "  undetermined (the data cannot see them):";
    for (std::size_t k = 0; k < r.undetermined.size(); ++k)
      out << (k ? ", " : " ") << r.undetermined[k];
    out << "\n";
  }
  PrintShotTable(r.shots, out);
  if (std::isfinite(r.chi_square) && r.parameters_counted && std::isfinite(r.reduced_chi_square))
    out << "  chi-square " << Fixed(r.chi_square, 6) << ", " << r.dof << " dof, reduced "
        << Fixed(r.reduced_chi_square, 4) << "\n";
  else
    out << "  chi-square "
        << (std::isfinite(r.chi_square) ? Fixed(r.chi_square, 6) : std::string("not computed"))
        << ", dof " << (r.parameters_counted ? std::to_string(r.dof) : "not computed")
        << ", reduced chi-square not computed: " << r.statistics_not_computed << "\n";
  out << "  " << r.iterations << " iterations, " << Fixed(r.wall_time_s, 3) << " s (residuals "
      << Fixed(r.residual_time_s, 3) << " s, Jacobians " << Fixed(r.jacobian_time_s, 3)
      << " s, linear solver " << Fixed(r.linear_solver_time_s, 3) << " s), "
      << r.residual_evaluations << " residual and " << r.jacobian_evaluations
      << " Jacobian evaluations\n"
      << "  termination: " << r.termination << (r.converged ? "" : " (NOT CONVERGED)") << "\n";
  if (r.outliers.empty()) {
    out << "  outliers (|residual| > " << Fixed(in.options.outlier_threshold_sigma, 3)
        << " sigma): none\n";
  } else {
    out << "  outliers (|residual| > " << Fixed(in.options.outlier_threshold_sigma, 3)
        << " sigma):\n";
    for (const auto& o : r.outliers)
      out << "    shot " << o.shot << " station " << o.station << " (line " << o.line << ") "
          << kChannelNamesWithUnit[o.channel] << ": " << Fixed(o.normalized_residual, 3)
          << " sigma\n";
  }
}

}  // namespace aerofit::jobs

// disperse_summary.json and the printed summary of a Monte Carlo study.
#include <cmath>
#include <iomanip>
#include <sstream>

#include "aerofit/data/numbers.hpp"
#include "aerofit/estimation/dispersion/sample_statistics.hpp"
#include "aerofit/jobs/disperse_job.hpp"
#include "aerofit/jobs/summaries/json.hpp"

namespace aerofit::jobs {
namespace {

Json Triple(const std::array<double, 3>& v) { return Json::Numbers({v[0], v[1], v[2]}); }

// Nominal, mean, sd and the percentiles of one quantity over the samples.
Json SpreadJson(double nominal, std::vector<double> values) {
  Json j = Json::Object();
  const estimation::SampleMoments m = estimation::MomentsOf(values);
  j.Set("nominal", Json::Number(nominal));
  j.Set("mean", Json::Number(m.mean));
  j.Set("sd", Json::Number(m.sd));
  const auto pc = estimation::Percentiles(values, kEnvelopePercentiles);
  for (std::size_t k = 0; k < pc.size(); ++k)
    j.Set("p" + estimation::PercentileLabel(kEnvelopePercentiles[k]), Json::Number(pc[k]));
  return j;
}

std::vector<double> LastStation(const DisperseRun& run, const DispersedShot& shot, int q) {
  std::vector<double> v(static_cast<std::size_t>(run.Samples()));
  for (int s = 0; s < run.Samples(); ++s) v[s] = shot.Value(s, shot.Times() - 1, q);
  return v;
}

}  // namespace

std::string DisperseRun::SummaryJson() const {
  const data::Dispersions& d = inputs.dispersions;
  Json top = Json::Object();
  top.Set("format", Json::String("aerofit-disperse-summary"));
  top.Set("version", Json::Integer(1));
  top.Set("case", Json::String(inputs.case_name));
  top.Set("case_file", Json::String(inputs.case_path));
  top.Set("from_kind", Json::String(inputs.kind));
  top.Set("from", Json::String(inputs.from_dir));
  top.Set("seed", Json::Unsigned(options.seed));
  top.Set("samples", Json::Integer(options.samples));
  top.Set("first_sample", Json::Integer(first_sample));
  top.Set("samples_run", Json::Integer(Samples()));
  top.Set("failed_samples", Json::Integer(FailedSamples()));
  top.Set("failures", Json::Strings(failures));
  Json disp = Json::Object();
  disp.Set("aero", Json::String(d.aero_from_fit ? "fitted" : "none"));
  disp.Set("position_m", Triple(d.position_m));
  disp.Set("velocity_body_m_s", Triple(d.velocity_body_m_s));
  disp.Set("rates_rad_s", Triple(d.rates_rad_s));
  disp.Set("attitude_rad", Triple(d.attitude_rad));
  disp.Set("density_relative", Json::Number(d.density_relative));
  disp.Set("mass_relative", Json::Number(d.mass_relative));
  disp.Set("inertia_relative", Json::Number(d.inertia_relative));
  disp.Set("centre_of_mass_m", Triple(d.centre_of_mass_m));
  disp.Set("wind_ned_m_s", Triple(d.wind_ned_m_s));
  top.Set("dispersions", std::move(disp));
  // The terms drawn: the fit's value and sigma beside the samples' own mean and sd,
  // so that a reader sees the draws match the covariance they came from.
  Json terms = Json::Array();
  for (std::size_t k = 0; k < inputs.terms.size(); ++k) {
    const DispersedTerm& t = inputs.terms[k];
    std::vector<double> col(static_cast<std::size_t>(Samples()));
    for (int s = 0; s < Samples(); ++s) col[s] = aero_draws(s, static_cast<Eigen::Index>(k));
    const estimation::SampleMoments m = estimation::MomentsOf(col);
    Json j = Json::Object();
    j.Set("name", Json::String(t.name));
    j.Set("value", Json::Number(t.value));
    j.Set("sigma", Json::Number(d.aero_from_fit ? t.sigma : 0.0));
    j.Set("sample_mean", Json::Number(m.mean));
    j.Set("sample_sd", Json::Number(m.sd));
    terms.Push(std::move(j));
  }
  top.Set("aero_terms", std::move(terms));
  std::vector<double> percent(kEnvelopePercentiles.begin(), kEnvelopePercentiles.end());
  top.Set("percentiles", Json::Numbers(percent));
  Json shots_json = Json::Array();
  for (const DispersedShot& shot : shots) {
    Json j = Json::Object();
    j.Set("id", Json::String(shot.shot));
    j.Set("t_last_s", Json::Number(shot.times_s.back()));
    Json last = Json::Object();
    for (int q = 0; q < kDispersedQuantities; ++q)
      last.Set(
          DispersedQuantityName(q),
          SpreadJson(
              shot.nominal[static_cast<std::size_t>(shot.Times() - 1) * kDispersedQuantities + q],
              LastStation(*this, shot, q)));
    j.Set("last_station", std::move(last));
    j.Set("alpha_t_max_deg", SpreadJson(shot.nominal_alpha_t_max_deg, shot.alpha_t_max_deg));
    shots_json.Push(std::move(j));
  }
  top.Set("shots", std::move(shots_json));
  return top.Text() + "\n";
}

std::string DisperseRun::FullReport() const {
  std::ostringstream out;
  out << "aerofit disperse: " << inputs.case_name << " from " << inputs.from_dir << ": "
      << Samples() << " sample" << (Samples() == 1 ? "" : "s") << " (seed " << options.seed << "), "
      << FailedSamples() << " failed, " << data::FormatG(wall_time_s, 3) << " s\n";
  for (const std::string& f : failures) out << "  failed: " << f << "\n";
  for (const DispersedShot& shot : shots) {
    out << (inputs.kind == "fit" ? "shot " : "flight ") << shot.shot
        << " at t = " << data::FormatG(shot.times_s.back(), 6)
        << (inputs.kind == "fit" ? " s (the last station)\n" : " s (the last sample)\n");
    out << "  " << std::left << std::setw(16) << "quantity" << std::right;
    for (const char* h : {"nominal", "mean", "sd", "p01", "p99"}) out << std::setw(14) << h;
    out << "\n";
    const auto line = [&](const std::string& name, double nominal, std::vector<double> v) {
      const estimation::SampleMoments m = estimation::MomentsOf(v);
      const auto pc = estimation::Percentiles(v, std::array<double, 2>{1.0, 99.0});
      out << "  " << std::left << std::setw(16) << name << std::right;
      for (double x : {nominal, m.mean, m.sd, pc[0], pc[1]})
        out << std::setw(14) << data::FormatG(x, 6);
      out << "\n";
    };
    for (int q = 0; q < kDispersedQuantities; ++q)
      line(DispersedQuantityName(q),
           shot.nominal[static_cast<std::size_t>(shot.Times() - 1) * kDispersedQuantities + q],
           LastStation(*this, shot, q));
    line("alpha_t_max_deg", shot.nominal_alpha_t_max_deg, shot.alpha_t_max_deg);
  }
  return out.str();
}

}  // namespace aerofit::jobs

// The flight-case kind of the validate job (aerofit/jobs/validate_job.hpp): every flight
// reconstructed with the database held (estimation::Reconstruct with no free
// coefficient: the segment states, and the sensor biases where the case estimates
// them), its residuals judged per flight and channel with the rule of range cases.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "aerofit/data/numbers.hpp"
#include "aerofit/estimation/flight/flight_fit.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/summaries/fit_summary.hpp"
#include "aerofit/jobs/summaries/flight_estimates_json.hpp"
#include "aerofit/jobs/summaries/json.hpp"
#include "aerofit/jobs/summaries/reconstruct_summary.hpp"
#include "aerofit/jobs/summaries/reference_json.hpp"
#include "jobs/summaries/validate_summary.hpp"
#include "jobs/validate_kinds.hpp"

namespace aerofit::jobs {
namespace {

using estimation::kFlightChannels;
using estimation::kFlightChannelSiNames;

// How many of the worst samples the summary lists, as for range cases.
constexpr std::size_t kWorstListed = 10;

const char* const kRule =
    "a flight's channel is consistent when the RMS of residual/sigma over its samples is "
    "at most tolerance_sigma; a flight is consistent when its reconstruction with the "
    "database held converged and every fitted channel is consistent; the database is "
    "consistent when every flight is";

// The kWorstListed samples of largest |residual / sigma| over all flights, largest
// first: flight, data file, line, time, channel, residual / sigma.
Json WorstSamples(const std::vector<estimation::FlightResidualRow>& rows,
                  const std::map<std::string, std::string>& data_file_of) {
  std::vector<const estimation::FlightResidualRow*> order;
  for (const auto& row : rows)
    if (std::isfinite(row.residual / row.sigma)) order.push_back(&row);
  const std::size_t n = std::min(kWorstListed, order.size());
  std::partial_sort(order.begin(), order.begin() + n, order.end(),
                    [](const auto* a, const auto* b) {
                      return std::abs(a->residual / a->sigma) > std::abs(b->residual / b->sigma);
                    });
  Json worst = Json::Array();
  for (std::size_t k = 0; k < n; ++k) {
    const estimation::FlightResidualRow& w = *order[k];
    const auto file = data_file_of.find(w.flight);
    Json j = Json::Object();
    j.Set("unit", Json::String(w.flight));
    j.Set("data", Json::String(file == data_file_of.end() ? "" : file->second));
    j.Set("line", Json::Integer(w.line));
    j.Set("t_s", Json::Number(w.t_s));
    j.Set("channel", Json::String(kFlightChannelSiNames[w.channel]));
    j.Set("normalized_residual", Json::Number(w.residual / w.sigma));
    worst.Push(std::move(j));
  }
  return worst;
}

}  // namespace

ValidateRun ValidateFlight(const ValidateInputs& inputs, double tolerance_sigma) {
  const data::FlightCase& c = *inputs.flight_case;
  const ReconstructInputs& in = inputs.flight_inputs;
  const std::string time_utc = NowUtc();
  estimation::ReconstructResult r;
  try {
    r = estimation::Reconstruct(in.flights, inputs.flown, {}, in.options);
  } catch (const std::exception& e) {
    throw JobError(JobError::Kind::kFailed, c.path + ": the state fit failed: " + e.what());
  }

  // The decision, flight by flight and channel by channel.
  const double tol = tolerance_sigma;
  struct Failure {
    double rms;
    std::string what;
  };
  std::vector<Failure> failed;
  bool consistent = r.converged;
  if (!r.converged)
    failed.push_back({HUGE_VAL, "the reconstruction did not converge: " + r.termination});
  Json flights = Json::Array();
  for (std::size_t f = 0; f < r.flights.size(); ++f) {
    Json fj = Json::Object();
    fj.Set("id", Json::String(r.flights[f].id));
    bool flight_ok = r.converged;
    Json channels = Json::Object();
    for (int ch = 0; ch < kFlightChannels; ++ch) {
      const auto& st = r.statistics[f][ch];
      if (st.count == 0) continue;
      const bool ok = st.rms_normalized <= tol;
      flight_ok = flight_ok && ok;
      if (!ok)
        failed.push_back(
            {st.rms_normalized, r.flights[f].id + " " + kFlightChannelSiNames[ch] +
                                    " (worst at t = " + data::FormatG(st.worst_t_s, 6) +
                                    " s, line " + std::to_string(st.worst_line) + ")"});
      Json s = Json::Object();
      s.Set("count", Json::Integer(st.count));
      s.Set("rms_normalized", Json::Number(st.rms_normalized));
      s.Set("rms", Json::Number(st.rms));
      s.Set("max_abs", Json::Number(st.max_abs));
      s.Set("worst_t_s", Json::Number(st.worst_t_s));
      s.Set("worst_line", Json::Integer(st.worst_line));
      s.Set("consistent", Json::Bool(ok));
      channels.Set(kFlightChannelSiNames[ch], s);
    }
    fj.Set("consistent", Json::Bool(flight_ok));
    fj.Set("channels", channels);
    // What the state fit estimated with the database held (the biases can absorb
    // part of a database error; docs/validate.md).
    SetFlightEstimates(r.flights[f], in.options, &fj);
    flights.Push(fj);
    consistent = consistent && flight_ok;
  }
  std::sort(failed.begin(), failed.end(),
            [](const Failure& a, const Failure& b) { return a.rms > b.rms; });
  std::map<std::string, std::string> flight_files;
  for (const auto& fl : c.flights) flight_files[fl.id] = fl.data_path;

  Json top = Json::Object();
  top.Set("format", Json::String("aerofit-validate-summary"));
  top.Set("version", Json::Integer(kValidateSummaryVersion));
  top.Set("kind", Json::String("flight"));
  top.Set("case", Json::String(c.name));
  top.Set("case_file", Json::String(c.path));
  top.Set("description", Json::String(c.description));
  top.Set("time_utc", Json::String(time_utc));
  top.Set("database", DatabaseJson(inputs.aero_path, inputs.database));
  top.Set("tolerance_sigma", Json::Number(tol));
  top.Set("decision_rule", Json::String(kRule));
  top.Set("consistent", Json::Bool(consistent));
  std::vector<std::pair<double, std::string>> failed_items;
  for (const auto& w : failed) failed_items.push_back({w.rms, w.what});
  top.Set("failed", FailedJson(failed_items));
  top.Set("reference",
          ReferenceJson(inputs.database.database, inputs.database.metadata.centre_of_mass_m));
  top.Set("tie_yaw_to_pitch", Json::Bool(c.tie_yaw_to_pitch));
  top.Set("converged", Json::Bool(r.converged));
  top.Set("termination", Json::String(r.termination));
  top.Set("segments", Json::Integer(in.options.segments));
  top.Set("flights", flights);
  top.Set("worst", WorstSamples(r.residuals, flight_files));
  Json stats = Json::Object();
  stats.Set("chi_square", Json::Number(r.chi_square));
  stats.Set("measurements", Json::Integer(r.measurements));
  stats.Set("parameters", Json::Integer(r.parameters));
  stats.Set("dof", Json::Integer(r.dof));
  stats.Set("reduced_chi_square", Json::Number(r.reduced_chi_square));
  top.Set("statistics", std::move(stats));

  ValidateRun run;
  run.kind = ValidateKind::kFlight;
  run.case_name = c.name;
  run.tolerance_sigma = tolerance_sigma;
  run.consistent = consistent;
  for (const auto& f : failed) run.failed.push_back(f.what);
  run.summary_json_ = top.Text() + "\n";
  run.residuals_csv_ = FlightResidualsCsv(r.residuals);
  std::ostringstream out;
  out << "aerofit validate: " << c.name << " against " << inputs.aero_path << ": "
      << r.flights.size() << " flight(s), the states (and sensor biases) fitted with the "
      << "database held; tolerance " << data::FormatG(tol, 4) << " sigma\n";
  char line[160];
  for (std::size_t f = 0; f < r.flights.size(); ++f) {
    out << "  " << r.flights[f].id << ":  channel        count  RMS/sigma\n";
    for (int ch = 0; ch < kFlightChannels; ++ch) {
      const auto& st = r.statistics[f][ch];
      if (st.count == 0) continue;
      std::snprintf(line, sizeof line, "    %-14s %7d %9.3f%s\n", kFlightChannelSiNames[ch],
                    st.count, st.rms_normalized, st.rms_normalized <= tol ? "" : "  *");
      out << line;
    }
  }
  if (consistent) {
    out << "  consistent: every flight and channel within " << data::FormatG(tol, 4) << " sigma\n";
  } else {
    out << "  NOT consistent; worst:\n";
    for (std::size_t k = 0; k < failed.size() && k < 5; ++k)
      out << "    " << failed[k].what << ": RMS/sigma " << data::FormatG(failed[k].rms, 4) << "\n";
  }
  run.report_ = out.str();
  return run;
}

}  // namespace aerofit::jobs

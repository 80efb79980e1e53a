// The range-case kind of the validate job (aerofit/jobs/validate_job.hpp): each shot's
// initial state fitted alone with the database held, then judged per channel.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "aerofit/data/numbers.hpp"
#include "aerofit/estimation/range/range_fit.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/summaries/fit_summary.hpp"
#include "aerofit/jobs/summaries/json.hpp"
#include "aerofit/jobs/summaries/reference_json.hpp"
#include "estimation/toolkit/job_control.hpp"
#include "jobs/summaries/table_text.hpp"
#include "jobs/summaries/validate_summary.hpp"
#include "jobs/validate_kinds.hpp"

namespace aerofit::jobs {
namespace {

using estimation::kRangeChannels;

// How many of the worst stations the summary lists (the table prints fewer).
constexpr std::size_t kWorstListed = 10;
constexpr std::size_t kWorstPrinted = 5;

const char* const kDecisionRule =
    "a shot's channel is consistent when the RMS of residual/sigma over its measured "
    "stations is at most tolerance_sigma; a shot is consistent when its state fit "
    "converged, its fitted state flew through every station, and every channel it "
    "measures is consistent; the database is consistent when every shot is";

// ---------------------------------------------------------------------------
// The check of each shot.

struct ChannelCheck {
  estimation::ResidualStatistics residuals;  // m or rad
  bool consistent = true;
};

struct ShotCheck {
  std::string id, data_file;
  int stations = 0;
  bool fit_converged = false, flown = false;
  std::string termination;
  int iterations = 0;
  double t0_s = 0.0;
  Eigen::Matrix<double, 13, 1> x0 = Eigen::Matrix<double, 13, 1>::Zero();
  std::array<ChannelCheck, kRangeChannels> channels{};
  bool consistent = false;
  double worst_rms = 0.0;  // the largest channel RMS
  int worst_channel = -1;
};

struct WorstStation {
  std::string shot, data_file;
  int station, line, channel;
  double t_s, normalized;
};

struct Validation {
  std::vector<ShotCheck> shots;
  std::vector<estimation::ResidualRow> rows;
  std::vector<WorstStation> worst;  // by |residual / sigma|, largest first
  double chi_square = 0.0;
  int measurements = 0;
  bool consistent = false;
};

ShotCheck CheckShot(const data::FitShot& shot, const estimation::FitResult& r, double tolerance,
                    std::vector<estimation::ResidualRow>* rows) {
  ShotCheck s;
  s.id = shot.id;
  s.data_file = shot.data.file;
  s.stations = static_cast<int>(shot.data.stations.size());
  s.fit_converged = r.converged;
  // The shot that could not be flown says where and why (FitResult::failure).
  s.termination = r.termination + (r.failure.empty() ? "" : "; " + r.failure);
  s.iterations = r.iterations;
  if (!r.t0_s.empty()) s.t0_s = r.t0_s[0];
  if (!r.initial_states.empty()) s.x0 = r.initial_states[0];
  // Flown through every station: rows of a shot whose integration stopped hold only
  // the stations before it.
  s.flown = !r.residuals.empty() && (r.shots.empty() || r.shots[0].failure.empty());
  rows->insert(rows->end(), r.residuals.begin(), r.residuals.end());
  const estimation::ShotStatistics stats = estimation::ShotStatisticsOf(shot.id, r.residuals);
  bool all = true;
  for (int c = 0; c < kRangeChannels; ++c) {
    ChannelCheck& ch = s.channels[c];
    ch.residuals = stats.channels[c];
    const double rms = ch.residuals.rms_normalized;
    ch.consistent = ch.residuals.count == 0 || rms <= tolerance;
    all = all && ch.consistent;
    if (ch.residuals.count > 0 && rms > s.worst_rms) {
      s.worst_rms = rms;
      s.worst_channel = c;
    }
  }
  s.consistent = s.fit_converged && s.flown && all;
  return s;
}

/// Each shot alone: its initial state fitted with `db` held (no free coefficient),
/// then judged.
Validation ValidateRangeShots(const data::FitCase& c, const FitInputs& in,
                              const dynamics::AeroDatabase<double>& db, double tolerance) {
  Validation v;
  v.consistent = true;
  for (std::size_t k = 0; k < c.shots.size(); ++k) {
    estimation::ThrowIfCancelled();  // Ctrl-C from Python (the fit checks it per iteration too)
    const estimation::FitResult r = estimation::FitRange({in.shots[k]}, db, {}, in.options);
    ShotCheck s = CheckShot(c.shots[k], r, tolerance, &v.rows);
    v.consistent = v.consistent && s.consistent;
    v.shots.push_back(std::move(s));
  }
  for (const estimation::ResidualRow& row : v.rows) {
    if (!row.present) continue;
    const double z = row.residual / row.sigma;
    v.chi_square += z * z;
    ++v.measurements;
    std::string file;
    for (const data::FitShot& s : c.shots)
      if (s.id == row.shot) file = s.data.file;
    v.worst.push_back({row.shot, file, row.station, row.line, row.channel, row.t_s, z});
  }
  std::stable_sort(v.worst.begin(), v.worst.end(), [](const auto& a, const auto& b) {
    return std::abs(a.normalized) > std::abs(b.normalized);
  });
  if (v.worst.size() > kWorstListed) v.worst.resize(kWorstListed);
  return v;
}

// ---------------------------------------------------------------------------
// Output.

std::string FixedDecimals(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// The shot-channels (and shots) that fail, worst first ("shot3 theta_deg"), each
// with its RMS of residual/sigma (infinite for a state fit that failed).
std::vector<std::pair<double, std::string>> FailedItems(const Validation& v) {
  std::vector<std::pair<double, std::string>> failed;
  for (const ShotCheck& s : v.shots) {
    if (!s.fit_converged) failed.push_back({HUGE_VAL, s.id + " state fit"});
    if (!s.flown) failed.push_back({HUGE_VAL, s.id + " flight through its stations"});
    for (int c = 0; c < kRangeChannels; ++c)
      if (!s.channels[c].consistent)
        failed.push_back(
            {s.channels[c].residuals.rms_normalized, s.id + " " + ChannelNameWithUnit(c)});
  }
  std::stable_sort(failed.begin(), failed.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  return failed;
}

std::vector<std::string> FailedNames(const Validation& v) {
  std::vector<std::string> names;
  for (const auto& f : FailedItems(v)) names.push_back(f.second);
  return names;
}

std::string SummaryJson(const data::FitCase& c, const FitInputs& in, const std::string& aero_path,
                        double tolerance_sigma, const data::AeroDatabaseFile& db,
                        const Validation& v, const std::string& time_utc) {
  Json top = Json::Object();
  top.Set("format", Json::String("aerofit-validate-summary"));
  top.Set("version", Json::Integer(kValidateSummaryVersion));
  top.Set("kind", Json::String("range"));
  top.Set("case", Json::String(c.name));
  top.Set("case_file", Json::String(c.path));
  top.Set("description", Json::String(c.description));
  top.Set("time_utc", Json::String(time_utc));
  top.Set("database", DatabaseJson(aero_path, db));
  top.Set("tolerance_sigma", Json::Number(tolerance_sigma));
  top.Set("decision_rule", Json::String(kDecisionRule));
  top.Set("consistent", Json::Bool(v.consistent));
  top.Set("failed", FailedJson(FailedItems(v)));

  top.Set("reference", ReferenceJson(db.database, db.metadata.centre_of_mass_m));
  top.Set("tie_yaw_to_pitch", Json::Bool(c.tie_yaw_to_pitch));

  const estimation::FitOptions& o = in.options;
  Json settings = RangeFitSettingsJson(o);
  settings.Set("jacobian_relative_tolerance", Json::Number(o.jacobian_relative_tolerance));
  Json loss = Json::Object();
  loss.Set("type", Json::String(c.loss));
  loss.Set("scale_sigma", c.loss == "none" ? Json::Null() : Json::Number(o.loss_scale));
  settings.Set("loss", std::move(loss));
  settings.Set("fitted", Json::String("each shot's initial state alone, the database held"));
  top.Set("settings", std::move(settings));

  Json shots = Json::Array();
  for (const ShotCheck& s : v.shots) {
    Json j = Json::Object();
    j.Set("id", Json::String(s.id));
    j.Set("data", Json::String(s.data_file));
    j.Set("stations", Json::Integer(s.stations));
    j.Set("consistent", Json::Bool(s.consistent));
    Json fit = Json::Object();
    fit.Set("converged", Json::Bool(s.fit_converged));
    fit.Set("flown_through_every_station", Json::Bool(s.flown));
    fit.Set("termination", Json::String(s.termination));
    fit.Set("iterations", Json::Integer(s.iterations));
    j.Set("state_fit", std::move(fit));
    Json x0 = Json::Object();
    x0.Set("t0_s", Json::Number(s.t0_s));
    x0.Set("position_m", Json::Numbers({s.x0[0], s.x0[1], s.x0[2]}));
    x0.Set("velocity_body_m_s", Json::Numbers({s.x0[3], s.x0[4], s.x0[5]}));
    x0.Set("rates_rad_s", Json::Numbers({s.x0[6], s.x0[7], s.x0[8]}));
    x0.Set("quaternion", Json::Numbers({s.x0[9], s.x0[10], s.x0[11], s.x0[12]}));
    j.Set("initial_state", std::move(x0));
    Json channels = Json::Object();
    for (int c = 0; c < kRangeChannels; ++c) {
      const ChannelCheck& check = s.channels[c];
      const estimation::ResidualStatistics& ch = check.residuals;
      Json one = Json::Object();
      one.Set("count", Json::Integer(ch.count));
      const bool any = ch.count > 0;
      one.Set("rms_normalized", any ? Json::Number(ch.rms_normalized) : Json::Null());
      one.Set("max_abs_normalized", any ? Json::Number(ch.max_abs_normalized) : Json::Null());
      one.Set("rms", any ? Json::Number(InChannelUnit(c, ch.rms)) : Json::Null());
      one.Set("worst_station", any ? Json::Integer(ch.worst_station) : Json::Null());
      one.Set("worst_line", any ? Json::Integer(ch.worst_line) : Json::Null());
      one.Set("consistent", any ? Json::Bool(check.consistent) : Json::Null());
      channels.Set(ChannelNameWithUnit(c), std::move(one));
    }
    j.Set("channels", std::move(channels));
    shots.Push(std::move(j));
  }
  top.Set("shots", std::move(shots));

  Json worst = Json::Array();
  for (const WorstStation& w : v.worst) {
    Json j = Json::Object();
    j.Set("unit", Json::String(w.shot));
    j.Set("station", Json::Integer(w.station));
    j.Set("data", Json::String(w.data_file));
    j.Set("line", Json::Integer(w.line));
    j.Set("t_s", Json::Number(w.t_s));
    j.Set("channel", Json::String(ChannelNameWithUnit(w.channel)));
    j.Set("normalized_residual", Json::Number(w.normalized));
    worst.Push(std::move(j));
  }
  top.Set("worst", std::move(worst));

  Json stats = Json::Object();
  const int parameters = 12 * static_cast<int>(v.shots.size());
  stats.Set("chi_square", Json::Number(v.chi_square));
  stats.Set("measurements", Json::Integer(v.measurements));
  stats.Set("parameters", Json::Integer(parameters));
  const int dof = v.measurements - parameters;
  stats.Set("dof", Json::Integer(dof));
  stats.Set("reduced_chi_square", dof > 0 ? Json::Number(v.chi_square / dof) : Json::Null());
  top.Set("statistics", std::move(stats));
  return top.Text() + "\n";
}

void PrintTable(const data::FitCase& c, const std::string& aero_path, double tol,
                const Validation& v, std::ostream& out) {
  out << "aerofit validate: " << c.name << " (" << c.path << ") with " << aero_path << "\n  "
      << v.shots.size() << " shot" << (v.shots.size() == 1 ? "" : "s")
      << ", each shot's initial state fitted with the database held; tolerance "
      << data::FormatG(tol, 6) << " sigma (RMS of residual/sigma per shot and channel)\n";
  out << "  " << Pad("shot", 12, false) << Pad("state fit", 16, false);
  for (int ch = 0; ch < kRangeChannels; ++ch) out << Pad(ChannelNameWithUnit(ch), 10) << " ";
  out << "  result\n";
  for (const ShotCheck& s : v.shots) {
    out << "  " << Pad(s.id, 12, false)
        << Pad(!s.fit_converged ? "not converged" : (s.flown ? "converged" : "not flown"), 16,
               false);
    for (int ch = 0; ch < kRangeChannels; ++ch) {
      const ChannelCheck& cc = s.channels[ch];
      out << Pad(cc.residuals.count == 0
                     ? "-"
                     : FixedDecimals(cc.residuals.rms_normalized, 2) + (cc.consistent ? " " : "*"),
                 11);
    }
    out << "  " << (s.consistent ? "pass" : "FAIL") << "\n";
  }
  out << "  (RMS of residual/sigma; * above " << data::FormatG(tol, 6) << "; - not measured)\n";
  for (const ShotCheck& s : v.shots)
    if (!s.fit_converged || !s.flown)
      out << "  shot " << s.id << ": the state fit "
          << (s.fit_converged ? "converged" : "did not converge") << ": " << s.termination << "\n";
  if (!v.worst.empty()) {
    out << "  worst stations (|residual/sigma|):\n";
    for (std::size_t k = 0; k < std::min(kWorstPrinted, v.worst.size()); ++k) {
      const WorstStation& w = v.worst[k];
      out << "    " << w.shot << " station " << w.station << " (" << w.data_file << " line "
          << w.line << ", t = " << data::FormatG(w.t_s, 6) << " s) "
          << ChannelNameWithUnit(w.channel) << ": " << FixedDecimals(w.normalized, 2) << " sigma\n";
    }
  }
  if (v.consistent) {
    out << "  the database is consistent with the data: every shot and channel within "
        << data::FormatG(tol, 6) << " sigma RMS\n";
    return;
  }
  std::vector<const ShotCheck*> failed;
  for (const ShotCheck& s : v.shots)
    if (!s.consistent) failed.push_back(&s);
  std::stable_sort(failed.begin(), failed.end(), [](const ShotCheck* a, const ShotCheck* b) {
    const double wa = a->fit_converged && a->flown ? a->worst_rms : HUGE_VAL;
    const double wb = b->fit_converged && b->flown ? b->worst_rms : HUGE_VAL;
    return wa > wb;
  });
  out << "  the database is NOT consistent with the data: " << failed.size() << " of "
      << v.shots.size() << " shots exceed the tolerance\n";
  const ShotCheck& w = *failed.front();
  out << "  worst shot: " << w.id;
  if (w.worst_channel >= 0)
    out << " (" << ChannelNameWithUnit(w.worst_channel) << " RMS " << FixedDecimals(w.worst_rms, 2)
        << " sigma, worst at station " << w.channels[w.worst_channel].residuals.worst_station
        << ", " << w.data_file << " line " << w.channels[w.worst_channel].residuals.worst_line
        << ")";
  out << "\n  failed:";
  const std::vector<std::string> names = FailedNames(v);
  for (std::size_t k = 0; k < names.size(); ++k) out << (k ? ", " : " ") << names[k];
  out << "\n";
}

}  // namespace

ValidateRun ValidateRange(const ValidateInputs& in, double tolerance_sigma) {
  const data::FitCase& c = *in.range_case;
  const std::string time_utc = NowUtc();
  Validation v;
  try {
    v = ValidateRangeShots(c, in.range_inputs, in.flown, tolerance_sigma);
  } catch (const std::exception& e) {
    throw JobError(JobError::Kind::kFailed, c.path + ": the state fit failed: " + e.what());
  }
  ValidateRun run;
  run.kind = ValidateKind::kRange;
  run.case_name = c.name;
  run.tolerance_sigma = tolerance_sigma;
  run.consistent = v.consistent;
  run.failed = FailedNames(v);
  run.summary_json_ =
      SummaryJson(c, in.range_inputs, in.aero_path, tolerance_sigma, in.database, v, time_utc);
  run.residuals_csv_ = ResidualsCsv(v.rows);
  std::ostringstream report;
  PrintTable(c, in.aero_path, tolerance_sigma, v, report);
  run.report_ = report.str();
  return run;
}

}  // namespace aerofit::jobs

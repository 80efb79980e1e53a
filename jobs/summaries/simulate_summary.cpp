#include "aerofit/jobs/summaries/simulate_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "aerofit/data/numbers.hpp"
#include "data/settings_names.hpp"

namespace aerofit::jobs {
namespace {

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// JSON has no infinity: an unlimited step is null.

// Members of one JSON object, written in order, indented by `indent`.
class JsonObject {
 public:
  explicit JsonObject(int indent) : indent_(indent) {}
  JsonObject& Raw(const std::string& key, const std::string& value) {
    text_ += (text_.empty() ? "" : ",\n") + std::string(indent_ + 2, ' ') + JsonString(key) + ": " +
             value;
    return *this;
  }
  JsonObject& String(const std::string& key, const std::string& v) {
    return Raw(key, JsonString(v));
  }
  JsonObject& Number(const std::string& key, double v) { return Raw(key, data::JsonNumberText(v)); }
  JsonObject& Integer(const std::string& key, long v) { return Raw(key, std::to_string(v)); }
  std::string Text() const { return "{\n" + text_ + "\n" + std::string(indent_, ' ') + "}"; }

 private:
  int indent_;
  std::string text_;
};

// The lowest and highest altitude (m) of the samples; false when there are none.
bool AltitudeSpan(const dynamics::SimulationResult& result, double* low_m, double* high_m) {
  if (result.samples.empty()) return false;
  *low_m = *high_m = -result.samples.front().x[dynamics::kPositionIndex + 2];
  for (const auto& s : result.samples) {
    const double h_m = -s.x[dynamics::kPositionIndex + 2];
    *low_m = std::min(*low_m, h_m);
    *high_m = std::max(*high_m, h_m);
  }
  return true;
}

}  // namespace

std::string AtmosphereRangeWarning(const data::CaseFile& c,
                                   const dynamics::SimulationResult& result) {
  const dynamics::Atmosphere& air = c.model.atmosphere;
  double defined_low_m = 0.0, defined_high_m = 0.0, low_m = 0.0, high_m = 0.0;
  if (!air.DefinedRange(&defined_low_m, &defined_high_m) || !AltitudeSpan(result, &low_m, &high_m))
    return "";
  const auto km = [](double m) { return data::FormatG(m / 1000.0, 6) + " km"; };
  const std::string model = std::string("the ") + air.Name() + " atmosphere";
  std::string text;
  // 1 mm of slack: a ground event ends at h = 0 give or take round-off (1e-33 m).
  constexpr double kSlack_m = 1e-3;
  if (low_m < defined_low_m - kSlack_m)
    text = "the flight went down to h = " + km(low_m) + ", below the lowest altitude of " + model +
           " (" + km(defined_low_m) + ")";
  if (high_m > defined_high_m + kSlack_m)
    text += (text.empty() ? "the flight went up to h = " : " and up to h = ") + km(high_m) +
            (text.empty() ? ", above the highest altitude of " + model : ", above its highest") +
            " (" + km(defined_high_m) + ")";
  if (!text.empty()) text += "; its end values were held there";
  return text;
}

std::string SimulateSummaryJson(const data::CaseFile& c, const dynamics::SimulationResult& result,
                                long rows, double wall_s) {
  const dynamics::SimulationSettings& s = c.settings;
  const auto& db = c.model.aero;
  JsonObject settings(2);
  settings.String("attitude", data::NameOf(data::AttitudeNames(), s.attitude))
      .String("formulation", data::NameOf(data::FormulationNames(), s.formulation))
      .String("integrator", data::NameOf(data::IntegratorNames(), s.integrator))
      .Number("relative_tolerance", s.relative_tolerance)
      .Number("absolute_tolerance", s.absolute_tolerance)
      .Number("fixed_step_s", s.fixed_step_s)
      .Number("max_step_s", s.max_step_s)
      .Integer("max_steps", s.max_steps);
  JsonObject reference(2);
  reference.Number("length_m", db.reference_length_m)
      .Number("area_m2", db.reference_area_m2)
      .Number("roll_length_m", db.roll_length_m)
      .Number("pitch_length_m", db.pitch_length_m)
      .Number("yaw_length_m", db.yaw_length_m)
      .String("rate_nondim", data::NameOf(data::RateNondimNames(), db.rate_nondim))
      .String("static_model", data::NameOf(data::StaticModelNames(), db.static_model));
  JsonObject cm(2);
  cm.Number("xi_m", c.model.r_cm_m[0])
      .Number("eta_m", c.model.r_cm_m[1])
      .Number("zeta_m", c.model.r_cm_m[2]);
  const std::string warning = AtmosphereRangeWarning(c, result);
  JsonObject top(0);
  top.String("case", c.name)
      .String("case_file", c.path)
      .String("aero_database", c.aero_database_path)
      .Raw("settings", settings.Text())
      .Raw("reference", reference.Text())
      .Raw("centre_of_mass_m", cm.Text())
      .Number("t0_s", c.t0_s)
      .Number("t_end_s", c.plan.t_end_s)
      .String("status", result.ok() ? "ok" : "failed")
      .String("termination", result.termination)
      .Number("t_final_s", result.t_final_s)
      .Raw("atmosphere_warning", warning.empty() ? "null" : JsonString(warning))
      .Integer("samples", rows)
      .Integer("rhs_evaluations", result.rhs_evaluations)
      .Integer("steps", result.steps)
      .Number("wall_time_s", wall_s);
  return top.Text() + "\n";
}

}  // namespace aerofit::jobs

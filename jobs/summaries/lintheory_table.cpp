#include "aerofit/jobs/summaries/lintheory_table.hpp"

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <string_view>

#include "aerofit/data/numbers.hpp"
#include "aerofit/jobs/summaries/json.hpp"
#include "aerofit/jobs/summaries/reference_json.hpp"
#include "jobs/summaries/published_names.hpp"
#include "jobs/summaries/table_text.hpp"

namespace aerofit::jobs {
namespace {

using estimation::Estimate;
using estimation::LinearReduction;

// A CSV cell: the number, or empty when it was not determined.

struct Column {
  const char* name;
  double (*value)(const LinearReduction&);
};

// Value and sigma columns of the estimates, in Table VII's order.
struct EstimateColumn {
  const char* name;
  const Estimate LinearReduction::*member;
  double scale;  // to the column's unit
};

const EstimateColumn kEstimates[] = {
    {"speed_m_s", &LinearReduction::speed_m_s, 1.0},
    {"C_D", &LinearReduction::c_drag, 1.0},
    {"C_N_alpha", &LinearReduction::c_n_alpha, 1.0},
    {"C_m_alpha", &LinearReduction::c_m_alpha, 1.0},
    {"C_m_q_plus_alpha_dot", &LinearReduction::c_mq_alpha_dot, 1.0},
    {"C_n_p_alpha", &LinearReduction::c_n_p_alpha, 1.0},
    {"C_lp", &LinearReduction::c_lp, 1.0},
    {"p_rad_s", &LinearReduction::spin_rad_s, 1.0},
    {"p_mid_rad_s", &LinearReduction::mid_spin_rad_s, 1.0},
    {"S_g", &LinearReduction::gyroscopic_stability, 1.0},
    {"S_d", &LinearReduction::dynamic_stability, 1.0},
    {"dynamic_margin", &LinearReduction::dynamic_margin, 1.0},
};

// The value written: none where it was held (taken from the database, not measured).
double Written(const Estimate& e, double scale) {
  return e.held ? std::numeric_limits<double>::quiet_NaN() : e.value * scale;
}

Json EstimateJson(const Estimate& e, double scale) {
  Json j = Json::Object();
  j.Set("value", Json::Number(Written(e, scale)));
  if (e.held) j.Set("held_value", Json::Number(e.value * scale));
  j.Set("sigma", Json::Number(e.sigma * scale));
  j.Set("probable_error", Json::Number(kProbableErrorPerSigma * e.sigma * scale));
  j.Set("poorly_determined",
        Json::Bool(std::isfinite(e.sigma) && e.sigma > 0.5 * std::abs(e.value)));
  if (!e.note.empty()) j.Set("note", Json::String(e.note));
  return j;
}

Json ArmJson(const estimation::Arm& arm, estimation::Complex k, int lambda, int omega,
             const estimation::TricyclicResult& t) {
  Json j = Json::Object();
  j.Set("magnitude_deg", Json::Number(std::abs(k) * data::kDegPerRad));
  j.Set("phase_deg", Json::Number(std::arg(k) * data::kDegPerRad));
  j.Set("damping_per_m", Json::Number(arm.damping_per_m));
  j.Set("sigma_damping_per_m",
        Json::Number(t.Sigma(static_cast<estimation::TricyclicParameter>(lambda))));
  j.Set("turning_rate_rad_per_m", Json::Number(arm.turning_rate_rad_per_m));
  j.Set("sigma_turning_rate_rad_per_m",
        Json::Number(t.Sigma(static_cast<estimation::TricyclicParameter>(omega))));
  return j;
}

}  // namespace

std::string LintheoryCsv(const std::vector<LinearReduction>& shots) {
  std::string out =
      "# aerofit lintheory: linear-theory reduction per shot (docs/linear-theory.md); "
      "empty cells: not determined or held (see lintheory.json notes); pe_: probable error "
      "0.6745 sigma, pe_pct_: in % of the value; mach at the first station, mid_mach at "
      "mid-arc (where the arc's coefficients belong)\n";
  std::string names;
  for (const auto& c : kEstimates)
    if (const std::string t = TableViiName(c.name); !t.empty())
      Append(&names, {names.empty() ? "" : ", ", c.name, " = ", t});
  Append(&out, {"# DREV-TM-9703 Table VII names: ", names,
                "; rate terms in the reference's rate_nondim (lintheory.json gives the other "
                "form)\n"});
  out += "shot,mach,mid_mach,arc_m,dbsq_deg2,spin_source,spin_check";
  for (const auto& c : kEstimates)
    Append(&out, {",", c.name, ",sigma_", c.name, ",pe_", c.name, ",pe_pct_", c.name});
  out +=
      ",lambda_fast_per_m,omega_fast_rad_per_m,lambda_slow_per_m,omega_slow_rad_per_m,"
      "k_fast_deg,k_slow_deg,repose_deg,angle_rms_deg,epicyclic\n";
  for (const auto& r : shots) {
    Append(&out, {r.shot, ",", data::CsvCell(r.mach), ",", data::CsvCell(r.mid_mach), ",",
                  data::CsvCell(r.arc_m), ",",
                  data::CsvCell(r.mean_squared_yaw_rad2 * data::kDegPerRad * data::kDegPerRad), ",",
                  estimation::SpinSourceName(r.spin_source), ",",
                  estimation::SpinCheckName(r.spin_check)});
    for (const auto& c : kEstimates) {
      const Estimate& e = r.*c.member;
      const double value = Written(e, c.scale);
      const double sigma = e.held ? std::numeric_limits<double>::quiet_NaN() : e.sigma * c.scale;
      const double pe = kProbableErrorPerSigma * sigma;
      Append(&out, {",", data::CsvCell(value), ",", data::CsvCell(sigma), ",", data::CsvCell(pe),
                    ",", data::CsvCell(100.0 * pe / std::abs(value))});
    }
    const auto& t = r.tricyclic;
    const bool arms = t.ok;
    auto arm_cell = [&](double v) { return arms ? data::CsvCell(v) : std::string(); };
    Append(&out,
           {",", arm_cell(t.fast.damping_per_m), ",", arm_cell(t.fast.turning_rate_rad_per_m), ",",
            arm_cell(t.slow.damping_per_m), ",", arm_cell(t.slow.turning_rate_rad_per_m), ",",
            arm_cell(std::abs(t.k_fast) * data::kDegPerRad), ",",
            arm_cell(std::abs(t.k_slow) * data::kDegPerRad), ",",
            data::CsvCell(r.repose_yaw_rad.value * data::kDegPerRad), ",",
            arm_cell(t.rms_rad * data::kDegPerRad), ",", r.epicyclic ? "true" : "false", "\n"});
  }
  return out;
}

std::string LintheoryJson(const data::FitCase& c, const std::vector<LinearReduction>& shots,
                          const std::string& time_utc) {
  Json top = Json::Object();
  top.Set("kind", Json::String("lintheory"));
  top.Set("case", Json::String(c.path));
  top.Set("time_utc", Json::String(time_utc));
  top.Set("reference", ReferenceJson(c.model.aero, c.aero_metadata.centre_of_mass_m));
  Json names = Json::Object();
  for (const auto& col : kEstimates)
    if (const std::string t = TableViiName(col.name); !t.empty())
      names.Set(col.name, Json::String(t));
  top.Set("table_vii_names", std::move(names));
  top.Set("conventions",
          Json::String("arms in the fixed (non-rolling) frame, D = -psi + i theta = "
                       "K_F exp((lambda_F + i omega_F) s) + K_S exp(...) + c0 + c1 s, s the "
                       "distance from the first station; coefficients per rad, dynamic ones per "
                       "unit rate l/(kV) with the reference's rate_nondim; docs/linear-theory.md"));
  Json list = Json::Array();
  for (const auto& r : shots) {
    Json j = Json::Object();
    j.Set("id", Json::String(r.shot));
    j.Set("reduced", Json::Bool(r.ok));
    j.Set("epicyclic", Json::Bool(r.epicyclic));
    j.Set("t0_s", Json::Number(r.t0_s));
    j.Set("mach", Json::Number(r.mach));
    j.Set("mid_mach", Json::Number(r.mid_mach));
    j.Set("mid_speed_m_s", Json::Number(r.mid_speed_m_s));
    j.Set("spin_source", Json::String(estimation::SpinSourceName(r.spin_source)));
    j.Set("spin_check", Json::String(estimation::SpinCheckName(r.spin_check)));
    j.Set("density_kg_m3", Json::Number(r.density_kg_m3));
    j.Set("arc_m", Json::Number(r.arc_m));
    j.Set("mean_squared_yaw_deg2",
          Json::Number(r.mean_squared_yaw_rad2 * data::kDegPerRad * data::kDegPerRad));
    for (const auto& col : kEstimates) j.Set(col.name, EstimateJson(r.*col.member, col.scale));
    // The rate terms in the other rate form too (McCoy prints D/V, DREV D/(2V)).
    Json other = Json::Object();
    for (const auto& col : kEstimates) {
      const Estimate& e = r.*col.member;
      if (e.held || !std::isfinite(e.value)) continue;
      if (Json o = OtherRateFormJson(c.model.aero, col.name, e.value, e.sigma); !o.IsNull())
        other.Set(col.name, std::move(o));
    }
    j.Set("in_other_rate_form", std::move(other));
    j.Set("spin_decay_per_m", EstimateJson(r.spin_decay_per_m, 1.0));
    j.Set("repose_yaw_deg", EstimateJson(r.repose_yaw_rad, data::kDegPerRad));
    if (r.tricyclic.ok) {
      const auto& t = r.tricyclic;
      j.Set("fast_arm",
            ArmJson(t.fast, t.k_fast, estimation::kLambdaFast, estimation::kOmegaFast, t));
      j.Set("slow_arm",
            ArmJson(t.slow, t.k_slow, estimation::kLambdaSlow, estimation::kOmegaSlow, t));
      j.Set("angle_rms_deg", Json::Number(t.rms_rad * data::kDegPerRad));
      j.Set("angle_dof", Json::Integer(t.dof));
    }
    j.Set("position_rms_m", Json::Number(r.position_rms_m));
    j.Set("notes", Json::Strings(r.notes));
    list.Push(std::move(j));
  }
  top.Set("shots", std::move(list));
  return top.Text() + "\n";
}

std::string LintheoryText(const std::vector<LinearReduction>& shots) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "  %-12s %6s %7s %16s %16s %16s %18s %16s %10s %10s %6s %s\n",
                "shot", "Mach", "dbsq", "C_D", "C_N_alpha", "C_m_alpha", "C_mq+C_m_alpha_dot",
                "C_n_p_alpha", "S_g", "S_d", "spin", "spin check");
  out += line;
  auto pm = [](const Estimate& e) {
    char b[64];
    if (!e.Measured())
      std::snprintf(b, sizeof b, "%s", "-");
    else if (std::isfinite(e.sigma))
      std::snprintf(b, sizeof b, "%.4g±%.2g", e.value, e.sigma);
    else
      std::snprintf(b, sizeof b, "%.4g", e.value);
    return std::string(b);
  };
  for (const auto& r : shots) {
    std::snprintf(
        line, sizeof line, "  %-12s %6.3f %7.2f %16s %16s %16s %18s %16s %10s %10s %6s %s\n",
        r.shot.c_str(), r.mach, r.mean_squared_yaw_rad2 * data::kDegPerRad * data::kDegPerRad,
        pm(r.c_drag).c_str(), pm(r.c_n_alpha).c_str(), pm(r.c_m_alpha).c_str(),
        pm(r.c_mq_alpha_dot).c_str(), pm(r.c_n_p_alpha).c_str(), pm(r.gyroscopic_stability).c_str(),
        pm(r.dynamic_stability).c_str(), estimation::SpinSourceName(r.spin_source),
        estimation::SpinCheckName(r.spin_check));
    out += line;
    for (const auto& n : r.notes) out += "    " + r.shot + ": " + n + "\n";
  }
  return out;
}

}  // namespace aerofit::jobs

#include "jobs/group_table.hpp"

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string_view>

#include "data/numbers.hpp"
#include "data/settings_names.hpp"
#include "jobs/json.hpp"
#include "jobs/published_names.hpp"
#include "jobs/reference_json.hpp"

namespace aerofit::jobs {
namespace {

constexpr double kDeg = 180.0 / M_PI;
// A probable error is 0.6745 sigma, as DREV-TM-9703 and McCoy print them.
constexpr double kProbableErrorPerSigma = 0.6745;
const char* const kChannelColumns[] = {"rms_x_m",     "rms_y_m",       "rms_z_m",
                                       "rms_phi_deg", "rms_theta_deg", "rms_psi_deg"};

// Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on a + chain.
void Append(std::string* out, std::initializer_list<std::string_view> parts) {
  for (std::string_view p : parts) out->append(p);
}

// The group's residual RMS per channel over all its shots (m, or deg for angles).
std::array<double, estimation::kRangeChannels> ChannelRms(const estimation::FitResult& r) {
  std::array<double, estimation::kRangeChannels> out{};
  for (int c = 0; c < estimation::kRangeChannels; ++c) {
    double sum = 0;
    int n = 0;
    for (const auto& s : r.shots) {
      const estimation::ResidualStatistics& ch = s.channels[c];
      sum += ch.count * ch.rms * ch.rms;
      n += ch.count;
    }
    out[c] = n ? std::sqrt(sum / n) * (c >= estimation::kRangePhi ? kDeg : 1.0) : NAN;
  }
  return out;
}

// Residual probable errors as Table IX gives them: down-range position, pitch and
// yaw angles together, the cross-range positions together, roll (0.6745 x the RMS of
// the channels pooled).
std::array<double, 4> ChannelProbableErrors(const estimation::FitResult& r) {
  auto pooled = [&](std::initializer_list<int> channels, double unit) {
    double sum = 0;
    int n = 0;
    for (const auto& s : r.shots)
      for (int c : channels) {
        sum += s.channels[c].count * s.channels[c].rms * s.channels[c].rms;
        n += s.channels[c].count;
      }
    return n ? kProbableErrorPerSigma * std::sqrt(sum / n) * unit : NAN;
  };
  using estimation::kRangePhi;
  return {pooled({0}, 1.0), pooled({kRangePhi + 1, kRangePhi + 2}, kDeg), pooled({1, 2}, 1.0),
          pooled({kRangePhi}, kDeg)};
}

// A free term and its Mach slope (C_A_T[0] and C_A_T[M0]): Table IX gives both, and
// their correlation says how far the group's Mach spread separates them.
struct MachSlopePair {
  std::string term, slope;
};
std::vector<MachSlopePair> MachSlopePairs(const estimation::FitResult& r) {
  std::vector<MachSlopePair> out;
  for (const auto& p : r.aero) {
    const std::size_t open = p.name.find("[M");
    if (open == std::string::npos) continue;
    const std::string term = p.name.substr(0, open) + "[" + p.name.substr(open + 2);
    for (const auto& q : r.aero)
      if (q.name == term) out.push_back({term, p.name});
  }
  return out;
}
double Correlation(const estimation::FitResult& r, const std::string& a, const std::string& b) {
  int i = -1, j = -1;
  for (std::size_t k = 0; k < r.aero.size(); ++k) {
    if (r.aero[k].name == a) i = static_cast<int>(k);
    if (r.aero[k].name == b) j = static_cast<int>(k);
  }
  const Eigen::MatrixXd& c = r.aero_correlation;
  if (i < 0 || j < 0 || c.rows() <= std::max(i, j) || c.cols() <= std::max(i, j)) return NAN;
  return c(i, j);
}

// What the numbers mean, in one line: the signs, the rate forms, the reference.
std::string ConventionsText(const data::FitCase& c) {
  const dynamics::AeroDatabase<double>& db = c.model.aero;
  const auto& cm = c.aero_metadata.centre_of_mass_m;
  const std::string rate = data::NameOf(data::RateNondimNames(), db.rate_nondim);
  const OtherRateForm other = OtherRateFormOf(db, "C_lp");
  std::string out;
  Append(
      &out,
      {"coefficients per rad; rate terms per unit rate l/(kV) with rate_nondim ", rate, " (in ",
       other.rate_nondim, " they are ", data::FormatG(other.factor, 3),
       " times these); damping rates ", data::NameOf(data::DampingRatesNames(), db.damping_rates),
       "; Magnus in McCoy's sign (docs/model.md, \"Magnus\"); reference length ",
       data::FormatG(db.reference_length_m, 6), " m, area ", data::FormatG(db.reference_area_m2, 6),
       " m^2; moments about the centre of mass (", data::FormatG(cm[0], 6), ", ",
       data::FormatG(cm[1], 6), ", ", data::FormatG(cm[2], 6), ") m"});
  return out;
}

std::string Joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

}  // namespace

std::string GroupTableCsv(const data::FitCase& c, const std::vector<GroupRow>& groups) {
  std::string out =
      "# aerofit fit: one multiple fit per Mach group (docs/fit-case.md, \"Groups\"); empty "
      "cells: not computed or undetermined; pe_: probable error 0.6745 sigma, pe_pct_: in % "
      "of the value\n";
  Append(&out, {"# conventions: ", ConventionsText(c), "\n"});
  const auto& free = groups.front().fit->free;
  std::string names;
  for (const auto& p : free)
    for (std::size_t k = 0; k < p.terms.size(); ++k)
      if (const std::string t = TableIxName(p.Name(k)); !t.empty())
        Append(&names, {names.empty() ? "" : ", ", p.Name(k), " = ", t});
  Append(&out, {"# DREV-TM-9703 Table IX names: ", names,
                "; abarm: mean maximum yaw; pe_angle_deg, pe_yz_m: pitch and yaw, y and z "
                "together\n"});
  out += "group,shots,mach,dbsq_deg2,abarm_deg,converged,reduced_chi_square,poorly_determined";
  for (const auto& p : free)
    for (std::size_t k = 0; k < p.terms.size(); ++k)
      Append(&out,
             {",", p.Name(k), ",sigma_", p.Name(k), ",pe_", p.Name(k), ",pe_pct_", p.Name(k)});
  const std::vector<MachSlopePair> pairs = MachSlopePairs(*groups.front().fit);
  for (const MachSlopePair& m : pairs) Append(&out, {",corr_", m.term, "_", m.slope});
  for (const char* col : kChannelColumns) out += std::string(",") + col;
  out += ",pe_x_m,pe_angle_deg,pe_yz_m,pe_roll_deg\n";
  for (const auto& g : groups) {
    std::string poor;
    for (const auto& p : g.fit->aero)
      if (p.determined && p.poorly_determined) Append(&poor, {poor.empty() ? "" : " ", p.name});
    Append(&out,
           {g.name, ",", Joined(g.shots), ",", data::CsvCell(g.mach), ",",
            data::CsvCell(g.mean_squared_yaw_rad2 * kDeg * kDeg), ",",
            data::CsvCell(g.mean_max_yaw_rad * kDeg), ",", g.fit->converged ? "true" : "false", ",",
            data::CsvCell(g.fit->converged ? g.fit->reduced_chi_square : NAN), ",", poor});
    for (const auto& p : g.fit->aero) {
      const double sigma = p.determined ? p.sigma : NAN;
      const double pe = kProbableErrorPerSigma * sigma;
      Append(&out, {",", data::CsvCell(p.value), ",", data::CsvCell(sigma), ",", data::CsvCell(pe),
                    ",", data::CsvCell(100.0 * pe / std::abs(p.value))});
    }
    for (const MachSlopePair& m : pairs)
      Append(&out, {",", data::CsvCell(Correlation(*g.fit, m.term, m.slope))});
    for (double v : ChannelRms(*g.fit)) Append(&out, {",", data::CsvCell(v)});
    for (double v : ChannelProbableErrors(*g.fit)) Append(&out, {",", data::CsvCell(v)});
    out += "\n";
  }
  return out;
}

std::string GroupTableJson(const data::FitCase& c, const std::vector<GroupRow>& groups,
                           const std::string& time_utc) {
  Json top = Json::Object();
  top.Set("kind", Json::String("group_fit"));
  top.Set("case", Json::String(c.path));
  top.Set("time_utc", Json::String(time_utc));
  top.Set("reference", ReferenceJson(c.model.aero, c.aero_metadata.centre_of_mass_m));
  top.Set("conventions", Json::String(ConventionsText(c)));
  Json list = Json::Array();
  for (const auto& g : groups) {
    Json j = Json::Object();
    j.Set("group", Json::String(g.name));
    j.Set("shots", Json::Strings(g.shots));
    j.Set("mach", Json::Number(g.mach));
    j.Set("mean_squared_yaw_deg2", Json::Number(g.mean_squared_yaw_rad2 * kDeg * kDeg));
    j.Set("mean_maximum_yaw_deg", Json::Number(g.mean_max_yaw_rad * kDeg));
    j.Set("converged", Json::Bool(g.fit->converged));
    j.Set("termination", Json::String(g.fit->termination));
    j.Set("reduced_chi_square",
          g.fit->converged ? Json::Number(g.fit->reduced_chi_square) : Json::Null());
    j.Set("sigmas_scaled", Json::Bool(g.fit->sigmas_scaled));
    Json params = Json::Array();
    for (const auto& p : g.fit->aero) {
      Json q = Json::Object();
      q.Set("name", Json::String(p.name));
      if (const std::string t = TableIxName(p.name); !t.empty())
        q.Set("table_ix_name", Json::String(t));
      q.Set("value", Json::Number(p.value));
      q.Set("sigma", p.determined ? Json::Number(p.sigma) : Json::Null());
      q.Set("probable_error",
            p.determined ? Json::Number(kProbableErrorPerSigma * p.sigma) : Json::Null());
      q.Set("determined", Json::Bool(p.determined));
      q.Set("poorly_determined", Json::Bool(p.poorly_determined));
      for (const MachSlopePair& m : MachSlopePairs(*g.fit))
        if (m.term == p.name || m.slope == p.name)
          q.Set("mach_slope_correlation", Json::Number(Correlation(*g.fit, m.term, m.slope)));
      if (Json other = OtherRateFormJson(c.model.aero, CoefficientOf(p.name), p.value,
                                         p.determined ? p.sigma : NAN);
          !other.IsNull())
        q.Set("in_other_rate_form", std::move(other));
      params.Push(std::move(q));
    }
    j.Set("parameters", std::move(params));
    Json rms = Json::Object();
    const auto r = ChannelRms(*g.fit);
    for (int k = 0; k < estimation::kRangeChannels; ++k)
      rms.Set(kChannelColumns[k], Json::Number(r[k]));
    j.Set("residual_rms", std::move(rms));
    Json pe = Json::Object();
    const auto e = ChannelProbableErrors(*g.fit);
    const char* const kPe[] = {"pe_x_m", "pe_angle_deg", "pe_yz_m", "pe_roll_deg"};
    for (int k = 0; k < 4; ++k) pe.Set(kPe[k], Json::Number(e[static_cast<std::size_t>(k)]));
    j.Set("residual_probable_errors", std::move(pe));
    j.Set("folder", Json::String("group_" + g.name));
    list.Push(std::move(j));
  }
  top.Set("groups", std::move(list));
  return top.Text() + "\n";
}

std::string GroupTableText(const std::vector<GroupRow>& groups) {
  std::string out;
  char line[256];
  for (const auto& g : groups) {
    std::snprintf(line, sizeof line, "  group %-8s M %.3f  %zu shots  %s  chi2/dof %.3f\n",
                  g.name.c_str(), g.mach, g.shots.size(),
                  g.fit->converged ? "converged" : "NOT converged",
                  g.fit->converged ? g.fit->reduced_chi_square : NAN);
    out += line;
    for (const auto& p : g.fit->aero) {
      if (p.determined)
        std::snprintf(line, sizeof line, "    %-26s %14.6g ± %-10.3g%s\n", p.name.c_str(), p.value,
                      p.sigma, p.poorly_determined ? "  poorly determined" : "");
      else
        std::snprintf(line, sizeof line, "    %-26s %14.6g   undetermined\n", p.name.c_str(),
                      p.value);
      out += line;
    }
  }
  return out;
}

}  // namespace aerofit::jobs

#include "jobs/group_table.hpp"

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string_view>

#include "data/numbers.hpp"
#include "jobs/json.hpp"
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

std::string Joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

}  // namespace

std::string GroupTableCsv(const std::vector<GroupRow>& groups) {
  std::string out =
      "# aerofit fit: one multiple fit per Mach group (docs/fit-case.md, \"Groups\"); empty "
      "cells: not computed or undetermined; pe_: probable error 0.6745 sigma, pe_pct_: in % "
      "of the value\n";
  out += "group,shots,mach,dbsq_deg2,converged,reduced_chi_square";
  for (const auto& p : groups.front().fit->free)
    for (std::size_t k = 0; k < p.terms.size(); ++k)
      Append(&out,
             {",", p.Name(k), ",sigma_", p.Name(k), ",pe_", p.Name(k), ",pe_pct_", p.Name(k)});
  for (const char* c : kChannelColumns) out += std::string(",") + c;
  out += "\n";
  for (const auto& g : groups) {
    Append(&out, {g.name, ",", Joined(g.shots), ",", data::CsvCell(g.mach), ",",
                  data::CsvCell(g.mean_squared_yaw_rad2 * kDeg * kDeg), ",",
                  g.fit->converged ? "true" : "false", ",",
                  data::CsvCell(g.fit->converged ? g.fit->reduced_chi_square : NAN)});
    for (const auto& p : g.fit->aero) {
      const double sigma = p.determined ? p.sigma : NAN;
      const double pe = kProbableErrorPerSigma * sigma;
      Append(&out, {",", data::CsvCell(p.value), ",", data::CsvCell(sigma), ",", data::CsvCell(pe),
                    ",", data::CsvCell(100.0 * pe / std::abs(p.value))});
    }
    for (double v : ChannelRms(*g.fit)) Append(&out, {",", data::CsvCell(v)});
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
  Json list = Json::Array();
  for (const auto& g : groups) {
    Json j = Json::Object();
    j.Set("group", Json::String(g.name));
    j.Set("shots", Json::Strings(g.shots));
    j.Set("mach", Json::Number(g.mach));
    j.Set("mean_squared_yaw_deg2", Json::Number(g.mean_squared_yaw_rad2 * kDeg * kDeg));
    j.Set("converged", Json::Bool(g.fit->converged));
    j.Set("termination", Json::String(g.fit->termination));
    j.Set("reduced_chi_square",
          g.fit->converged ? Json::Number(g.fit->reduced_chi_square) : Json::Null());
    j.Set("sigmas_scaled", Json::Bool(g.fit->sigmas_scaled));
    Json params = Json::Array();
    for (const auto& p : g.fit->aero) {
      Json q = Json::Object();
      q.Set("name", Json::String(p.name));
      q.Set("value", Json::Number(p.value));
      q.Set("sigma", p.determined ? Json::Number(p.sigma) : Json::Null());
      q.Set("probable_error",
            p.determined ? Json::Number(kProbableErrorPerSigma * p.sigma) : Json::Null());
      q.Set("determined", Json::Bool(p.determined));
      q.Set("poorly_determined", Json::Bool(p.poorly_determined));
      params.Push(std::move(q));
    }
    j.Set("parameters", std::move(params));
    Json rms = Json::Object();
    const auto r = ChannelRms(*g.fit);
    for (int k = 0; k < estimation::kRangeChannels; ++k)
      rms.Set(kChannelColumns[k], Json::Number(r[k]));
    j.Set("residual_rms", std::move(rms));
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

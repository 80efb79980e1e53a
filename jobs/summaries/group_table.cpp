#include "aerofit/jobs/summaries/group_table.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string_view>

#include "aerofit/data/numbers.hpp"
#include "aerofit/jobs/summaries/json.hpp"
#include "aerofit/jobs/summaries/reference_json.hpp"
#include "data/settings_names.hpp"
#include "jobs/summaries/published_names.hpp"
#include "jobs/summaries/table_text.hpp"

namespace aerofit::jobs {
namespace {

const char* const kChannelColumns[] = {"rms_x_m",     "rms_y_m",       "rms_z_m",
                                       "rms_phi_deg", "rms_theta_deg", "rms_psi_deg"};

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
    out[c] = n ? std::sqrt(sum / n) * (c >= estimation::kRangePhi ? data::kDegPerRad : 1.0) : NAN;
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
  return {pooled({0}, 1.0), pooled({kRangePhi + 1, kRangePhi + 2}, data::kDegPerRad),
          pooled({1, 2}, 1.0), pooled({kRangePhi}, data::kDegPerRad)};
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

DragAcrossShots FitDragAcrossShots(const estimation::FitResult& r) {
  DragAcrossShots d;
  d.chi_square = NAN;
  struct Point {
    double yaw2, mach, cd, sigma;
  };
  std::vector<Point> points;
  for (const auto& lin : r.linear_theory) {
    const estimation::Estimate& cd = lin.c_drag;
    if (!lin.ok || !cd.Measured() || !(cd.sigma > 0) || !std::isfinite(lin.mean_squared_yaw_rad2))
      continue;
    points.push_back({lin.mean_squared_yaw_rad2, lin.mid_mach, cd.value, cd.sigma});
  }
  d.shots = static_cast<int>(points.size());
  if (d.shots < 3) {
    // Two shots differ in Mach as well as in yaw: their line would read the Mach's
    // drag as the yaw's (Table IX's CXM is -0.24 per Mach at M 1.1).
    d.note = d.shots == 2   ? "not determined: two shots cannot tell the yaw's drag from the "
                              "Mach's (three or more are needed)"
             : d.shots == 1 ? "not determined: fewer than two shots with a measured C_D"
                            : "not determined: no shot with a measured C_D";
    d.c_d0.note = d.c_d_delta2.note = d.note;
    return d;
  }
  // The shots of a group differ in Mach as well as in yaw, and the drag falls with
  // Mach (Table IX's CXM): with three shots or more the line has a Mach term about
  // the shots' mean Mach, else a yaw that went with a Mach would be read as CDSQ.
  double mean_mach = 0;
  for (const Point& p : points) mean_mach += p.mach / d.shots;
  const bool with_mach = std::isfinite(mean_mach);
  const int n = with_mach ? 3 : 2;
  Eigen::MatrixXd a(d.shots, n);
  Eigen::VectorXd y(d.shots);
  for (int i = 0; i < d.shots; ++i) {
    const Point& p = points[static_cast<std::size_t>(i)];
    a(i, 0) = 1.0 / p.sigma;
    a(i, 1) = p.yaw2 / p.sigma;
    if (with_mach) a(i, 2) = (p.mach - mean_mach) / p.sigma;
    y[i] = p.cd / p.sigma;
  }
  const Eigen::MatrixXd normal = a.transpose() * a;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(normal);
  const double cond = svd.singularValues()(0) / svd.singularValues()(n - 1);
  if (!(cond < 1e12)) {
    d.note = "not determined: the shots' yaws are too alike";
    d.c_d0.note = d.c_d_delta2.note = d.note;
    return d;
  }
  const Eigen::VectorXd x = normal.ldlt().solve(a.transpose() * y);
  Eigen::MatrixXd cov = normal.inverse();
  d.chi_square = (a * x - y).squaredNorm();
  const int dof = d.shots - n;
  // Scatter beyond the shots' sigmas (the reduced chi-square above 1) widens the
  // sigmas by its root (Birge's ratio): the line's own misfit is part of its error.
  if (dof > 0 && d.chi_square / dof > 1) cov *= d.chi_square / dof;
  d.c_d0.value = x[0];
  d.c_d_delta2.value = x[1];
  d.c_d0.sigma = std::sqrt(cov(0, 0));
  d.c_d_delta2.sigma = std::sqrt(cov(1, 1));
  d.correlation = cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1));
  if (with_mach) {
    d.c_d_mach.value = x[2];
    d.c_d_mach.sigma = std::sqrt(cov(2, 2));
    d.mach_reference = mean_mach;
  }
  return d;
}

GroupStability StabilityOfGroup(const estimation::FitResult& r,
                                const dynamics::VehicleModel<double>& vehicle, double mach) {
  GroupStability g;
  double spin2 = 0, rho = 0;
  int n = 0;
  for (const auto& lin : r.linear_theory) {
    if (!lin.ok || !lin.mid_spin_rad_s.Determined() || !(lin.mid_speed_m_s > 0)) continue;
    const double spin = lin.mid_spin_rad_s.value / lin.mid_speed_m_s;
    spin2 += spin * spin;
    rho += lin.density_kg_m3;
    ++n;
  }
  if (n == 0 || !std::isfinite(mach)) {
    g.note = "not determined: no shot's spin is known (linear theory)";
    g.s_g.note = g.s_d.note = g.margin.note = g.note;
    return g;
  }
  spin2 /= n;
  rho /= n;
  g.spin_per_m = std::sqrt(spin2);
  const dynamics::AeroDatabase<double>& db = r.database;
  // The five coefficients at zero yaw and the group's Mach: slopes by central
  // differences of the curves (the fitted database, whatever their form).
  const double h = 1e-5;
  auto at = [&](const dynamics::Curve<double>& c, double alpha_t) {
    return c.Evaluate(dynamics::CurvePoint<double>{alpha_t, 0.0, alpha_t, mach});
  };
  enum { kCma, kCna, kCd, kCmq, kCnpa, kTerms };
  const std::array<double, kTerms> c = {(at(db.c_m0_t, h) - at(db.c_m0_t, -h)) / (2 * h),
                                        (at(db.c_n_t, h) - at(db.c_n_t, -h)) / (2 * h),
                                        at(db.c_a_t, 0.0), at(db.c_m_q_plus_alpha_dot, 0.0),
                                        at(db.c_n_p_alpha, 0.0)};
  const char* const kNames[kTerms] = {"C_m0_T[1]", "C_N_T[1]", "C_A_T[0]",
                                      "C_m_q_plus_alpha_dot[0]", "C_n_p_alpha[0]"};
  const auto& m = vehicle.body.properties;
  const double d = db.reference_length_m, area = db.reference_area_m2;
  const double kx2_inv = m.mass_kg * d * d / m.ixx_kg_m2, ky2_inv = m.mass_kg * d * d / m.iyy_kg_m2;
  const double k_rate = db.RateDivisor();  // McCoy's rates are per p D/V
  auto factors = [&](const std::array<double, kTerms>& v) {
    const double s_g =
        m.ixx_kg_m2 * m.ixx_kg_m2 * spin2 / (2 * rho * area * d * m.iyy_kg_m2 * v[kCma]);
    const double c_l_a = v[kCna] - v[kCd];
    const double s_d =
        2 * (c_l_a + kx2_inv * v[kCnpa] / k_rate) / (c_l_a - v[kCd] - ky2_inv * v[kCmq] / k_rate);
    return std::array<double, 3>{s_g, s_d, s_d * (2 - s_d) - 1 / s_g};
  };
  const std::array<double, 3> y = factors(c);
  // The terms among the fit's free ones: their sigmas and correlations.
  std::array<int, kTerms> index;
  for (int t = 0; t < kTerms; ++t) {
    index[t] = -1;
    for (std::size_t k = 0; k < r.aero.size(); ++k)
      if (r.aero[k].name == kNames[t] && r.aero[k].determined) index[t] = static_cast<int>(k);
  }
  std::array<std::array<double, kTerms>, 3> jac{};
  for (int t = 0; t < kTerms; ++t) {
    if (index[t] < 0) continue;
    const double step = 1e-6 * std::max(std::abs(c[t]), 1e-3);
    std::array<double, kTerms> up = c, dn = c;
    up[t] += step;
    dn[t] -= step;
    const auto yp = factors(up), yn = factors(dn);
    for (int o = 0; o < 3; ++o) jac[o][t] = (yp[o] - yn[o]) / (2 * step);
  }
  const Eigen::MatrixXd& corr = r.aero_correlation;
  std::array<double, 3> var{};
  for (int o = 0; o < 3; ++o)
    for (int a = 0; a < kTerms; ++a)
      for (int b = 0; b < kTerms; ++b) {
        if (index[a] < 0 || index[b] < 0) continue;
        const int ia = index[a], ib = index[b];
        const double rho_ab = a == b ? 1.0 : corr.rows() > std::max(ia, ib) ? corr(ia, ib) : 0.0;
        var[o] += jac[o][a] * jac[o][b] * rho_ab * r.aero[static_cast<std::size_t>(ia)].sigma *
                  r.aero[static_cast<std::size_t>(ib)].sigma;
      }
  g.s_g = {y[0], std::sqrt(var[0]), ""};
  g.s_d = {y[1], std::sqrt(var[1]), ""};
  g.margin = {y[2], std::sqrt(var[2]), ""};
  if (y[0] < 0)
    g.note =
        "statically stable (C_M_alpha < 0): S_g is negative, and McCoy's condition "
        "1/S_g < S_d (2 - S_d) holds for any S_d in (0, 2)";
  return g;
}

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
                "; Table VII: C_D0 = CD0, C_D_delta2 = CDSQ (per rad^2, fitted across the group's "
                "shots from their linear-theory drag and mean squared yaw); abarm: mean maximum "
                "yaw; pe_angle_deg, pe_yz_m: pitch and yaw, y and z together\n"});
  out += "group,shots,mach,dbsq_deg2,abarm_deg,converged,reduced_chi_square,poorly_determined";
  for (const auto& p : free)
    for (std::size_t k = 0; k < p.terms.size(); ++k)
      Append(&out,
             {",", p.Name(k), ",sigma_", p.Name(k), ",pe_", p.Name(k), ",pe_pct_", p.Name(k)});
  const std::vector<MachSlopePair> pairs = MachSlopePairs(*groups.front().fit);
  for (const MachSlopePair& m : pairs) Append(&out, {",corr_", m.term, "_", m.slope});
  out +=
      ",C_D0,sigma_C_D0,C_D_delta2,sigma_C_D_delta2,S_g,sigma_S_g,S_d,sigma_S_d,dynamic_margin,"
      "sigma_dynamic_margin";
  for (const char* col : kChannelColumns) out += std::string(",") + col;
  out += ",pe_x_m,pe_angle_deg,pe_yz_m,pe_roll_deg\n";
  for (const auto& g : groups) {
    std::string poor;
    for (const auto& p : g.fit->aero)
      if (p.determined && p.poorly_determined) Append(&poor, {poor.empty() ? "" : " ", p.name});
    Append(&out, {g.name, ",", Joined(g.shots), ",", data::CsvCell(g.mach), ",",
                  data::CsvCell(g.mean_squared_yaw_rad2 * data::kDegPerRad * data::kDegPerRad), ",",
                  data::CsvCell(g.mean_max_yaw_rad * data::kDegPerRad), ",",
                  g.fit->converged ? "true" : "false", ",",
                  data::CsvCell(g.fit->converged ? g.fit->reduced_chi_square : NAN), ",", poor});
    for (const auto& p : g.fit->aero) {
      const double sigma = p.determined ? p.sigma : NAN;
      const double pe = kProbableErrorPerSigma * sigma;
      Append(&out, {",", data::CsvCell(p.value), ",", data::CsvCell(sigma), ",", data::CsvCell(pe),
                    ",", data::CsvCell(100.0 * pe / std::abs(p.value))});
    }
    for (const MachSlopePair& m : pairs)
      Append(&out, {",", data::CsvCell(Correlation(*g.fit, m.term, m.slope))});
    Append(&out,
           {",", data::CsvCell(g.drag.c_d0.value), ",", data::CsvCell(g.drag.c_d0.sigma), ",",
            data::CsvCell(g.drag.c_d_delta2.value), ",", data::CsvCell(g.drag.c_d_delta2.sigma)});
    for (const estimation::Estimate* e : {&g.stability.s_g, &g.stability.s_d, &g.stability.margin})
      Append(&out, {",", data::CsvCell(e->value), ",", data::CsvCell(e->sigma)});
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
    j.Set("mean_squared_yaw_deg2",
          Json::Number(g.mean_squared_yaw_rad2 * data::kDegPerRad * data::kDegPerRad));
    j.Set("mean_maximum_yaw_deg", Json::Number(g.mean_max_yaw_rad * data::kDegPerRad));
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
    Json drag = Json::Object();
    auto estimate = [](const estimation::Estimate& e) {
      Json o = Json::Object();
      o.Set("value", Json::Number(e.value));
      o.Set("sigma", Json::Number(e.sigma));
      return o;
    };
    drag.Set("c_d0", estimate(g.drag.c_d0));
    drag.Set("c_d_delta2_per_rad2", estimate(g.drag.c_d_delta2));
    drag.Set("c_d_mach", estimate(g.drag.c_d_mach));
    drag.Set("mach_reference", Json::Number(g.drag.mach_reference));
    drag.Set("correlation", Json::Number(g.drag.correlation));
    drag.Set("shots", Json::Integer(g.drag.shots));
    drag.Set("chi_square", Json::Number(g.drag.chi_square));
    drag.Set("table_vii_names", Json::String("CD0, CDSQ"));
    if (!g.drag.note.empty()) drag.Set("note", Json::String(g.drag.note));
    j.Set("drag_across_shots", std::move(drag));
    Json stab = Json::Object();
    stab.Set("S_g", estimate(g.stability.s_g));
    stab.Set("S_d", estimate(g.stability.s_d));
    stab.Set("dynamic_margin", estimate(g.stability.margin));
    stab.Set("spin_per_m", Json::Number(g.stability.spin_per_m));
    stab.Set("definition",
             Json::String("McCoy's: S_g = I_x^2 (p/V)^2 / (2 rho S d I_y C_M_alpha), S_d and the "
                          "margin S_d (2 - S_d) - 1/S_g, rates per p D/V"));
    if (!g.stability.note.empty()) stab.Set("note", Json::String(g.stability.note));
    j.Set("stability", std::move(stab));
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

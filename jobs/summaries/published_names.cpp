#include "jobs/summaries/published_names.hpp"

#include <cmath>
#include <map>

#include "data/settings_names.hpp"

namespace aerofit::jobs {

std::string TableIxName(const std::string& parameter) {
  // DREV-TM-9703, Table IX ("six-degree-of-freedom aerodynamic coefficients - multiple
  // fits"): CX is the zero-yaw axial force (C_A_T's constant, positive), CX2 its
  // alpha_T^2 term (not Table VII's CDSQ, which is the drag's), CXM and CmaM the Mach
  // slopes within a group.
  static const std::map<std::string, std::string> kNames = {
      {"C_A_T[0]", "CX"},         {"C_A_T[2]", "CX2"},       {"C_A_T[M0]", "CXM"},
      {"C_N_T[1]", "CNa"},        {"C_m0_T[1]", "Cma"},      {"C_m0_T[3]", "Cma3"},
      {"C_m0_T[M1]", "CmaM"},     {"C_lp[0]", "Clp"},        {"C_m_q_plus_alpha_dot[0]", "Cmq"},
      {"C_n_p_alpha[0]", "Cnpa"}, {"C_Y_p_alpha[0]", "CYpa"}};
  const auto it = kNames.find(parameter);
  return it == kNames.end() ? std::string() : it->second;
}

std::string TableViiName(const std::string& column) {
  // DREV-TM-9703, Table VII ("linear theory aerodynamic coefficients").
  static const std::map<std::string, std::string> kNames = {
      {"C_D", "CD"},           {"C_D0", "CD0"},      {"C_D_delta2", "CDSQ"},
      {"C_N_alpha", "CNa"},    {"C_m_alpha", "Cma"}, {"C_m_q_plus_alpha_dot", "Cmq"},
      {"C_n_p_alpha", "Cnpa"}, {"C_lp", "Clp"}};
  const auto it = kNames.find(column);
  return it == kNames.end() ? std::string() : it->second;
}

std::string CoefficientOf(const std::string& parameter) {
  return parameter.substr(0, parameter.find('['));
}

OtherRateForm OtherRateFormOf(const dynamics::AeroDatabase<double>& db,
                              const std::string& coefficient) {
  OtherRateForm f;
  for (const dynamics::AeroCurve<double>& c : dynamics::AeroCurves<double>())
    if (c.key == coefficient)
      f.rate_term = c.section == dynamics::CurveSection::kDynamic ||
                    c.section == dynamics::CurveSection::kMagnus;
  if (!f.rate_term) return f;
  dynamics::AeroDatabase<double> other;
  other.rate_nondim = db.rate_nondim == dynamics::RateNondim::kHalfLengthOverSpeed
                          ? dynamics::RateNondim::kLengthOverSpeed
                          : dynamics::RateNondim::kHalfLengthOverSpeed;
  f.rate_nondim = data::NameOf(data::RateNondimNames(), other.rate_nondim);
  f.factor = other.RateDivisor() / db.RateDivisor();
  return f;
}

Json OtherRateFormJson(const dynamics::AeroDatabase<double>& db, const std::string& coefficient,
                       double value, double sigma) {
  const OtherRateForm f = OtherRateFormOf(db, coefficient);
  if (!f.rate_term) return Json::Null();
  Json j = Json::Object();
  j.Set("rate_nondim", Json::String(f.rate_nondim));
  j.Set("value", Json::Number(value * f.factor));
  j.Set("sigma", std::isfinite(sigma) ? Json::Number(sigma * f.factor) : Json::Null());
  return j;
}

}  // namespace aerofit::jobs

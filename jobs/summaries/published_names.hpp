// Range tables as ranges print them (issue 24, item 4): the names DREV-TM-9703's
// tables give the database's terms, and a rate term in the other rate form
// (McCoy's tables are all per p D/V, DREV's per p D/(2V); docs/aero-database.md,
// "Rate forms"), so that a summary can be set beside the table it is checked against.
#pragma once

#include <string>

#include "aerofit/dynamics/aero_database.hpp"
#include "aerofit/jobs/summaries/json.hpp"

namespace aerofit::jobs {

/// Table IX's name of a 6-DOF group term ("C_A_T[0]" -> "CX", "C_m0_T[M1]" -> "CmaM");
/// empty where the table has none.
std::string TableIxName(const std::string& parameter);

/// Table VII's name of a linear-theory column ("C_D" -> "CD"); empty where none.
std::string TableViiName(const std::string& column);

/// A rate term ("C_lp", "C_m_q_plus_alpha_dot", the Magnus terms, ...) in the rate form
/// the database does not use: C' = C k' / k for the divisors k of the database's
/// p D / (k V) and k' of the other's. `rate_term` false for a static term.
struct OtherRateForm {
  bool rate_term = false;
  std::string rate_nondim;  // "D/V" or "D/2V"
  double factor = 1.0;      // k' / k
};
OtherRateForm OtherRateFormOf(const dynamics::AeroDatabase<double>& db,
                              const std::string& coefficient);

/// {"rate_nondim": ..., "value": v f, "sigma": s f} of a rate term (sigma null when not
/// finite); Json::Null() for a static one.
Json OtherRateFormJson(const dynamics::AeroDatabase<double>& db, const std::string& coefficient,
                       double value, double sigma);

/// The coefficient of a parameter's name: "C_lp[0]" -> "C_lp".
std::string CoefficientOf(const std::string& parameter);

}  // namespace aerofit::jobs

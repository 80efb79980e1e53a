// The `spin:` of a fit case or of one of its shots (docs/fit-case.md, "Spin"): a
// shell's range data carry no roll, so its spin comes from the barrel's twist or a
// stated p0. The sign is the spin's direction: checked against the case's
// `direction` where it gives one.
#include <cmath>
#include <cstdio>

#include "data/fit_case_sections.hpp"

namespace aerofit::data::fit_case_sections {
namespace {

std::string Number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

SpinSpec ReadSpin(const YamlMap& m, double calibre_m, std::string* direction) {
  m.CheckKeys({"twist_calibres_per_turn", "twist_m_per_turn", "p0_rad_s", "p0_deg_s",
               "sigma_percent", "sigma_p0_rad_s", "direction"});
  if (m.Has("direction")) {
    *direction = m.String("direction");
    if (*direction != "right" && *direction != "left")
      m.Fail("direction", "expected right (p > 0: clockwise seen from behind) or left");
  }
  const char* keys[] = {"twist_calibres_per_turn", "twist_m_per_turn", "p0_rad_s", "p0_deg_s"};
  const char* given = nullptr;
  for (const char* k : keys)
    if (m.Has(k)) {
      if (given)
        m.Fail(k, std::string("give one of twist_calibres_per_turn, twist_m_per_turn and p0 (") +
                      given + " is given too)");
      given = k;
    }
  SpinSpec s;
  s.line = m.line();
  s.direction = *direction;
  if (!given && m.Has("direction") && m.node().size() == 1) return s;  // the direction alone
  if (!given)
    m.Fail("twist_calibres_per_turn",
           "missing: a spin needs twist_calibres_per_turn, twist_m_per_turn or p0_rad_s");
  const std::string key = given;
  const bool twist = key.rfind("twist", 0) == 0;
  double value = 0.0;
  if (twist) {
    value = m.Number(key);
    s.source = SpinSpec::Source::kTwist;
    s.twist_m_per_turn = key == "twist_m_per_turn" ? value : value * calibre_m;
  } else {
    value = *m.OptionalRateRadS("p0");
    s.source = SpinSpec::Source::kP0;
    s.p0_rad_s = value;
  }
  if (!std::isfinite(value) || value == 0.0)
    m.Fail(key, twist ? "must not be zero (a barrel turns the shell once per twist length; "
                        "a right-hand twist is positive, a left-hand one negative)"
                      : "must not be zero (without spin give no spin: block)");
  if (!direction->empty() && (value > 0.0) != (*direction == "right"))
    m.Fail(key, "has the wrong sign for the case's spin direction: " + *direction + " needs a " +
                    (*direction == "right" ? "positive" : "negative") + " value, got " +
                    Number(value));
  if (m.Has("sigma_percent") && m.Has("sigma_p0_rad_s"))
    m.Fail("sigma_p0_rad_s", "give sigma_percent or sigma_p0_rad_s, not both");
  if (m.Has("sigma_percent")) {
    const double pct = m.Number("sigma_percent");
    if (!(pct > 0.0) || !std::isfinite(pct))
      m.Fail("sigma_percent", "must be positive (leave it out to hold the spin)");
    s.sigma_fraction = pct / 100.0;
  }
  if (m.Has("sigma_p0_rad_s")) {
    if (twist) m.Fail("sigma_p0_rad_s", "goes with p0_rad_s; with a twist give sigma_percent");
    const double sigma = m.Number("sigma_p0_rad_s");
    if (!(sigma > 0.0) || !std::isfinite(sigma))
      m.Fail("sigma_p0_rad_s", "must be positive (leave it out to hold the spin)");
    s.sigma_fraction = sigma / std::abs(s.p0_rad_s);
  }
  return s;
}

}  // namespace aerofit::data::fit_case_sections

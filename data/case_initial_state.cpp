// The initial_state block of a case file: position, speed (over the ground, or the
// airspeed) and its angles,
// Euler angles and body rates, converted to the 13-state quaternion form.
#include <vector>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/dynamics/rotation.hpp"
#include "data/case_sections.hpp"
#include "dynamics/wind_angles.hpp"

namespace aerofit::data::case_sections {
namespace {

std::vector<std::string> Concat(std::initializer_list<std::vector<std::string>> lists) {
  std::vector<std::string> all;
  for (const auto& l : lists) all.insert(all.end(), l.begin(), l.end());
  return all;
}

Eigen::Vector3d ReadPosition(const YamlMap& m) {
  m.CheckKeys({"x_m", "y_m", "z_m", "altitude_m"});
  if (m.Has("z_m") == m.Has("altitude_m"))
    throw InputError(m.file(), m.line(), m.path(),
                     "give either z_m (planet frame, positive down) or altitude_m");
  const double z_m = m.Has("z_m") ? m.Number("z_m") : -m.Number("altitude_m");  // h = -Z_P
  return {m.Number("x_m"), m.Number("y_m"), z_m};
}

/// Body-axis velocity from a speed and either (alpha, beta) or (alpha_T, phi_alphaT):
/// `speed_m_s` is the speed over the ground (the angles those of the velocity over
/// the ground), `airspeed_m_s` the airspeed (the angles the air-relative ones), the
/// wind at the start added back: V_B = V_air,B + T_BP^T W_P (eq 63).
Eigen::Vector3d ReadVelocity(const YamlMap& m, const dynamics::Wind<double>& wind,
                             const Eigen::Vector3d& r_planet_m,
                             const dynamics::Mat3<double>& t_bp) {
  if (m.Has("speed_m_s") == m.Has("airspeed_m_s"))
    m.Fail(m.Has("speed_m_s") ? "airspeed_m_s" : "speed_m_s",
           "give speed_m_s (the speed over the ground) or airspeed_m_s (the airspeed, the "
           "wind at the start subtracted), one of them");
  const bool air = m.Has("airspeed_m_s");
  const char* const key = air ? "airspeed_m_s" : "speed_m_s";
  const double speed_m_s = m.Number(key);
  if (speed_m_s < 0.0) m.Fail(key, "must not be negative");
  const std::optional<double> alpha = m.OptionalAngleRad("alpha");
  const std::optional<double> beta = m.OptionalAngleRad("beta");
  const std::optional<double> alpha_t = m.OptionalAngleRad("alpha_t");
  const std::optional<double> phi_alpha_t = m.OptionalAngleRad("phi_alpha_t");
  double alpha_rad = alpha.value_or(0.0), beta_rad = beta.value_or(0.0);
  if (alpha_t || phi_alpha_t) {
    if (alpha || beta) {
      const std::string key =
          m.Has("alpha_t_deg") || m.Has("alpha_t_rad")
              ? (m.Has("alpha_t_deg") ? "alpha_t_deg" : "alpha_t_rad")
              : (m.Has("phi_alpha_t_deg") ? "phi_alpha_t_deg" : "phi_alpha_t_rad");
      m.Fail(key, "give alpha and beta, or alpha_t and phi_alpha_t, not both");
    }
    dynamics::AlphaBetaFromTotal(alpha_t.value_or(0.0), phi_alpha_t.value_or(0.0), &alpha_rad,
                                 &beta_rad);  // eqs (70)-(71)
  }
  const Eigen::Vector3d v = dynamics::VelocityFromAlphaBeta(speed_m_s, alpha_rad, beta_rad);
  if (!air || wind.IsZero()) return v;
  const Eigen::Vector3d w_planet = wind.Evaluate(-r_planet_m[2]).velocity_planet_m_s;  // h = -Z_P
  return v + t_bp.transpose() * w_planet;
}

}  // namespace

void ReadInitialState(const YamlMap& m, CaseFile* c) {
  m.CheckKeys(Concat({{"t0_s", "position_m", "speed_m_s", "airspeed_m_s"},
                      AngleKeys("alpha"),
                      AngleKeys("beta"),
                      AngleKeys("alpha_t"),
                      AngleKeys("phi_alpha_t"),
                      AngleKeys("psi"),
                      AngleKeys("theta"),
                      AngleKeys("phi"),
                      RateKeys("p"),
                      RateKeys("q"),
                      RateKeys("r")}));
  c->t0_s = m.NumberOr("t0_s", 0.0);
  dynamics::QuaternionState<double>& x = c->initial_state;
  x.segment<3>(dynamics::kPositionIndex) = ReadPosition(m.Map("position_m"));
  x[dynamics::kRateIndex] = m.RateRadS("p");
  x[dynamics::kRateIndex + 1] = m.RateRadS("q");
  x[dynamics::kRateIndex + 2] = m.RateRadS("r");
  const double psi = m.AngleRad("psi"), theta = m.AngleRad("theta"), phi = m.AngleRad("phi");
  const dynamics::Mat3<double> t_bp = dynamics::BodyToPlanetFromEuler<double>(psi, theta, phi);
  x.segment<4>(dynamics::kAttitudeIndex) =
      dynamics::QuaternionFromBodyToPlanet<double>(t_bp);  // eqs (23), (32)-(36)
  x.segment<3>(dynamics::kVelocityIndex) =
      ReadVelocity(m, c->model.wind, x.segment<3>(dynamics::kPositionIndex), t_bp);
}

void CheckStartInsideAtmosphere(const YamlMap& initial, const dynamics::Atmosphere& atmosphere,
                                const dynamics::QuaternionState<double>& state) {
  if (atmosphere.model != dynamics::Atmosphere::Model::kUs1976) return;
  double low_m = 0.0, high_m = 0.0;
  atmosphere.DefinedRange(&low_m, &high_m);
  const double altitude_m = -state[dynamics::kPositionIndex + 2];
  if (altitude_m >= low_m && altitude_m <= high_m) return;
  const YamlMap position = initial.Map("position_m");
  position.Fail(position.Has("altitude_m") ? "altitude_m" : "z_m",
                "altitude " + FormatG(altitude_m / 1000.0, 6) +
                    " km is outside the US 1976 atmosphere (-5 to 86 km); give a table "
                    "atmosphere (model: table) for that altitude");
}

}  // namespace aerofit::data::case_sections

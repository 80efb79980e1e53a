#include "aerofit/jobs/summaries/reference_json.hpp"

#include "data/settings_names.hpp"

namespace aerofit::jobs {

Json ReferenceJson(const dynamics::AeroDatabase<double>& db,
                   const Eigen::Vector3d& centre_of_mass_m) {
  Json ref = Json::Object();
  ref.Set("length_m", Json::Number(db.reference_length_m));
  ref.Set("area_m2", Json::Number(db.reference_area_m2));
  ref.Set("roll_length_m", Json::Number(db.roll_length_m));
  ref.Set("pitch_length_m", Json::Number(db.pitch_length_m));
  ref.Set("yaw_length_m", Json::Number(db.yaw_length_m));
  ref.Set("rate_nondim", Json::String(data::NameOf(data::RateNondimNames(), db.rate_nondim)));
  ref.Set("damping_rates", Json::String(data::NameOf(data::DampingRatesNames(), db.damping_rates)));
  ref.Set("static_model", Json::String(data::NameOf(data::StaticModelNames(), db.static_model)));
  // What the numbers mean, in every summary (issue 24, item 4): the rate terms'
  // form and the Magnus sign.
  ref.Set("rate_terms", Json::String(std::string("per unit rate l/(kV): k = ") +
                                     (db.RateDivisor() == 2.0 ? "2" : "1") +
                                     " (rate_nondim); a term's in the other form is "
                                     "in_other_rate_form where a summary gives it"));
  ref.Set("magnus_sign",
          Json::String("McCoy's: force (rho S D p / 2) C_Y_p_alpha (V x x_B) / k, moment about "
                       "the centre of mass (rho S D^2 p / 2) C_n_p_alpha (v, w) / k "
                       "(docs/model.md, \"Magnus\")"));
  Json cm = Json::Object();
  cm.Set("xi_m", Json::Number(centre_of_mass_m[0]));
  cm.Set("eta_m", Json::Number(centre_of_mass_m[1]));
  cm.Set("zeta_m", Json::Number(centre_of_mass_m[2]));
  ref.Set("centre_of_mass_m", std::move(cm));
  return ref;
}

}  // namespace aerofit::jobs

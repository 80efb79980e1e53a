#include "jobs/reference_json.hpp"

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
  Json cm = Json::Object();
  cm.Set("xi_m", Json::Number(centre_of_mass_m[0]));
  cm.Set("eta_m", Json::Number(centre_of_mass_m[1]));
  cm.Set("zeta_m", Json::Number(centre_of_mass_m[2]));
  ref.Set("centre_of_mass_m", std::move(cm));
  return ref;
}

}  // namespace aerofit::jobs

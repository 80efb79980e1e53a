#include "aerofit/jobs/summaries/flight_estimates_json.hpp"

#include <vector>

namespace aerofit::jobs {

void SetFlightEstimates(const estimation::FlightEstimate& fe,
                        const estimation::ReconstructOptions& o, Json* flight) {
  auto vec = [](const std::array<double, 3>& v) {
    return Json::Numbers(std::vector<double>(v.begin(), v.end()));
  };
  if (o.gyro_bias) {
    flight->Set("gyro_bias_rad_s", vec(fe.gyro_bias_rad_s));
    flight->Set("gyro_bias_sigma_rad_s", vec(fe.gyro_bias_sigma));
    flight->Set("gyro_bias_sigma_coloured_rad_s", vec(fe.gyro_bias_sigma_coloured));
  }
  if (o.accel_bias) {
    flight->Set("accelerometer_bias_m_s2", vec(fe.accel_bias_m_s2));
    flight->Set("accelerometer_bias_sigma_m_s2", vec(fe.accel_bias_sigma));
    flight->Set("accelerometer_bias_sigma_coloured_m_s2", vec(fe.accel_bias_sigma_coloured));
  }
  // The IMU's scale factors (sensor axes) and time offsets, when estimated; a sigma
  // the data could not determine is null.
  if (o.imu.gyro_scale_free) {
    flight->Set("gyro_scale", vec(fe.gyro_scale));
    flight->Set("gyro_scale_sigma", vec(fe.gyro_scale_sigma));
  }
  if (o.imu.accel_scale_free) {
    flight->Set("accelerometer_scale", vec(fe.accel_scale));
    flight->Set("accelerometer_scale_sigma", vec(fe.accel_scale_sigma));
  }
  if (o.imu.gyro_time_offset.free) {
    flight->Set("gyro_time_offset_s", Json::Number(fe.gyro_time_offset_s));
    flight->Set("gyro_time_offset_sigma_s", Json::Number(fe.gyro_time_offset_sigma_s));
  }
  if (o.imu.accel_time_offset.free) {
    flight->Set("accelerometer_time_offset_s", Json::Number(fe.accel_time_offset_s));
    flight->Set("accelerometer_time_offset_sigma_s", Json::Number(fe.accel_time_offset_sigma_s));
  }
  flight->Set("density_scale", Json::Number(fe.density_scale));
  flight->Set("density_scale_sigma",
              o.density_scale ? Json::Number(fe.density_scale_sigma) : Json::Null());
  flight->Set("density_scale_sigma_coloured",
              o.density_scale ? Json::Number(fe.density_scale_sigma_coloured) : Json::Null());
  if (!fe.wind_altitude_m.empty()) {
    // The estimated profile (docs/reconstruct.md, "Wind"): node values per component,
    // the sigma null for a held component or an undetermined node.
    Json wind = Json::Object();
    wind.Set("altitude_m", Json::Numbers(fe.wind_altitude_m));
    const char* const names[3] = {"north", "east", "down"};
    std::vector<std::string> free;
    for (int c = 0; c < 3; ++c)
      if (o.wind_free[c]) free.push_back(names[c]);
    wind.Set("free", Json::Strings(free));
    for (int c = 0; c < 3; ++c) {
      wind.Set(std::string(names[c]) + "_m_s", Json::Numbers(fe.wind_m_s[c]));
      wind.Set(std::string(names[c]) + "_sigma_m_s", Json::Numbers(fe.wind_sigma_m_s[c]));
      if (fe.wind_sigma_coloured_m_s[c].size() == fe.wind_altitude_m.size())
        wind.Set(std::string(names[c]) + "_sigma_coloured_m_s",
                 Json::Numbers(fe.wind_sigma_coloured_m_s[c]));
    }
    // A node outside the flown altitude range has no number (its free components'
    // values and sigmas null above) and a node the data hardly see is flagged as a
    // parameter is (docs/reconstruct.md, "Verdict per channel").
    auto bools = [](const std::vector<bool>& v) {
      Json a = Json::Array();
      for (bool b : v) a.Push(Json::Bool(b));
      return a;
    };
    for (int c = 0; c < 3; ++c)
      if (o.wind_free[c] && fe.wind_poorly_determined[c].size() == fe.wind_altitude_m.size())
        wind.Set(std::string(names[c]) + "_poorly_determined", bools(fe.wind_poorly_determined[c]));
    if (fe.wind_outside_flown_range.size() == fe.wind_altitude_m.size())
      wind.Set("outside_flown_range", bools(fe.wind_outside_flown_range));
    wind.Set("spacing_note",
             fe.wind_spacing_note.empty() ? Json::Null() : Json::String(fe.wind_spacing_note));
    wind.Set("file", Json::String("wind_" + fe.id + ".csv"));
    flight->Set("wind", std::move(wind));
  }
}

}  // namespace aerofit::jobs

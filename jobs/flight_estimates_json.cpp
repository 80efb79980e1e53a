#include "jobs/flight_estimates_json.hpp"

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
  }
  if (o.accel_bias) {
    flight->Set("accelerometer_bias_m_s2", vec(fe.accel_bias_m_s2));
    flight->Set("accelerometer_bias_sigma_m_s2", vec(fe.accel_bias_sigma));
  }
  flight->Set("density_scale", Json::Number(fe.density_scale));
  flight->Set("density_scale_sigma",
              o.density_scale ? Json::Number(fe.density_scale_sigma) : Json::Null());
}

}  // namespace aerofit::jobs

#include "aerofit/jobs/flight_data_job.hpp"

#include <cmath>
#include <map>
#include <random>

#include "aerofit/data/geodetic.hpp"
#include "aerofit/data/imu_mounting.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/dynamics/measured_channels.hpp"
#include "aerofit/estimation/flight/static_source.hpp"
#include "estimation/flight/flight_outputs.hpp"
#include "estimation/flight/imu_prediction.hpp"
#include "estimation/flight/static_pressure.hpp"
#include "estimation/toolkit/job_control.hpp"

namespace aerofit::jobs {

using enum dynamics::FlightChannel;
using dynamics::kFlightChannels;
namespace {

constexpr unsigned kImu = 1, kPosition = 2, kAltitude = 4, kPressure = 8, kGnss = 16;
// Times t + dt of the IMU's rows with time offsets: samples without rows of their own.
constexpr unsigned kGyroShifted = 32, kAccelShifted = 64;

// Above this a rate is a typing mistake (and far above any flight instrumentation).
constexpr double kMaxRate_hz = 1e5;

std::string Finite(const std::string& name, double v) {
  return std::isfinite(v) && v >= 0.0 ? "" : name + ": must be finite and not negative";
}

}  // namespace

std::string ImuOfFlightDataOptions(const FlightDataOptions& o, const Eigen::Vector3d& r_cm_m,
                                   estimation::ImuModel* imu) {
  *imu = estimation::ImuModel{};
  if (!o.imu_axes.empty() && !o.imu_quaternion.empty())
    return "--imu-axes, --imu-quaternion: give the mounting one way, not both";
  if (!o.imu_axes.empty()) {
    if (o.imu_axes.size() != 3)
      return "--imu-axes: give the sensor axes of body x, y and z, e.g. -Y,X,Z";
    int bad = -1;
    const std::string why = data::BodyFromSensorAxes({o.imu_axes[0], o.imu_axes[1], o.imu_axes[2]},
                                                     &imu->body_from_sensor, &bad);
    if (!why.empty()) return "--imu-axes: " + why;
  }
  if (!o.imu_quaternion.empty()) {
    if (o.imu_quaternion.size() != 4) return "--imu-quaternion: give four numbers, W,X,Y,Z";
    const std::string why = data::BodyFromSensorQuaternion(
        {o.imu_quaternion[0], o.imu_quaternion[1], o.imu_quaternion[2], o.imu_quaternion[3]},
        &imu->body_from_sensor);
    if (!why.empty()) return "--imu-quaternion: " + why;
  }
  if (!o.imu_position_m.empty()) {
    if (o.imu_position_m.size() != 3) return "--imu-position-m: give three numbers, XI,ETA,ZETA";
    for (const double v : o.imu_position_m)
      if (!std::isfinite(v)) return "--imu-position-m: must be finite";
    imu->lever_arm_body_m =
        Eigen::Vector3d(o.imu_position_m[0], o.imu_position_m[1], o.imu_position_m[2]) - r_cm_m;
  }
  for (const auto& [name, v] : {std::pair{"--gyro-time-offset-s", o.gyro_time_offset_s},
                                std::pair{"--accel-time-offset-s", o.accel_time_offset_s}})
    if (!std::isfinite(v) || std::abs(v) > 1.0)
      return std::string(name) + ": must be finite and at most 1 s in size";
  imu->gyro_time_offset.value_s = o.gyro_time_offset_s;
  imu->accel_time_offset.value_s = o.accel_time_offset_s;
  return "";
}

std::string CheckFlightDataOptions(const FlightDataOptions& o) {
  for (const auto& [name, rate] : {std::pair{"--imu-rate-hz", o.imu_rate_hz},
                                   std::pair{"--position-rate-hz", o.position_rate_hz},
                                   std::pair{"--altitude-rate-hz", o.altitude_rate_hz},
                                   std::pair{"--pressure-rate-hz", o.pressure_rate_hz},
                                   std::pair{"--gnss-rate-hz", o.gnss_rate_hz}}) {
    if (std::string bad = Finite(name, rate); !bad.empty()) return bad;
    if (rate > kMaxRate_hz) return std::string(name) + ": must not exceed 1e5 Hz";
  }
  if (o.imu_rate_hz == 0.0 && o.position_rate_hz == 0.0 && o.altitude_rate_hz == 0.0 &&
      o.pressure_rate_hz == 0.0 && o.gnss_rate_hz == 0.0)
    return "--imu-rate-hz, --position-rate-hz, --altitude-rate-hz, --pressure-rate-hz, "
           "--gnss-rate-hz: all 0, nothing to write";
  if (!(std::fabs(o.static_source_k) < 1.0)) return "--static-source-k: |K| must be below 1";
  if (o.gnss_rate_hz > 0.0 && o.gnss_site.size() != 3)
    return "--gnss-site: give LAT_DEG,LON_DEG,ELEVATION_M (the origin of the planet frame) with "
           "--gnss-rate-hz";
  if (!o.gnss_site.empty()) {
    if (o.gnss_site.size() != 3)
      return "--gnss-site: give three numbers, LAT_DEG,LON_DEG,ELEVATION_M";
    if (!(std::fabs(o.gnss_site[0]) <= 90.0)) return "--gnss-site: latitude outside [-90, 90] deg";
    if (!(o.gnss_site[1] >= -180.0 && o.gnss_site[1] <= 360.0))
      return "--gnss-site: longitude outside [-180, 360] deg";
    if (!(std::fabs(o.gnss_site[2]) < 1e5)) return "--gnss-site: elevation beyond 100 km";
  }
  for (const auto& [name, bias] : {std::pair{"--gyro-bias-deg-s", &o.gyro_bias_deg_s},
                                   std::pair{"--accel-bias-m-s2", &o.accel_bias_m_s2}}) {
    if (bias->size() != 3) return std::string(name) + ": give three numbers, BX,BY,BZ";
    for (const double b : *bias)
      if (!std::isfinite(b)) return std::string(name) + ": must be finite";
  }
  for (const auto& [name, scale] :
       {std::pair{"--gyro-scale", &o.gyro_scale}, std::pair{"--accel-scale", &o.accel_scale}}) {
    if (scale->size() != 3) return std::string(name) + ": give three numbers, SX,SY,SZ";
    for (const double s : *scale)
      if (!std::isfinite(s) || !(std::abs(s) < 1.0))
        return std::string(name) +
               ": must be finite and above -1 and below 1 (reading = (1 + s) "
               "true + bias)";
  }
  estimation::ImuModel imu;
  if (std::string bad = ImuOfFlightDataOptions(o, Eigen::Vector3d::Zero(), &imu); !bad.empty())
    return bad;
  for (const auto& [name, sigma] : {std::pair{"--gyro-noise-deg-s", o.gyro_noise_deg_s},
                                    std::pair{"--accel-noise-m-s2", o.accel_noise_m_s2},
                                    std::pair{"--position-noise-m", o.position_noise_m},
                                    std::pair{"--altitude-noise-m", o.altitude_noise_m},
                                    std::pair{"--pressure-noise-pa", o.pressure_noise_pa},
                                    std::pair{"--gnss-noise-m", o.gnss_noise_m}})
    if (std::string bad = Finite(name, sigma); !bad.empty()) return bad;
  return "";
}

std::string FlightDataPlan(const data::CaseFile& c, const FlightDataOptions& o,
                           dynamics::OutputPlan* plan, std::vector<unsigned>* masks) {
  std::map<double, unsigned> times;
  const double duration = c.plan.t_end_s - c.t0_s;
  for (const auto& [rate, bit] :
       {std::pair{o.imu_rate_hz, kImu}, std::pair{o.position_rate_hz, kPosition},
        std::pair{o.altitude_rate_hz, kAltitude}, std::pair{o.pressure_rate_hz, kPressure},
        std::pair{o.gnss_rate_hz, kGnss}}) {
    if (rate == 0.0) continue;
    if (duration * rate + 1.0 > static_cast<double>(kMaxFlightDataRows))
      return "more than " + std::to_string(kMaxFlightDataRows) +
             " flight-data rows (lower a rate or output.t_end_s)";
    // t0 + k / rate: equal rational times of two rates are the same double, since
    // each division is correctly rounded.
    for (long k = 0;; ++k) {
      const double t = c.t0_s + static_cast<double>(k) / rate;
      if (t > c.plan.t_end_s) break;
      times[t] |= bit;
      // The IMU's quantities at t + dt (FlightDataFromSimulation), where the flight has them.
      for (const auto& [dt, shifted] : {std::pair{o.gyro_time_offset_s, kGyroShifted},
                                        std::pair{o.accel_time_offset_s, kAccelShifted}})
        if (bit == kImu && dt != 0.0 && t + dt >= c.t0_s && t + dt <= c.plan.t_end_s)
          times[t + dt] |= shifted;
    }
  }
  *plan = c.plan;
  plan->times_s.clear();
  masks->clear();
  for (const auto& [t, mask] : times) {
    plan->times_s.push_back(t);
    masks->push_back(mask);
  }
  return "";
}

data::FlightData FlightDataFromSimulation(const dynamics::VehicleModel<double>& model,
                                          const dynamics::SimulationResult& result,
                                          const std::vector<unsigned>& masks,
                                          const FlightDataOptions& o, std::uint64_t seed) {
  data::FlightData d;
  d.path = o.path;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double gyro_sigma = o.gyro_noise_deg_s * data::kRadPerDeg;
  estimation::ImuModel imu;
  ImuOfFlightDataOptions(o, model.r_cm_m, &imu);  // checked by CheckFlightDataOptions
  const bool mounted = !imu.AtCentreOfMassInBodyAxes() || o.gyro_scale != std::vector(3, 0.0) ||
                       o.accel_scale != std::vector(3, 0.0);
  // The states of the flight by time, for the IMU's shifted samples.
  std::map<double, const dynamics::QuaternionState<double>*> at;
  for (const auto& smp : result.samples)
    if (smp.kind == dynamics::SampleKind::kTime) at.emplace(smp.t_s, &smp.x);
  for (const auto& smp : result.samples) {
    estimation::ThrowIfCancelled();  // Ctrl-C from Python (a row is microseconds)
    if (smp.kind != dynamics::SampleKind::kTime) continue;
    if (smp.index < 0 || static_cast<std::size_t>(smp.index) >= masks.size()) continue;
    if (!d.rows.empty() && !(smp.t_s > d.rows.back().t_s)) continue;
    unsigned mask = masks[static_cast<std::size_t>(smp.index)] &
                    (kImu | kPosition | kAltitude | kPressure | kGnss);
    // A mounted IMU reads at t + dt: the state there (a plan time of FlightDataPlan),
    // none past the flight's ends.
    const dynamics::QuaternionState<double>* x_gyro = &smp.x;
    const dynamics::QuaternionState<double>* x_accel = &smp.x;
    if ((mask & kImu) && mounted) {
      auto state_at = [&](double dt) -> const dynamics::QuaternionState<double>* {
        if (dt == 0.0) return &smp.x;
        const auto it = at.find(smp.t_s + dt);
        return it == at.end() ? nullptr : it->second;
      };
      x_gyro = state_at(o.gyro_time_offset_s);
      x_accel = state_at(o.accel_time_offset_s);
      if (x_gyro == nullptr || x_accel == nullptr) mask &= ~kImu;
    }
    if (mask == 0) continue;
    data::FlightDataRow row;
    row.t_s = smp.t_s;
    auto put = [&](int channel, double truth, double sigma) {
      row.value[channel] = truth + sigma * n01(rng);
      row.present[channel] = true;
    };
    // The truth from the estimators' own sensor model (PredictFlightChannels), so
    // that data made here and the reconstruction's prediction of it are one model.
    std::array<bool, kFlightChannels> wanted{};
    for (int i = 0; i < 3; ++i) {
      wanted[kFlightP + i] = wanted[kFlightAx + i] = (mask & kImu) != 0;
      wanted[kFlightX + i] = (mask & kPosition) != 0;
    }
    wanted[kFlightAltitude] = (mask & kAltitude) != 0;
    std::array<double, kFlightChannels> truth{};
    estimation::PredictFlightChannels(model, smp.x, wanted, &truth, smp.t_s);
    if ((mask & kImu) && mounted) {
      // Sensor axes, at the sensor, at t + dt; (1 + s) true + bias.
      dynamics::Vec3<double> g, a;
      estimation::PredictImuReadings<double>(model, *x_gyro, imu, 0.0, 0.0, &g, nullptr,
                                             smp.t_s + o.gyro_time_offset_s);
      estimation::PredictImuReadings<double>(model, *x_accel, imu, 0.0, 0.0, nullptr, &a,
                                             smp.t_s + o.accel_time_offset_s);
      for (int i = 0; i < 3; ++i)
        put(kFlightP + i, (1.0 + o.gyro_scale[i]) * g[i] + o.gyro_bias_deg_s[i] * data::kRadPerDeg,
            gyro_sigma);
      for (int i = 0; i < 3; ++i)
        put(kFlightAx + i, (1.0 + o.accel_scale[i]) * a[i] + o.accel_bias_m_s2[i],
            o.accel_noise_m_s2);
    } else if (mask & kImu) {
      for (int i = 0; i < 3; ++i)
        put(kFlightP + i, truth[kFlightP + i] + o.gyro_bias_deg_s[i] * data::kRadPerDeg,
            gyro_sigma);
      for (int i = 0; i < 3; ++i)  // specific force: aerodynamic force / mass
        put(kFlightAx + i, truth[kFlightAx + i] + o.accel_bias_m_s2[i], o.accel_noise_m_s2);
    }
    if (mask & kPosition)
      for (int i = 0; i < 3; ++i) put(kFlightX + i, truth[kFlightX + i], o.position_noise_m);
    if (mask & kAltitude) put(kFlightAltitude, truth[kFlightAltitude], o.altitude_noise_m);
    if (mask & kPressure) {
      const estimation::StaticSourceModel source{};  // K constant, no lag
      put(kFlightStaticPressure,
          estimation::PredictStaticPressure(model, smp.x, source, &o.static_source_k),
          o.pressure_noise_pa);
    }
    if (mask & kGnss) {
      std::array<double, 3> ned{};
      for (int i = 0; i < 3; ++i) ned[i] = smp.x[i] + o.gnss_noise_m * n01(rng);
      const data::Geodetic site{o.gnss_site[0] * data::kRadPerDeg,
                                o.gnss_site[1] * data::kRadPerDeg, o.gnss_site[2]};
      const data::Geodetic g = data::NedToGeodetic(ned, site);
      row.gnss.present = true;
      row.gnss.latitude_rad = g.latitude_rad;
      row.gnss.longitude_rad = g.longitude_rad;
      row.gnss.has_height = true;
      row.gnss.height_m = g.height_m;
    }
    d.rows.push_back(row);
  }
  return d;
}

std::string FlightDataComment(const data::CaseFile& c, const FlightDataOptions& o,
                              std::uint64_t seed) {
  auto g = [](double v) { return data::FormatExact(v); };
  std::string s = "aerofit flight data, format described in docs/flight-data.md\n";
  s += "simulated by aerofit simulate from case " + c.name + ", noise seed " +
       std::to_string(seed) + "\n";
  if (o.imu_rate_hz > 0.0)
    s += "IMU (p, q, r, ax, ay, az) at " + g(o.imu_rate_hz) + " Hz, white noise " +
         g(o.gyro_noise_deg_s) + " deg/s and " + g(o.accel_noise_m_s2) + " m/s^2\n";
  if (o.imu_rate_hz > 0.0 &&
      (!o.imu_axes.empty() || !o.imu_quaternion.empty() || !o.imu_position_m.empty())) {
    // The mounting is installation data (the scale factors, time offsets and biases
    // are what a reconstruction estimates, and are not written).
    s += "IMU mounting:";
    if (!o.imu_axes.empty())
      s += " axes x: " + o.imu_axes[0] + ", y: " + o.imu_axes[1] + ", z: " + o.imu_axes[2] + ";";
    if (!o.imu_quaternion.empty())
      s += " quaternion w, x, y, z: " + g(o.imu_quaternion[0]) + ", " + g(o.imu_quaternion[1]) +
           ", " + g(o.imu_quaternion[2]) + ", " + g(o.imu_quaternion[3]) + ";";
    if (!o.imu_position_m.empty())
      s += " position from O xi, eta, zeta: " + g(o.imu_position_m[0]) + ", " +
           g(o.imu_position_m[1]) + ", " + g(o.imu_position_m[2]) + " m;";
    s += "\n";
  }
  if (o.position_rate_hz > 0.0)
    s += "position (x, y, z) at " + g(o.position_rate_hz) + " Hz, white noise " +
         g(o.position_noise_m) + " m\n";
  if (o.altitude_rate_hz > 0.0)
    s += "altitude (h) at " + g(o.altitude_rate_hz) + " Hz, white noise " + g(o.altitude_noise_m) +
         " m\n";
  if (o.pressure_rate_hz > 0.0)
    s += "static pressure (p) at " + g(o.pressure_rate_hz) + " Hz, white noise " +
         g(o.pressure_noise_pa) + " Pa\n";
  if (o.gnss_rate_hz > 0.0)
    s += "GNSS (lat, lon, WGS-84 height) at " + g(o.gnss_rate_hz) + " Hz, white noise " +
         g(o.gnss_noise_m) + " m on north, east, down; site " + g(o.gnss_site[0]) + " deg, " +
         g(o.gnss_site[1]) + " deg, " + g(o.gnss_site[2]) + " m\n";
  return s;
}

}  // namespace aerofit::jobs

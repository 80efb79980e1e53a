#include "aerofit/estimation/flight/kinematic_fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "aerofit/estimation/flight/flight_fit.hpp"
#include "aerofit/estimation/flight/imu_model.hpp"
#include "dynamics/equations_of_motion.hpp"
#include "estimation/flight/coloured_residuals.hpp"
#include "estimation/flight/gnss_fix.hpp"
#include "estimation/flight/imu_prediction.hpp"
#include "estimation/flight/kinematic_model.hpp"
#include "estimation/flight/static_pressure.hpp"
#include "estimation/toolkit/free_term_mach.hpp"
#include "estimation/toolkit/job_control.hpp"
#include "estimation/toolkit/parameter_estimates.hpp"
#include "estimation/toolkit/progress_printer.hpp"

namespace aerofit::estimation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// An estimate further than this from its prior's value, in prior sigmas, is a
/// warning (docs/kinematic.md, "The verdict and the sigmas").
constexpr double kPriorConflictSigmas = 4.0;

std::string Format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

/// The channels a kinematic fit predicts from its path.
bool IsKinematicMeasurement(int ch) {
  switch (ch) {
    case kFlightX:
    case kFlightY:
    case kFlightZ:
    case kFlightAltitude:
    case kFlightVx:
    case kFlightVy:
    case kFlightVz:
    case kFlightAirspeed:
    case kFlightStaticPressure:
    case kFlightGnssNorth:
    case kFlightGnssEast:
    case kFlightGnssDown:
      return true;
    default:
      return false;
  }
}

bool IsImuChannel(int ch) { return ch >= kFlightP && ch <= kFlightAz; }

struct Measurement {
  int line = 0;
  double t_s = 0;
  int channel = 0;
  double value = 0, sigma = 1;
};

/// Everything the cost reads: constant over the fit.
struct KinematicData {
  const dynamics::VehicleModel<double>* model = nullptr;
  const std::vector<FreeCoefficient>* free = nullptr;
  std::vector<KinematicImuReading> readings;
  std::vector<Measurement> measurements;           // grouped by channel, in time within each
  std::array<bool, 3> force_axis{};                // body axes with equation-error rows
  std::array<int, 3> force_sensor_axis{};          // the sensor axis along each body axis
  std::array<std::vector<double>, 3> force_sigma;  // per reading, per body axis
  KinematicOptions options;
  std::vector<double> static_k_held;
  Vec3<double> gyro_bias_held = Vec3<double>::Zero(), accel_bias_held = Vec3<double>::Zero();
  /// The path starts on the launch rail (KinematicRail): held there until the last
  /// button leaves it.
  std::optional<KinematicRail> rail;
  const KinematicRail* Rail() const { return rail ? &*rail : nullptr; }
  /// Per body axis, per reading: its force row excluded by the case (`exclude:`).
  std::array<std::vector<bool>, 3> force_excluded;
  int ForceRows() const {
    return static_cast<int>(readings.size()) * (force_axis[0] + force_axis[1] + force_axis[2]);
  }
  int Rows() const { return static_cast<int>(measurements.size()) + ForceRows(); }
  /// The sizes of the path's parameter blocks, the first ones in Unpack's order: the
  /// state at the first reading and the IMU's errors. The path depends on no other.
  std::vector<int> PathBlockSizes() const {
    const KinematicOptions& o = options;
    std::vector<int> sizes = {6, 4};
    for (bool on : {o.gyro_bias, o.accel_bias, o.gyro_scale, o.accel_scale})
      if (on) sizes.push_back(3);
    if (o.misalignment) sizes.push_back(2);
    if (o.time_offset_free) sizes.push_back(1);
    return sizes;
  }
};

/// The parameters of one evaluation, unpacked from Ceres' blocks.
template <typename T>
struct Unpacked {
  Vec3<T> r0, v0;
  Vec4<T> eps0;
  KinematicImuErrors<T> errors;
  std::vector<T> k;
  T gnss_latency_s = T(0);
  T ignition_s = T(0), thrust_scale = T(1), power_on_c_a = T(0);
  dynamics::VehicleModel<T> model;
};

template <typename T>
Unpacked<T> Unpack(const KinematicData& d, T const* const* p) {
  const KinematicOptions& o = d.options;
  Unpacked<T> u;
  for (int i = 0; i < 3; ++i) {
    u.r0[i] = p[0][i];
    u.v0[i] = p[0][3 + i];
  }
  for (int i = 0; i < 4; ++i) u.eps0[i] = p[1][i];
  int b = 2;
  auto vec3 = [&](bool free_, const Vec3<double>& held) {
    Vec3<T> v;
    for (int i = 0; i < 3; ++i) v[i] = free_ ? p[b][i] : T(held[i]);
    if (free_) ++b;
    return v;
  };
  u.errors.gyro_bias = vec3(o.gyro_bias, d.gyro_bias_held);
  u.errors.accel_bias = vec3(o.accel_bias, d.accel_bias_held);
  u.errors.gyro_scale = vec3(o.gyro_scale, Vec3<double>::Zero());
  u.errors.accel_scale = vec3(o.accel_scale, Vec3<double>::Zero());
  if (o.misalignment) {
    u.errors.misalignment = RotationOfVector<T>(Vec3<T>(T(0), p[b][0], p[b][1]));
    ++b;
  }
  u.errors.time_offset_s = o.time_offset_free ? p[b++][0] : T(o.time_offset_initial_s);
  const int nk = o.static_source.KCount();
  u.k.resize(static_cast<std::size_t>(nk));
  for (int i = 0; i < nk; ++i)
    u.k[static_cast<std::size_t>(i)] =
        o.static_k_free ? p[b][i] : T(d.static_k_held[static_cast<std::size_t>(i)]);
  if (o.static_k_free) ++b;
  u.gnss_latency_s = o.gnss_latency_free ? p[b++][0] : T(o.gnss_latency_s);
  const bool motor = o.motor.has_value();
  u.ignition_s = motor && o.ignition_free ? p[b++][0] : T(o.ignition_s);
  u.thrust_scale = motor && o.thrust_scale_free ? p[b++][0] : T(o.thrust_scale);
  u.power_on_c_a = motor && o.power_on_c_a_free ? p[b++][0] : T(o.power_on_c_a);
  u.model = d.model->template cast<T>();
  for (std::size_t f = 0; f < d.free->size(); ++f)
    ApplyFreeCoefficient((*d.free)[f], p[b + static_cast<int>(f)], &u.model.aero);
  return u;
}

/// The static port's reading at a kinematic point: PredictStaticPressure's model
/// (aerofit/estimation/flight/static_source.hpp, reading = p(h) + K(M) q_c(p, M) - tau dp/dt) in
/// planet axes, where the Mach number is |v_P - W_P(h)| / a(h) and dh/dt = -v_down:
/// the same numbers without the body axes, and the atmosphere and the held wind
/// carried as functions of the altitude (AirAtAltitude).
template <typename T>
T StaticPressureAtPoint(const dynamics::VehicleModel<double>& model, const KinematicPoint<T>& pt,
                        const StaticSourceModel& source, const T* k) {
  const T h = -pt.r_planet_m[2];
  const T p = PressureAtAltitude(model.atmosphere, h);
  const KinematicAltitudeAir<T> air = AirAtAltitude(model.atmosphere, model.wind, h);
  const Vec3<T> v_air_planet =
      model.wind.IsZero() ? pt.v_planet_m_s : Vec3<T>(pt.v_planet_m_s - air.wind_planet_m_s);
  const T mach = v_air_planet.norm() / air.speed_of_sound_m_s;
  T reading = p + StaticSourceK(source.mach_nodes, k, mach) * ImpactPressure(p, mach);
  if (source.lag_s > 0.0) {
    const T h_dot = -pt.v_planet_m_s[2];
    const T dp_dh = PressureAtAltitude(model.atmosphere, T(h + 0.5)) -
                    PressureAtAltitude(model.atmosphere, T(h - 0.5));
    reading -= T(source.lag_s) * dp_dh * h_dot;
  }
  return reading;
}

/// What a channel reads at the point (the model's prediction).
template <typename T>
T Predict(const Unpacked<T>& u, const KinematicData& d, const KinematicPoint<T>& pt, int ch) {
  switch (ch) {
    case kFlightX:
    case kFlightY:
    case kFlightZ:
      return pt.r_planet_m[ch - kFlightX];
    case kFlightAltitude:
      return -pt.r_planet_m[2];
    case kFlightVx:
    case kFlightVy:
    case kFlightVz:
      return pt.v_planet_m_s[ch - kFlightVx];
    case kFlightAirspeed:
      return AirspeedAtPoint(d.model->atmosphere, d.model->wind, pt);
    case kFlightStaticPressure:
      return StaticPressureAtPoint(*d.model, pt, d.options.static_source, u.k.data());
    case kFlightGnssNorth:
    case kFlightGnssEast:
    case kFlightGnssDown: {
      const int i = ch - kFlightGnssNorth;
      return pt.r_planet_m[i] - u.gnss_latency_s * pt.v_planet_m_s[i];
    }
    default:
      return T(0);
  }
}

/// The motor's part of the force rows at time t: thrust s T(t - t_ign) along body x,
/// the power-on C_A offset while it burns (-q S dC_A along x), and 1 / m(t).
template <typename T>
void MotorForce(const KinematicData& d, const Unpacked<T>& u, const T& t_s,
                const KinematicAir<T>& air, Vec3<T>* force, T* inv_mass,
                T* scaled_thrust_n = nullptr) {
  const KinematicMotor& m = *d.options.motor;
  const T tau = t_s - u.ignition_s;
  T thrust, burned;
  m.At(tau, &thrust, &burned);
  (*force)[0] += u.thrust_scale * thrust;
  if (scaled_thrust_n != nullptr) *scaled_thrust_n = u.thrust_scale * thrust;
  if (m.Burning(dynamics::ScalarPart(tau)))
    (*force)[0] -= air.dynamic_pressure_pa * d.model->aero.reference_area_m2 * u.power_on_c_a;
  *inv_mass = 1.0 / (d.model->body.properties.mass_kg + m.propellant_mass_kg * (1.0 - burned));
}

/// Whether the equation-error row of a body axis holds at a point of the path: on
/// the rail its reaction (normal to it) is in the side and normal readings, and at
/// rest the stop's (along it) in the axial one; neither is aerodynamic.
inline bool ForceRowHolds(RailPhase phase, int axis) {
  if (phase == RailPhase::kFree) return true;
  return axis == 0 && phase == RailPhase::kOnRail;
}

/// Whether reading k's force row of `axis` is fitted: it holds there, and the case
/// does not exclude it.
inline bool ForceRowFitted(const KinematicData& d, RailPhase phase, int axis, std::size_t k) {
  return ForceRowHolds(phase, axis) && !d.force_excluded[static_cast<std::size_t>(axis)][k];
}

/// Whether a pass of the Jets differentiates any of the path's parameters (for a
/// double: the path is wanted in any case).
template <typename T>
bool PathIsSeeded(const KinematicData& d, T const* const* p) {
  if constexpr (std::is_same_v<T, double>) {
    return true;
  } else {
    const std::vector<int> sizes = d.PathBlockSizes();
    for (std::size_t b = 0; b < sizes.size(); ++b)
      for (int i = 0; i < sizes[b]; ++i)
        if (!p[b][i].v.isZero()) return true;
    return false;
  }
}

template <typename T>
Vec3<double> ValuesOf(const Vec3<T>& x) {
  return Vec3<double>(dynamics::ScalarPart(x[0]), dynamics::ScalarPart(x[1]),
                      dynamics::ScalarPart(x[2]));
}

/// The path of the evaluation: integrated in T where the Jets differentiate one of
/// its parameters, else in double and carried as constants. Autodiff's passes over
/// the static source's K and the force terms (two of four on the Hedy coast) then
/// skip the Jet integration, which was 40 % of the fit's time there.
template <typename T>
std::vector<KinematicPoint<T>> PathOf(const KinematicData& d, const Unpacked<T>& u,
                                      T const* const* p) {
  std::vector<KinematicPoint<T>> path;
  if (PathIsSeeded(d, p)) {
    IntegrateKinematic<T>(d.readings, 0, d.readings.size() - 1, d.options.mounting, u.errors, u.r0,
                          u.v0, u.eps0, d.model->gravity.g_m_s2, &path, d.Rail());
    return path;
  }
  KinematicImuErrors<double> e;
  e.gyro_bias = ValuesOf(u.errors.gyro_bias);
  e.accel_bias = ValuesOf(u.errors.accel_bias);
  e.gyro_scale = ValuesOf(u.errors.gyro_scale);
  e.accel_scale = ValuesOf(u.errors.accel_scale);
  e.time_offset_s = dynamics::ScalarPart(u.errors.time_offset_s);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      e.misalignment(i, j) = dynamics::ScalarPart(u.errors.misalignment(i, j));
  Vec4<double> eps0;
  for (int i = 0; i < 4; ++i) eps0[i] = dynamics::ScalarPart(u.eps0[i]);
  std::vector<KinematicPoint<double>> plain;
  IntegrateKinematic<double>(d.readings, 0, d.readings.size() - 1, d.options.mounting, e,
                             ValuesOf(u.r0), ValuesOf(u.v0), eps0, d.model->gravity.g_m_s2, &plain,
                             d.Rail());
  path.resize(plain.size());
  for (std::size_t k = 0; k < plain.size(); ++k) {
    const KinematicPoint<double>& a = plain[k];
    KinematicPoint<T>& b = path[k];
    b.t_s = T(a.t_s);
    b.r_planet_m = a.r_planet_m.template cast<T>();
    b.v_planet_m_s = a.v_planet_m_s.template cast<T>();
    b.eps = a.eps.template cast<T>();
    b.t_bp = a.t_bp.template cast<T>();
    b.omega_body_rad_s = a.omega_body_rad_s.template cast<T>();
    b.f_body_m_s2 = a.f_body_m_s2.template cast<T>();
    b.lever_arm_m_s2 = a.lever_arm_m_s2.template cast<T>();
    b.rail = a.rail;
  }
  return path;
}

/// The whole fit as one residual block: the path from the IMU, then every
/// measurement row and every equation-error row. Rows are normalised (/ sigma).
struct KinematicCost {
  const KinematicData* d;
  template <typename T>
  bool operator()(T const* const* p, T* residual) const {
    const Unpacked<T> u = Unpack<T>(*d, p);
    const std::vector<KinematicPoint<T>> path = PathOf(*d, u, p);
    int row = 0;
    for (const Measurement& m : d->measurements) {
      std::size_t k = PointBefore(path, m.t_s);
      if (k + 1 >= path.size()) k = path.size() - 2;
      const KinematicPoint<T> pt = InterpolatedPoint(path, k, m.t_s, false);
      residual[row++] = (Predict(u, *d, pt, m.channel) - m.value) / m.sigma;
    }
    // The force rows in the sensor's own axes, as it reads them: the noise of a
    // reading is then the row's, whatever the scale factor (rows of the corrected
    // force, (f_m - b) / (1 + s) against F / m, would let a larger s shrink them all).
    const double inv_mass = 1.0 / d->model->body.properties.mass_kg;
    const Mat3<T> sensor_from_body =
        (u.errors.misalignment * d->options.mounting.body_from_sensor.cast<T>()).transpose();
    std::vector<Vec3<T>> reading(path.size());
    for (std::size_t k = 0; k < path.size(); ++k) {
      const KinematicAir<T> air = AirAtPoint(u.model, d->model->wind, path[k]);
      Vec3<T> force = air.force_aero_body_n;
      T mass_inv = T(inv_mass);
      if (d->options.motor) MotorForce(*d, u, path[k].t_s, air, &force, &mass_inv);
      const Vec3<T> sensor = sensor_from_body * (force * mass_inv + path[k].lever_arm_m_s2);
      for (int i = 0; i < 3; ++i)
        reading[k][i] = (1.0 + u.errors.accel_scale[i]) * sensor[i] + u.errors.accel_bias[i];
    }
    for (int axis = 0; axis < 3; ++axis) {
      if (!d->force_axis[static_cast<std::size_t>(axis)]) continue;
      const int i = d->force_sensor_axis[static_cast<std::size_t>(axis)];
      for (std::size_t k = 0; k < path.size(); ++k)
        residual[row++] = ForceRowFitted(*d, path[k].rail, axis, k)
                              ? (reading[k][i] - T(d->readings[k].accel_m_s2[i])) /
                                    d->force_sigma[static_cast<std::size_t>(axis)][k]
                              : T(0);
    }
    return true;
  }
};

/// The body axis's sigma: that of the sensor axis mostly along it.
int SensorAxisOf(const Eigen::Matrix3d& body_from_sensor, int body_axis) {
  int best = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(body_from_sensor(body_axis, i)) > std::abs(body_from_sensor(body_axis, best)))
      best = i;
  return best;
}

const char* kAxisName[3] = {"axial", "side", "normal"};

enum class BlockKind {
  kPositionVelocity,
  kAttitude,
  kGyroBias,
  kAccelBias,
  kGyroScale,
  kAccelScale,
  kMisalignment,
  kTimeOffset,
  kStaticK,
  kGnssLatency,
  kIgnition,
  kThrustScale,
  kPowerOnCA,
  kAero
};

/// The parameter blocks in the covariance's order, with each coordinate's name (as
/// the 6-DOF reconstruction names the same quantity, so that one `priors:` list
/// reads in both modes: docs/flight-case.md, "priors").
struct Layout {
  std::vector<std::vector<double>> blocks;
  std::vector<std::vector<std::string>> names;  // per block, per coordinate (attitude: 3)
  std::vector<BlockKind> kind;
  int aero_first_block = 0;
  void Add(BlockKind k, std::vector<double> values, std::vector<std::string> n) {
    kind.push_back(k);
    blocks.push_back(std::move(values));
    names.push_back(std::move(n));
  }
  /// The block and coordinate of a name; none for an unknown one.
  std::optional<std::pair<std::size_t, int>> Find(const std::string& name) const {
    for (std::size_t b = 0; b < names.size(); ++b)
      for (std::size_t i = 0; i < names[b].size(); ++i)
        if (names[b][i] == name) return std::make_pair(b, static_cast<int>(i));
    return std::nullopt;
  }
};

Layout MakeLayout(const std::string& id, const dynamics::QuaternionState<double>& x0,
                  const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias,
                  const KinematicOptions& o, const std::vector<FreeCoefficient>& free) {
  Layout L;
  const std::string p = id + " initial ";
  const Eigen::Vector3d v = dynamics::BodyToPlanet<double, 13>(x0) * x0.segment<3>(3);
  L.Add(BlockKind::kPositionVelocity, {x0[0], x0[1], x0[2], v[0], v[1], v[2]},
        {p + "x_m", p + "y_m", p + "z_m", p + "v_north_m_s", p + "v_east_m_s", p + "v_down_m_s"});
  const Eigen::Vector4d eps = x0.segment<4>(dynamics::kAttitudeIndex);
  L.Add(BlockKind::kAttitude, {eps[0], eps[1], eps[2], eps[3]},
        {p + "attitude rotation 1_rad", p + "attitude rotation 2_rad",
         p + "attitude rotation 3_rad"});
  auto add3 = [&](bool on, BlockKind k, const Eigen::Vector3d& value, const std::string& what,
                  const char* axes, const char* unit) {
    if (!on) return;
    std::vector<std::string> n;
    for (int i = 0; i < 3; ++i) n.push_back(id + " " + what + " " + axes[i] + unit);
    L.Add(k, {value[0], value[1], value[2]}, n);
  };
  add3(o.gyro_bias, BlockKind::kGyroBias, gyro_bias, "gyro bias", "pqr", "_rad_s");
  add3(o.accel_bias, BlockKind::kAccelBias, accel_bias, "accel bias", "xyz", "_m_s2");
  add3(o.gyro_scale, BlockKind::kGyroScale, Eigen::Vector3d::Zero(), "gyro scale", "pqr", "");
  add3(o.accel_scale, BlockKind::kAccelScale, Eigen::Vector3d::Zero(), "accel scale", "xyz", "");
  if (o.misalignment)
    L.Add(BlockKind::kMisalignment, {0.0, 0.0},
          {id + " IMU misalignment y_rad", id + " IMU misalignment z_rad"});
  if (o.time_offset_free)
    L.Add(BlockKind::kTimeOffset, {o.time_offset_initial_s}, {id + " IMU time offset_s"});
  if (o.static_k_free) {
    std::vector<std::string> n;
    for (int k = 0; k < o.static_source.KCount(); ++k)
      n.push_back(StaticSourceKName(id, o.static_source, k));
    L.Add(BlockKind::kStaticK, o.static_k_initial, n);
  }
  if (o.gnss_latency_free)
    L.Add(BlockKind::kGnssLatency, {o.gnss_latency_s}, {id + " GNSS latency_s"});
  if (o.motor && o.ignition_free)
    L.Add(BlockKind::kIgnition, {o.ignition_s}, {id + " motor ignition_s"});
  if (o.motor && o.thrust_scale_free)
    L.Add(BlockKind::kThrustScale, {o.thrust_scale}, {id + " motor thrust scale"});
  if (o.motor && o.power_on_c_a_free)
    L.Add(BlockKind::kPowerOnCA, {o.power_on_c_a}, {id + " power-on C_A offset"});
  L.aero_first_block = static_cast<int>(L.blocks.size());
  for (const FreeCoefficient& f : free) {
    std::vector<std::string> n;
    for (std::size_t k = 0; k < f.terms.size(); ++k) n.push_back(f.Name(k));
    L.Add(BlockKind::kAero, f.initial, n);
  }
  return L;
}

/// A Gaussian prior on one coordinate of a block: (x_i - mean) / sigma.
class PriorRow : public ceres::CostFunction {
 public:
  PriorRow(int block_size, int index, double mean, double sigma)
      : size_(block_size), index_(index), mean_(mean), sigma_(sigma) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(block_size);
  }
  bool Evaluate(double const* const* x, double* residual, double** jacobian) const override {
    residual[0] = (x[0][index_] - mean_) / sigma_;
    if (jacobian != nullptr && jacobian[0] != nullptr)
      for (int i = 0; i < size_; ++i) jacobian[0][i] = i == index_ ? 1.0 / sigma_ : 0.0;
    return true;
  }

 private:
  int size_, index_;
  double mean_, sigma_;
};

}  // namespace

bool KinematicOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (static_cast<int>(static_k_initial.size()) != static_source.KCount())
    return fail("static_k_initial must hold one value per K node");
  if (!std::isfinite(time_offset_initial_s) || !std::isfinite(gnss_latency_s))
    return fail("the time offset and latency must be finite");
  ImuModel imu;
  imu.body_from_sensor = mounting.body_from_sensor;
  imu.lever_arm_body_m = mounting.lever_arm_body_m;
  return imu.IsValid(error);
}

std::vector<std::string> KinematicParameterNames(const std::string& flight,
                                                 const std::vector<FreeCoefficient>& free,
                                                 const KinematicOptions& options) {
  dynamics::QuaternionState<double> x0 = dynamics::QuaternionState<double>::Zero();
  x0[dynamics::kAttitudeIndex + 3] = 1.0;
  const Layout L =
      MakeLayout(flight, x0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), options, free);
  std::vector<std::string> out;
  for (std::size_t b = 0; b < L.names.size(); ++b)
    if (L.kind[b] != BlockKind::kAttitude)
      for (const std::string& n : L.names[b]) out.push_back(n);
  return out;
}

const ParameterEstimate* FindKinematicEstimate(const KinematicResult& r, const std::string& name) {
  for (const ParameterEstimate& e : r.estimates)
    if (e.name == name) return &e;
  return nullptr;
}

namespace {

/// The apogee of a point mass flown from (r, v) with the database's axial force at
/// zero yaw along the airspeed, gravity and the model's wind (RK4, 0.01 s). NaN when
/// it does not climb.
double PointMassApogee(const dynamics::VehicleModel<double>& model, const Eigen::Vector3d& r0,
                       const Eigen::Vector3d& v0, double t0, double* t_apogee) {
  const double m = model.body.properties.mass_kg;
  auto accel = [&](const Eigen::Vector3d& r, const Eigen::Vector3d& v) {
    KinematicPoint<double> p;
    p.r_planet_m = r;
    Eigen::Vector3d v_air = v;
    if (!model.wind.IsZero()) v_air -= model.wind.Evaluate(-r[2]).velocity_planet_m_s;
    const double speed = v_air.norm();
    // Body x along the airspeed: alpha_T = 0; the planet velocity keeps the wind.
    p.v_planet_m_s = v;
    const Eigen::Vector3d x_body =
        speed > 0 ? Eigen::Vector3d(v_air / speed) : Eigen::Vector3d::UnitX();
    Eigen::Matrix3d t_bp;
    Eigen::Vector3d y = Eigen::Vector3d::UnitZ().cross(x_body);
    if (y.norm() < 1e-9) y = Eigen::Vector3d::UnitY();
    y.normalize();
    t_bp.col(0) = x_body;
    t_bp.col(1) = y;
    t_bp.col(2) = x_body.cross(y);
    p.eps = dynamics::QuaternionFromBodyToPlanet<double>(t_bp);
    p.t_bp = t_bp;
    p.omega_body_rad_s.setZero();
    const KinematicAir<double> air = AirAtPoint(model, model.wind, p);
    return Eigen::Vector3d(t_bp * air.force_aero_body_n / m +
                           Eigen::Vector3d(0, 0, model.gravity.g_m_s2));
  };
  Eigen::Vector3d r = r0, v = v0;
  double t = t0;
  const double h = 0.01;
  if (v[2] >= 0) return kNaN;
  for (int step = 0; step < 200000; ++step) {
    const Eigen::Vector3d k1v = accel(r, v), k1r = v;
    const Eigen::Vector3d k2v = accel(r + 0.5 * h * k1r, v + 0.5 * h * k1v),
                          k2r = v + 0.5 * h * k1v;
    const Eigen::Vector3d k3v = accel(r + 0.5 * h * k2r, v + 0.5 * h * k2v),
                          k3r = v + 0.5 * h * k2v;
    const Eigen::Vector3d k4v = accel(r + h * k3r, v + h * k3v), k4r = v + h * k3v;
    const Eigen::Vector3d r1 = r + h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r);
    const Eigen::Vector3d v1 = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (v1[2] >= 0) {
      // The vertical speed crosses zero in the step: the top of the cubic through
      // the step's ends (Hermite, with the vertical accelerations).
      const double a0 = accel(r, v)[2], a1 = accel(r1, v1)[2];
      // v_z linear-ish: s where v_z = 0, then z by the Hermite cubic.
      const double s = -v[2] / (v1[2] - v[2]);
      const double hs = s * h;
      const double z = r[2] + v[2] * hs + 0.5 * a0 * hs * hs + (a1 - a0) * hs * hs * hs / (6 * h);
      *t_apogee = t + hs;
      return -z;
    }
    r = r1;
    v = v1;
    t += h;
  }
  return kNaN;
}

}  // namespace

KinematicResult ReconstructKinematic(const FlightMeasurements& flight,
                                     const dynamics::AeroDatabase<double>& start,
                                     const std::vector<FreeCoefficient>& free,
                                     const KinematicOptions& options) {
  const auto clock_start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("kinematic options: " + error);
  if (flight.samples.empty()) throw std::invalid_argument(flight.id + ": no samples to fit");
  KinematicResult res;
  res.free = free;

  KinematicData d;
  dynamics::VehicleModel<double> model = flight.model;
  model.aero = start;
  d.model = &model;
  d.free = &res.free;
  d.options = options;
  d.static_k_held = options.static_k_initial;

  const double t_from = flight.samples.front().t_s, t_to = flight.samples.back().t_s;
  const std::vector<FlightSample>& all =
      flight.start_samples.empty() ? flight.samples : flight.start_samples;
  // The IMU: every reading with all six channels in the fitted window.
  for (const FlightSample& s : all) {
    if (s.t_s < t_from || s.t_s > t_to) continue;
    bool ok = true;
    for (int ch = kFlightP; ch <= kFlightAz; ++ch) ok = ok && s.present[ch];
    if (!ok) continue;
    KinematicImuReading r;
    r.t_s = s.t_s;
    r.line = s.line;
    for (int i = 0; i < 3; ++i) {
      r.gyro_rad_s[i] = s.value[kFlightP + i];
      r.accel_m_s2[i] = s.value[kFlightAx + i];
    }
    d.readings.push_back(r);
    for (int axis = 0; axis < 3; ++axis) {
      const int sensor = SensorAxisOf(options.mounting.body_from_sensor, axis);
      const double sigma = s.sigma[kFlightAx + sensor];
      d.force_sigma[static_cast<std::size_t>(axis)].push_back(sigma > 0 ? sigma : 1.0);
      d.force_excluded[static_cast<std::size_t>(axis)].push_back(s.excluded[kFlightAx + sensor]);
    }
  }
  if (d.readings.size() < 3)
    throw std::invalid_argument(flight.id +
                                ": the kinematic mode needs IMU readings with all of p, q, r, ax, "
                                "ay, az in the fitted window");
  const double t_imu_from = d.readings.front().t_s, t_imu_to = d.readings.back().t_s;
  std::array<bool, kFlightChannels> not_read{};
  for (const FlightSample& s : flight.samples)
    for (int ch = 0; ch < kFlightChannels; ++ch) {
      if (!s.present[ch]) continue;
      if (!IsKinematicMeasurement(ch)) {
        if (!IsImuChannel(ch)) not_read[ch] = true;
        continue;
      }
      if (s.t_s < t_imu_from || s.t_s > t_imu_to) continue;
      d.measurements.push_back({s.line, s.t_s, ch, s.value[ch], s.sigma[ch]});
    }
  for (int ch = 0; ch < kFlightChannels; ++ch)
    if (not_read[ch]) res.channels_not_read.push_back(kFlightChannelSiNames[ch]);
  std::stable_sort(
      d.measurements.begin(), d.measurements.end(),
      [](const Measurement& a, const Measurement& b) { return a.channel < b.channel; });
  for (int axis = 0; axis < 3; ++axis)
    d.force_sensor_axis[static_cast<std::size_t>(axis)] =
        SensorAxisOf(options.mounting.body_from_sensor, axis);
  d.force_axis[0] = true;
  d.force_axis[1] = d.force_axis[2] = options.normal_force_rows;
  // The centre of mass over the burn (tanks draining, a grain burning in place): the
  // sensor's lever arm r_imu - r_cm(t) moves with it, at the initial ignition. The
  // arm's own rate and acceleration (the centre moving in the body) are left out:
  // 2 omega x r' is 0.02 m/s^2 for Hedy's 0.2 m over 8 s at 0.4 rad/s of pitch.
  if (options.motor && options.motor->HasPlace()) {
    const KinematicMotor& mo = *options.motor;
    const double m_b = model.body.properties.mass_kg;
    const Eigen::Vector3d r_cm_b = model.r_cm_m;
    auto& arms = d.options.mounting.lever_arm_by_reading;
    arms.resize(d.readings.size());
    for (std::size_t k = 0; k < d.readings.size(); ++k) {
      double left = 0, x_p = 0;
      mo.PropellantAt(d.readings[k].t_s - options.ignition_s, &left, &x_p);
      const Eigen::Vector3d r_cm =
          (m_b * r_cm_b + left * Eigen::Vector3d(x_p, 0, 0)) / (m_b + left);
      arms[k] = options.mounting.lever_arm_body_m + (r_cm_b - r_cm);
    }
    const Eigen::Vector3d& first = arms.front();
    res.centre_of_mass_shift_m = (first - arms.back()).norm();
  }
  // The thrust table's own error in the axial rows while it burns (at the initial
  // ignition and scale, so that the rows' weights do not move with the fit): in
  // quadrature, sigma^2 + (f s T / m)^2.
  if (options.motor && options.motor->thrust_sigma_fraction > 0) {
    const KinematicMotor& mo = *options.motor;
    for (std::size_t k = 0; k < d.readings.size(); ++k) {
      double thrust = 0, burned = 0;
      mo.At(d.readings[k].t_s - options.ignition_s, &thrust, &burned);
      const double mass = model.body.properties.mass_kg + mo.propellant_mass_kg * (1 - burned);
      const double extra = mo.thrust_sigma_fraction * options.thrust_scale * thrust / mass;
      double& sigma = d.force_sigma[0][k];
      sigma = std::sqrt(sigma * sigma + extra * extra);
    }
  }

  // The start.
  ImuModel imu;
  imu.body_from_sensor = options.mounting.body_from_sensor;
  imu.lever_arm_body_m = options.mounting.lever_arm_body_m;
  dynamics::QuaternionState<double> x0;
  if (options.strapdown) {
    StrapdownOptions sd = *options.strapdown;
    sd.until_s = t_to;
    sd.aiding_from_s = t_from;
    const StrapdownResult strap =
        StrapdownFromRail(ImuInBodyAxes(all, imu), model.gravity.g_m_s2, sd);
    if (strap.points.empty())
      throw std::invalid_argument(flight.id + ": the strapdown start found no IMU readings");
    x0 = strap.StateAt(t_imu_from);
    const Eigen::Matrix3d sensor_from_body = imu.body_from_sensor.transpose();
    d.gyro_bias_held = sensor_from_body * strap.gyro_bias_rad_s;
    d.accel_bias_held = sensor_from_body * strap.accel_bias_m_s2;
    res.start_from = "a strapdown integration from the rail (rest " +
                     Format("%.0f samples, lift-off %.3f s, rail exit %.3f s)", strap.rest_samples,
                            strap.liftoff_s, strap.rail_exit_s);
    // A window that starts on the rail: the path is held to it (KinematicRail) from
    // the strapdown's lift-off, detected from the log, for the travel left.
    const double length_m = options.strapdown->rail.length_m;
    if (length_m > 0 && std::isfinite(strap.liftoff_s) && !(t_imu_from >= strap.rail_exit_s)) {
      const Eigen::Vector3d u = options.strapdown->rail.DirectionPlanet();
      const double travel_m =
          std::max(0.0, u.dot(x0.segment<3>(0) - strap.points.front().r_planet_m));
      d.rail = KinematicRail{strap.liftoff_s, std::max(0.0, length_m - travel_m),
                             options.strapdown->liftoff_excess_m_s2};
      res.rail.on_rail = true;
      res.rail.length_m = length_m;
      res.rail.liftoff_s = strap.liftoff_s;
    }
  } else if (options.has_initial_guess) {
    x0 = options.initial_guess;
    res.start_from = "the case's initial_state";
  } else {
    x0 = InitialFlightGuess(GyrosInBodyAxes(flight, imu));
    res.start_from = "the data (InitialFlightGuess)";
  }
  const Eigen::Matrix3d t_bp0 = dynamics::BodyToPlanet<double, 13>(x0);
  if (!options.strapdown) {
    // The guess is the state at the first sample; the path starts at the first
    // reading with all six IMU channels, which may be later: moved there at its velocity.
    const double lead_s = t_imu_from - flight.samples.front().t_s;
    x0.segment<3>(0) += lead_s * (t_bp0 * x0.segment<3>(dynamics::kVelocityIndex));
  }

  // Parameter blocks, in the covariance's order.
  Layout L = MakeLayout(flight.id, x0, d.gyro_bias_held, d.accel_bias_held, options, res.free);
  std::vector<std::size_t> attitude_blocks = {1};
  for (std::size_t b = 0; b < L.blocks.size(); ++b)
    if (L.kind[b] == BlockKind::kGyroBias || L.kind[b] == BlockKind::kGyroScale)
      attitude_blocks.push_back(b);

  // Holds and priors by name (docs/kinematic.md, "Priors and holds").
  std::vector<std::vector<bool>> held(L.blocks.size());
  for (std::size_t b = 0; b < L.blocks.size(); ++b) held[b].assign(L.blocks[b].size(), false);
  // At rest on the rail the velocity is 0, not a parameter.
  if (d.rail && t_imu_from < d.rail->liftoff_s)
    for (std::size_t i = 3; i < 6; ++i) {
      held[0][i] = true;
      L.blocks[0][i] = 0.0;
    }
  struct PriorAt {
    ParameterPrior prior;
    std::size_t block;
    int index;
  };
  std::vector<PriorAt> prior_rows;
  for (const ParameterPrior& pr : options.priors) {
    const auto at = L.Find(pr.name);
    if (!at || at->first == 1)
      throw std::invalid_argument("prior or hold on '" + pr.name +
                                  "': no parameter of this kinematic reconstruction");
    if (pr.held) {
      held[at->first][static_cast<std::size_t>(at->second)] = true;
      L.blocks[at->first][static_cast<std::size_t>(at->second)] = pr.value;
      res.held.push_back(pr.name);
    } else {
      prior_rows.push_back({pr, at->first, at->second});
    }
  }

  ceres::Problem::Options po;
  po.manifold_ownership = ceres::TAKE_OWNERSHIP;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  auto* cost = new ceres::DynamicAutoDiffCostFunction<KinematicCost, 8>(new KinematicCost{&d});
  std::vector<double*> ptrs;
  for (auto& b : L.blocks) {
    cost->AddParameterBlock(static_cast<int>(b.size()));
    ptrs.push_back(b.data());
  }
  cost->SetNumResiduals(d.Rows());
  problem.AddResidualBlock(cost, nullptr, ptrs);
  problem.SetManifold(L.blocks[1].data(), new ceres::EigenQuaternionManifold());
  for (std::size_t b = 0; b < L.blocks.size(); ++b) {
    if (b == 1) continue;
    std::vector<int> fixed;
    for (std::size_t i = 0; i < held[b].size(); ++i)
      if (held[b][i]) fixed.push_back(static_cast<int>(i));
    if (fixed.size() == held[b].size())
      problem.SetParameterBlockConstant(L.blocks[b].data());
    else if (!fixed.empty())
      problem.SetManifold(L.blocks[b].data(),
                          new ceres::SubsetManifold(static_cast<int>(held[b].size()), fixed));
  }
  for (const PriorAt& pa : prior_rows)
    problem.AddResidualBlock(new PriorRow(static_cast<int>(L.blocks[pa.block].size()), pa.index,
                                          pa.prior.value, pa.prior.sigma),
                             nullptr, L.blocks[pa.block].data());
  for (std::size_t f = 0; f < res.free.size(); ++f) {
    const FreeCoefficient& fc = res.free[f];
    const std::size_t b = static_cast<std::size_t>(L.aero_first_block) + f;
    for (std::size_t k = 0; k < fc.terms.size(); ++k) {
      if (held[b][k]) continue;
      if (k < fc.lower.size() && std::isfinite(fc.lower[k]))
        problem.SetParameterLowerBound(L.blocks[b].data(), static_cast<int>(k), fc.lower[k]);
      if (k < fc.upper.size() && std::isfinite(fc.upper[k]))
        problem.SetParameterUpperBound(L.blocks[b].data(), static_cast<int>(k), fc.upper[k]);
    }
  }
  // The tangent space's columns (what the covariance is over): each block's free
  // coordinates, the attitude's three.
  std::vector<std::string> names;
  std::vector<std::pair<std::size_t, int>> column_of;  // block, index (the attitude: 0..2)
  for (std::size_t b = 0; b < L.blocks.size(); ++b) {
    if (b == 1) {
      for (int i = 0; i < 3; ++i) {
        names.push_back(L.names[b][static_cast<std::size_t>(i)]);
        column_of.push_back({b, i});
      }
      continue;
    }
    for (std::size_t i = 0; i < L.blocks[b].size(); ++i)
      if (!held[b][i]) {
        names.push_back(L.names[b][i]);
        column_of.push_back({b, static_cast<int>(i)});
      }
  }

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = options.gradient_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.num_threads = 1;
  std::unique_ptr<ProgressPrinter> printer;
  if (options.progress) {
    printer = std::make_unique<ProgressPrinter>("kinematic");
    so.callbacks.push_back(printer.get());
    so.update_state_every_iteration = false;
  }
  // Two stages: first the translation (position, velocity, accelerometer, K, the
  // force terms) on the strapdown's attitude, then everything. From the start at
  // once, the gyro biases' leverage (a pitch error of 1 mrad/s is 0.6 deg after 10 s,
  // 3 m/s of velocity at 300 m/s) let Levenberg-Marquardt's first steps turn the
  // attitude to wrong basins on the Hedy coast (gyro biases of 1 rad/s absorbed by
  // an accelerometer bias of 10 m/s^2).
  JobControlCallback control("kinematic");
  so.callbacks.push_back(&control);
  ceres::Solver::Summary summary;
  for (std::size_t b : attitude_blocks) problem.SetParameterBlockConstant(L.blocks[b].data());
  ceres::Solve(so, &problem, &summary);
  int iterations = static_cast<int>(summary.iterations.size()) - 1;
  ThrowIfCancelled();
  for (std::size_t b : attitude_blocks) problem.SetParameterBlockVariable(L.blocks[b].data());
  ceres::Solve(so, &problem, &summary);
  ThrowIfCancelled();
  iterations += static_cast<int>(summary.iterations.size()) - 1;
  res.converged = summary.termination_type == ceres::CONVERGENCE;
  res.termination = summary.message;
  res.iterations = iterations;

  // The Jacobian at the end (tangent space), for the covariance and the colour.
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = ptrs;
  double total_cost = 0;
  std::vector<double> residuals;
  ceres::CRSMatrix jac;
  problem.Evaluate(eo, &total_cost, &residuals, nullptr, &jac);
  const int m = static_cast<int>(residuals.size()), n = static_cast<int>(names.size());
  if (jac.num_cols != n)
    throw std::logic_error("kinematic fit: the Jacobian's columns are not the tangent space's");
  // The force rows that hold at the end point: on the rail some are its reaction's
  // (ForceRowHolds), rows of 0 that count neither as measurements nor in a series.
  std::array<std::vector<bool>, 3> force_row_holds;
  int rows_not_holding = 0;
  {
    const std::vector<const double*> eptrs(ptrs.begin(), ptrs.end());
    const Unpacked<double> ue = Unpack<double>(d, eptrs.data());
    std::vector<KinematicPoint<double>> pe;
    IntegrateKinematic<double>(d.readings, 0, d.readings.size() - 1, options.mounting, ue.errors,
                               ue.r0, ue.v0, ue.eps0, model.gravity.g_m_s2, &pe, d.Rail());
    for (int axis = 0; axis < 3; ++axis) {
      auto& used = force_row_holds[static_cast<std::size_t>(axis)];
      used.resize(pe.size());
      for (std::size_t k = 0; k < pe.size(); ++k) {
        used[k] = ForceRowFitted(d, pe[k].rail, axis, k);
        if (!used[k] && d.force_axis[static_cast<std::size_t>(axis)]) ++rows_not_holding;
      }
    }
    if (d.rail)
      for (const KinematicPoint<double>& pt : pe)
        if (pt.rail == RailPhase::kFree) {
          res.rail.exit_s = pt.t_s;
          res.rail.exit_speed_m_s = pt.v_planet_m_s.norm();
          break;
        }
  }
  const int m_used = m - rows_not_holding;
  res.chi_square = 2.0 * total_cost;
  res.measurements = m_used;
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(m, n);
  for (int r = 0; r < m; ++r)
    for (int idx = jac.rows[r]; idx < jac.rows[r + 1]; ++idx) j(r, jac.cols[idx]) = jac.values[idx];
  const Eigen::MatrixXd jtj = j.transpose() * j;
  Eigen::VectorXd scale(n);
  for (int i = 0; i < n; ++i) scale[i] = jtj(i, i) > 0 ? 1.0 / std::sqrt(jtj(i, i)) : 0.0;
  const Eigen::MatrixXd a = scale.asDiagonal() * jtj * scale.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a);
  const double lmax = eig.eigenvalues().maxCoeff();
  Eigen::MatrixXd a_pinv = Eigen::MatrixXd::Zero(n, n);
  std::vector<double> null_weight(static_cast<std::size_t>(n), 0.0);
  for (int k = 0; k < n; ++k) {
    const double l = eig.eigenvalues()[k];
    const Eigen::VectorXd vk = eig.eigenvectors().col(k);
    if (l > 1e-12 * lmax) {
      a_pinv += vk * vk.transpose() / l;
    } else {
      for (int i = 0; i < n; ++i) null_weight[static_cast<std::size_t>(i)] += vk[i] * vk[i];
    }
  }
  const Eigen::MatrixXd p_unscaled = scale.asDiagonal() * a_pinv * scale.asDiagonal();
  std::vector<bool> determined(static_cast<std::size_t>(n));
  int n_determined = 0;
  for (int i = 0; i < n; ++i) {
    determined[static_cast<std::size_t>(i)] =
        scale[i] > 0 && null_weight[static_cast<std::size_t>(i)] < 1e-2;
    n_determined += determined[static_cast<std::size_t>(i)] ? 1 : 0;
  }
  res.parameters = n;
  res.dof = m_used - n_determined;
  res.reduced_chi_square = res.dof > 0 ? res.chi_square / res.dof : kNaN;
  res.usable = res.converged && res.dof > 0;
  if (!res.converged) res.covariance_not_computed = "not converged: no covariance at this point";
  const double s2 = std::isfinite(res.reduced_chi_square) ? res.reduced_chi_square : 1.0;

  // Tangent-space values: the blocks' own, the attitude as its rotation from the start.
  std::vector<double> values(static_cast<std::size_t>(n), 0.0);
  for (int c = 0; c < n; ++c) {
    const auto [b, i] = column_of[static_cast<std::size_t>(c)];
    values[static_cast<std::size_t>(c)] = b == 1 ? 0.0 : L.blocks[b][static_cast<std::size_t>(i)];
  }

  // Series for the colour: each channel's rows in time order.
  std::vector<ResidualSeries> series;
  std::vector<int> series_channel;
  {
    int row = 0;
    std::size_t i = 0;
    while (i < d.measurements.size()) {
      ResidualSeries s;
      const int ch = d.measurements[i].channel;
      std::vector<std::pair<double, int>> rows;
      while (i < d.measurements.size() && d.measurements[i].channel == ch) {
        rows.push_back({d.measurements[i].t_s, row++});
        ++i;
      }
      std::sort(rows.begin(), rows.end());
      std::vector<double> v;
      for (auto& [t, r] : rows) {
        s.rows.push_back(r);
        v.push_back(residuals[static_cast<std::size_t>(r)]);
      }
      s.colour = AnalyseSeriesColour(v);
      series.push_back(std::move(s));
      series_channel.push_back(ch);
    }
    for (int axis = 0; axis < 3; ++axis) {
      if (!d.force_axis[static_cast<std::size_t>(axis)]) continue;
      ResidualSeries s;
      std::vector<double> v;
      for (std::size_t k = 0; k < d.readings.size(); ++k, ++row) {
        if (!force_row_holds[static_cast<std::size_t>(axis)][k]) continue;
        s.rows.push_back(row);
        v.push_back(residuals[static_cast<std::size_t>(row)]);
      }
      s.colour = AnalyseSeriesColour(v);
      series.push_back(std::move(s));
      series_channel.push_back(kKinematicForceChannel + axis);
    }
  }
  std::vector<int> columns(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) columns[static_cast<std::size_t>(i)] = i;
  const ColouredVariances coloured =
      ColouredResidualVariances(jac, p_unscaled, columns, series, s2, std::max(1, options.threads));

  for (int i = 0; i < n; ++i) {
    const std::size_t ui = static_cast<std::size_t>(i);
    res.estimates.push_back(MakeParameterEstimate(
        names[ui], values[ui], std::sqrt(p_unscaled(i, i) * s2), determined[ui], res.usable));
    if (!determined[ui]) {
      res.estimates.back().why_undetermined =
          scale[i] > 0 ? "the information matrix is singular in it" : "no residual depends on it";
      res.undetermined.push_back(names[ui]);
    }
    ColouredSigma c;
    c.name = names[ui];
    c.white = res.estimates.back().sigma;
    c.coloured = determined[ui] && res.usable && std::isfinite(coloured.variance[ui])
                     ? std::sqrt(coloured.variance[ui])
                     : kNaN;
    const int ds = coloured.dominant_series[ui];
    if (ds >= 0) {
      const int ch = series_channel[static_cast<std::size_t>(ds)];
      c.dominant_channel =
          ch >= kKinematicForceChannel
              ? std::string(kAxisName[ch - kKinematicForceChannel]) + " specific force"
              : kFlightChannelSiNames[ch];
      c.dominant_channel_index = ch;
      c.dominant_flight = 0;
    }
    res.coloured_sigmas.push_back(c);
  }
  // The attitude's tangent coordinates are offsets from the end point: 0 +- sigma.

  // The thrust scale's correlations (docs/kinematic.md, "The boost").
  if (const auto at = L.Find(flight.id + " motor thrust scale"); at) {
    int cs = -1;
    for (int c = 0; c < n; ++c)
      if (column_of[static_cast<std::size_t>(c)] == *at) cs = c;
    for (int c = 0; c < n; ++c) {
      const double den = std::sqrt(p_unscaled(c, c) * p_unscaled(cs, cs));
      const double r = cs >= 0 && res.usable && den > 0 ? p_unscaled(c, cs) / den : kNaN;
      res.thrust_scale_correlation.push_back(r);
      const auto [b, i] = column_of[static_cast<std::size_t>(c)];
      if (c != cs && L.kind[b] != BlockKind::kAttitude && std::abs(r) > kThrustScaleDegenerate &&
          (L.kind[b] == BlockKind::kAero || L.kind[b] == BlockKind::kPowerOnCA)) {
        res.degenerate_with_thrust_scale.push_back(names[static_cast<std::size_t>(c)]);
      }
    }
  }

  // The fitted database.
  res.database = start;
  for (std::size_t f = 0; f < res.free.size(); ++f) {
    const std::vector<double>& b = L.blocks[static_cast<std::size_t>(L.aero_first_block) + f];
    ApplyFreeCoefficient(res.free[f], b.data(), &res.database);
    for (std::size_t k = 0; k < b.size(); ++k) res.free[f].initial[k] = b[k];
  }
  model.aero = res.database;

  // The path at the end point, for the trajectory, the residual rows and the range.
  const std::vector<const double*> cptrs(ptrs.begin(), ptrs.end());
  dynamics::VehicleModel<double> start_model = model;
  start_model.aero = start;
  d.model = &start_model;  // Unpack applies the free terms to the start
  const Unpacked<double> u = Unpack<double>(d, cptrs.data());
  d.model = &model;
  std::vector<KinematicPoint<double>> path;
  IntegrateKinematic<double>(d.readings, 0, d.readings.size() - 1, options.mounting, u.errors, u.r0,
                             u.v0, u.eps0, model.gravity.g_m_s2, &path, d.Rail());
  const double s_ref = res.database.reference_area_m2, mass = model.body.properties.mass_kg;
  for (const KinematicPoint<double>& pt : path) {
    KinematicTrajectoryRow row;
    row.t_s = pt.t_s;
    row.r_planet_m = pt.r_planet_m;
    row.v_planet_m_s = pt.v_planet_m_s;
    const dynamics::EulerAngles<double> e = dynamics::EulerFromBodyToPlanet<double>(pt.t_bp);
    row.phi_rad = e.phi_rad;
    row.theta_rad = e.theta_rad;
    row.psi_rad = e.psi_rad;
    const KinematicAir<double> air = AirAtPoint(u.model, model.wind, pt);
    // With a motor: C_A = (s T - m f_x) / (q S) at the burning mass.
    double thrust_n = 0.0, mass_now = mass;
    if (options.motor) {
      Vec3<double> force = air.force_aero_body_n;
      double inv = 1.0 / mass;
      MotorForce(d, u, pt.t_s, air, &force, &inv, &thrust_n);
      mass_now = 1.0 / inv;
    }
    row.altitude_m = -pt.r_planet_m[2];
    row.airspeed_m_s = air.airspeed_m_s;
    row.mach = air.mach;
    row.dynamic_pressure_pa = air.dynamic_pressure_pa;
    row.alpha_total_rad = air.alpha_total_rad;
    const double qs = air.dynamic_pressure_pa * s_ref;
    row.c_a_measured = qs > 0 ? (thrust_n - mass_now * pt.f_body_m_s2[0]) / qs : kNaN;
    row.c_n_measured = qs > 0 ? -mass_now * pt.f_body_m_s2[2] / qs : kNaN;
    row.c_a_model = qs > 0 ? -air.force_aero_body_n[0] / qs : kNaN;
    row.c_n_model = qs > 0 ? -air.force_aero_body_n[2] / qs : kNaN;
    res.trajectory.push_back(row);
    FlownRange& fr = res.flown_range;
    fr.mach_min = std::isnan(fr.mach_min) ? row.mach : std::min(fr.mach_min, row.mach);
    fr.mach_max = std::isnan(fr.mach_max) ? row.mach : std::max(fr.mach_max, row.mach);
    fr.altitude_min_m = std::isnan(fr.altitude_min_m) ? row.altitude_m
                                                      : std::min(fr.altitude_min_m, row.altitude_m);
    fr.altitude_max_m = std::isnan(fr.altitude_max_m) ? row.altitude_m
                                                      : std::max(fr.altitude_max_m, row.altitude_m);
  }

  // Residual rows and statistics per channel.
  {
    int row = 0;
    std::map<int, KinematicChannel> by_channel;
    for (const Measurement& meas : d.measurements) {
      const double normalised = residuals[static_cast<std::size_t>(row++)];
      const double predicted = meas.value + normalised * meas.sigma;
      KinematicChannel& c = by_channel[meas.channel];
      c.channel = meas.channel;
      c.name = kFlightChannelSiNames[meas.channel];
      c.statistics.Add(meas.value - predicted, -normalised, meas.t_s, meas.line, 0);
      res.residuals.push_back(
          {meas.line, meas.t_s, c.name, meas.value, predicted, meas.value - predicted, meas.sigma});
    }
    for (int axis = 0; axis < 3; ++axis) {
      if (!d.force_axis[static_cast<std::size_t>(axis)]) continue;
      KinematicChannel& c = by_channel[kKinematicForceChannel + axis];
      c.channel = kKinematicForceChannel + axis;
      c.name = std::string(kAxisName[axis]) + " specific force";
      for (std::size_t k = 0; k < d.readings.size(); ++k) {
        const double normalised = residuals[static_cast<std::size_t>(row++)];
        if (!force_row_holds[static_cast<std::size_t>(axis)][k]) continue;  // the rail's
        const double sigma = d.force_sigma[static_cast<std::size_t>(axis)][k];
        const double measured =
            d.readings[k].accel_m_s2[d.force_sensor_axis[static_cast<std::size_t>(axis)]];
        const double predicted = measured + normalised * sigma;
        c.statistics.Add(measured - predicted, -normalised, d.readings[k].t_s, d.readings[k].line,
                         0);
        res.residuals.push_back({d.readings[k].line, d.readings[k].t_s, c.name, measured, predicted,
                                 measured - predicted, sigma});
      }
    }
    for (auto& [ch, c] : by_channel) c.statistics.Finish();
    for (std::size_t s = 0; s < series.size(); ++s) {
      KinematicChannel& c = by_channel[series_channel[s]];
      c.verdict.lag1_autocorrelation = series[s].colour.lag1_autocorrelation;
      c.verdict.colour_sigma_ratio =
          std::sqrt(std::max(0.0, series[s].colour.mean_variance_factor));
      c.verdict.lags = series[s].colour.lags;
      c.verdict.coloured = c.verdict.colour_sigma_ratio > kVerdictColourLimit;
      c.verdict.verdict = c.statistics.rms_normalized > kVerdictRmsLimit ? "misfit"
                          : c.verdict.coloured                           ? "coloured"
                                                                         : "ok";
    }
    for (auto& [ch, c] : by_channel) res.channels.push_back(c);
  }

  // Nodes outside the flown range; the verdict.
  for (const FreeCoefficient& f : res.free)
    for (std::size_t k = 0; k < f.terms.size(); ++k) {
      const double mach = FreeTermMach(f, k, res.database);
      if (std::isnan(mach) || std::isnan(res.flown_range.mach_min) ||
          (mach >= res.flown_range.mach_min && mach <= res.flown_range.mach_max))
        continue;
      res.outside_flown_range.push_back(
          {f.Name(k), Format("Mach node %.4g outside the flown range Mach %.3f-%.3f", mach,
                             res.flown_range.mach_min, res.flown_range.mach_max)});
    }
  for (std::size_t f = 0; f < res.free.size(); ++f)
    for (std::size_t k = 0; k < res.free[f].terms.size(); ++k) {
      const std::string name = res.free[f].Name(k);
      const ParameterEstimate* e = FindKinematicEstimate(res, name);
      if (e != nullptr) {
        res.aero.push_back(*e);
      } else {  // held by the case
        ParameterEstimate h =
            MakeParameterEstimate(name, res.free[f].initial[k], kNaN, true, false);
        h.why_undetermined = "held";
        res.aero.push_back(h);
      }
    }
  // The priors: who determined each (the data's share of its information).
  for (const PriorAt& pa : prior_rows) {
    PriorOutcome o;
    o.name = pa.prior.name;
    o.prior_value = pa.prior.value;
    o.prior_sigma = pa.prior.sigma;
    o.value = L.blocks[pa.block][static_cast<std::size_t>(pa.index)];
    o.sigma = kNaN;
    o.sigma_ratio = kNaN;
    for (int c = 0; c < n; ++c)
      if (column_of[static_cast<std::size_t>(c)] == std::make_pair(pa.block, pa.index) &&
          res.usable && determined[static_cast<std::size_t>(c)]) {
        o.sigma = std::sqrt(p_unscaled(c, c) * s2);
        o.sigma_ratio = std::sqrt(p_unscaled(c, c)) / pa.prior.sigma;
        o.determined_by = o.sigma_ratio < kDataDeterminedRatio    ? "data"
                          : o.sigma_ratio > kPriorDeterminedRatio ? "prior"
                                                                  : "data and prior";
        if (o.determined_by == "prior") res.held_by_prior.push_back(o.name);
      }
    res.priors.push_back(o);
  }
  if (res.converged) {
    for (const KinematicChannel& c : res.channels) {
      if (c.statistics.rms_normalized > kVerdictRmsLimit)
        res.warnings.push_back(c.name + ": normalised residual RMS " +
                               Format("%.2f", c.statistics.rms_normalized) +
                               " > 1.5: the model does not fit this channel at its sigma");
      else if (c.verdict.coloured)
        res.warnings.push_back(c.name + ": residuals coloured (lag-1 autocorrelation " +
                               Format("%.2f, the mean's sigma x %.1f)",
                                      c.verdict.lag1_autocorrelation,
                                      c.verdict.colour_sigma_ratio) +
                               ": use the coloured-residual sigmas");
    }
    // A prior the estimate sits far outside: the data contradict what the case says
    // of the parameter (a sensor's stated tolerance, the pad's surveyed position),
    // which is the mark of a wrong minimum or of a prior that is wrong.
    for (const PriorOutcome& o : res.priors) {
      const double z = (o.value - o.prior_value) / o.prior_sigma;
      if (std::abs(z) > kPriorConflictSigmas)
        res.warnings.push_back(o.name + ": " + Format("%.3g", o.value) + ", " +
                               Format("%.1f", std::abs(z)) + " prior sigmas from its prior " +
                               Format("%.3g +- %.3g", o.prior_value, o.prior_sigma) +
                               ": the data contradict the prior (a wrong minimum, or a wrong "
                               "prior)");
    }
    int wide = 0;
    std::string names;
    for (const ColouredSigma& c : res.coloured_sigmas)
      if (std::isfinite(c.coloured) && std::isfinite(c.white) && c.white > 0 &&
          c.coloured > kVerdictColourLimit * c.white) {
        ++wide;
        if (wide <= 4) names += (wide > 1 ? ", " : "") + c.name;
      }
    if (wide > 0)
      res.warnings.push_back(std::to_string(wide) +
                             " parameters' sigmas corrected for coloured residuals exceed 3 times "
                             "the white-noise ones (" +
                             names + (wide > 4 ? ", ..." : "") + ")");
    res.suspect = !res.warnings.empty();
  }

  // The apogee from the window's end, flown as a point mass.
  if (options.predict_apogee) {
    ApogeePrediction& ap = res.apogee;
    ap.from_t_s = path.back().t_s;
    double t_top = kNaN;
    ap.altitude_m = PointMassApogee(model, path.back().r_planet_m, path.back().v_planet_m_s,
                                    ap.from_t_s, &t_top);
    ap.t_s = t_top;
    ap.computed = std::isfinite(ap.altitude_m);
    if (!ap.computed) {
      ap.note = "the vehicle does not climb at the window's end";
    } else if (res.usable) {
      // 1-sigma: the apogee's gradient in the tangent space by central differences of
      // sigma_i / 10 per parameter, through the path and the database.
      Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
      for (int i = 0; i < n; ++i) {
        if (!determined[static_cast<std::size_t>(i)]) continue;
        const double h = 0.1 * std::sqrt(std::max(p_unscaled(i, i) * s2, 0.0));
        if (!(h > 0)) continue;
        double apo[2];
        for (int side = 0; side < 2; ++side) {
          std::vector<std::vector<double>> blocks = L.blocks;
          const auto [b, local] = column_of[static_cast<std::size_t>(i)];
          const double step = side == 0 ? h : -h;
          if (b == 1) {
            double delta[3] = {0, 0, 0};
            delta[local] = step;
            std::vector<double> moved(4);
            ceres::EigenQuaternionManifold().Plus(L.blocks[1].data(), delta, moved.data());
            blocks[1] = moved;
          } else {
            blocks[b][static_cast<std::size_t>(local)] += step;
          }
          std::vector<const double*> bp;
          for (auto& v : blocks) bp.push_back(v.data());
          d.model = &start_model;
          const Unpacked<double> up = Unpack<double>(d, bp.data());
          d.model = &model;
          std::vector<KinematicPoint<double>> moved_path;
          IntegrateKinematic<double>(d.readings, 0, d.readings.size() - 1, options.mounting,
                                     up.errors, up.r0, up.v0, up.eps0, model.gravity.g_m_s2,
                                     &moved_path, d.Rail());
          double t_unused = 0;
          apo[side] =
              PointMassApogee(up.model, moved_path.back().r_planet_m,
                              moved_path.back().v_planet_m_s, moved_path.back().t_s, &t_unused);
        }
        g[i] = (apo[0] - apo[1]) / (2 * h);
      }
      const Eigen::MatrixXd cov = p_unscaled * s2;
      ap.altitude_sigma_m = std::sqrt(std::max(0.0, g.dot(cov * g)));
      ap.note =
          "point mass from the window's end: C_A of the fitted database at zero yaw along "
          "the airspeed, gravity, the case's wind; 1-sigma from the white-noise covariance";
    }
  }
  res.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return res;
}

std::string KinematicResult::FullReport() const {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "kinematic reconstruction: %s (%s), %d iterations, %.2f s\n",
                converged ? (suspect ? "converged, SUSPECT" : "converged") : "NOT converged",
                termination.c_str(), iterations, wall_time_s);
  out += line;
  std::snprintf(
      line, sizeof line,
      "  chi-square %.6g over %d rows, %d parameters (%d dof), reduced %.4g; start from %s\n",
      chi_square, measurements, parameters, dof, reduced_chi_square, start_from.c_str());
  out += line;
  if (rail.on_rail) {
    std::snprintf(line, sizeof line,
                  "  on the %.2f m rail: lift-off %.3f s (from the log), rail exit %.3f s at "
                  "%.2f m/s\n",
                  rail.length_m, rail.liftoff_s, rail.exit_s, rail.exit_speed_m_s);
    out += line;
  }
  std::snprintf(line, sizeof line, "  flown Mach %.3f-%.3f, altitude %.1f-%.1f m\n",
                flown_range.mach_min, flown_range.mach_max, flown_range.altitude_min_m,
                flown_range.altitude_max_m);
  out += line;
  out += "  channel                      rows   RMS/sigma  lag-1   verdict\n";
  for (const KinematicChannel& c : channels) {
    std::snprintf(line, sizeof line, "  %-26s %6d %10.3f %7.3f   %s\n", c.name.c_str(),
                  c.statistics.count, c.statistics.rms_normalized, c.verdict.lag1_autocorrelation,
                  c.verdict.verdict.c_str());
    out += line;
  }
  out += "  parameter                                   value         1-sigma   coloured 1-sigma\n";
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    const ParameterEstimate& e = estimates[i];
    std::string outside;
    for (const OutsideFlownRange& o : outside_flown_range)
      if (o.name == e.name) outside = o.reason;
    if (!e.determined) {
      std::snprintf(line, sizeof line, "  %-40s  undetermined (%s)\n", e.name.c_str(),
                    e.why_undetermined.c_str());
    } else if (!outside.empty()) {
      std::snprintf(line, sizeof line, "  %-40s  not reported: %s\n", e.name.c_str(),
                    outside.c_str());
    } else {
      std::snprintf(line, sizeof line, "  %-40s %13.6g %13.4g %13.4g%s\n", e.name.c_str(), e.value,
                    e.sigma, coloured_sigmas[i].coloured,
                    e.poorly_determined ? "  poorly determined" : "");
    }
    out += line;
  }
  for (std::size_t i = 0; i < thrust_scale_correlation.size() && i < estimates.size(); ++i)
    if (estimates[i].name.rfind("C_", 0) == 0 ||
        estimates[i].name.find("power-on") != std::string::npos) {
      std::snprintf(line, sizeof line, "  correlation with the thrust scale: %-28s %+.3f%s\n",
                    estimates[i].name.c_str(), thrust_scale_correlation[i],
                    std::abs(thrust_scale_correlation[i]) > kThrustScaleDegenerate
                        ? "  not determined beyond it"
                        : "");
      out += line;
    }
  for (const std::string& h : held) out += "  held: " + h + "\n";
  for (const PriorOutcome& p : priors) {
    std::snprintf(line, sizeof line,
                  "  prior: %-34s %g +- %g -> %g +- %g (posterior/prior %.2f: %s)\n",
                  p.name.c_str(), p.prior_value, p.prior_sigma, p.value, p.sigma, p.sigma_ratio,
                  p.determined_by.empty() ? "no covariance" : p.determined_by.c_str());
    out += line;
  }
  if (apogee.computed) {
    std::snprintf(line, sizeof line, "  apogee predicted from %.2f s: %.1f m +- %.1f m at %.2f s\n",
                  apogee.from_t_s, apogee.altitude_m, apogee.altitude_sigma_m, apogee.t_s);
    out += line;
  }
  for (const std::string& c : channels_not_read)
    out += "  note: " + c + " is in the data but not read by the kinematic mode\n";
  for (const std::string& w : warnings) out += "  WARNING: " + w + "\n";
  return out;
}

}  // namespace aerofit::estimation

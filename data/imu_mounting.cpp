#include "aerofit/data/imu_mounting.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data {
namespace {

constexpr const char* kBodyAxis[3] = {"x", "y", "z"};
// A quaternion typed to 6 or 7 digits (0.7071068) is unit to about 1e-7.
constexpr double kUnitTolerance = 1e-6;

}  // namespace

std::string BodyFromSensorAxes(const std::array<std::string, 3>& axes,
                               Eigen::Matrix3d* body_from_sensor, int* bad) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  int used_by[3] = {-1, -1, -1};  // which body axis took each sensor axis
  for (int i = 0; i < 3; ++i) {
    *bad = i;
    std::string a = axes[i];
    double sign = 1.0;
    if (!a.empty() && (a[0] == '+' || a[0] == '-')) {
      sign = a[0] == '-' ? -1.0 : 1.0;
      a.erase(0, 1);
    }
    if (a != "X" && a != "Y" && a != "Z")
      return "unknown sensor axis '" + axes[i] +
             "': use X, Y or Z (upper case), with an optional sign (-Y)";
    const int k = a[0] - 'X';
    if (used_by[k] >= 0)
      return "sensor axis " + a + " is named for body " + kBodyAxis[used_by[k]] + " and " +
             kBodyAxis[i] + ": each of X, Y, Z must be used once";
    used_by[k] = i;
    m(i, k) = sign;
  }
  *bad = -1;
  if (m.determinant() < 0.0)
    return "{x: " + axes[0] + ", y: " + axes[1] + ", z: " + axes[2] +
           "} is a reflection (det -1), not a rotation: change the sign of one axis";
  *bad = 0;
  *body_from_sensor = m;
  return "";
}

std::string BodyFromSensorQuaternion(const std::array<double, 4>& q,
                                     Eigen::Matrix3d* body_from_sensor) {
  for (double c : q)
    if (!std::isfinite(c)) return "must be finite";
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(std::abs(norm - 1.0) <= kUnitTolerance))
    return "is not a unit quaternion (norm " + FormatG(norm, 9) +
           "; w^2 + x^2 + y^2 + z^2 must be 1 to 1e-6)";
  *body_from_sensor = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  return "";
}

namespace {

ImuTimeOffsetSpec ReadTimeOffset(const YamlMap& m) {
  m.CheckKeys({"free", "initial_s", "held_s"});
  ImuTimeOffsetSpec t;
  t.free = m.Bool("free", false);
  if (t.free && m.Has("held_s"))
    m.Fail("held_s", "a free time offset is not held: give initial_s (default 0) or free: false");
  if (!t.free && m.Has("initial_s"))
    m.Fail("initial_s", "a held time offset has no initial value: give held_s, or free: true");
  t.value_s = t.free ? m.NumberOr("initial_s", 0.0) : m.NumberOr("held_s", 0.0);
  return t;
}

}  // namespace

ImuSpec ReadImuSpec(const YamlMap& root, const Eigen::Vector3d& r_cm_m) {
  ImuSpec s;
  const std::optional<YamlMap> imu = root.OptionalMap("imu");
  if (!imu) return s;
  s.given = true;
  s.line = imu->line();
  imu->CheckKeys(
      {"axes", "quaternion", "position_m", "scale_factors", "time_offset", "misalignment"});
  if (imu->Has("axes") && imu->Has("quaternion"))
    imu->Fail("quaternion", "give the mounting as axes or as a quaternion, not both");
  if (imu->Has("axes")) {
    const YamlMap axes = imu->Map("axes");
    axes.CheckKeys({"x", "y", "z"});
    std::array<std::string, 3> names;
    for (int i = 0; i < 3; ++i) {
      if (!axes.Has(kBodyAxis[i]))
        axes.Fail(kBodyAxis[i], "missing: the map names the sensor axis of each of x, y, z");
      names[i] = axes.String(kBodyAxis[i]);
    }
    int bad = -1;
    const std::string why = BodyFromSensorAxes(names, &s.body_from_sensor, &bad);
    if (!why.empty()) {
      if (bad >= 0) axes.Fail(kBodyAxis[bad], why);
      imu->Fail("axes", why);
    }
  }
  if (imu->Has("quaternion")) {
    const YamlMap q = imu->Map("quaternion");
    q.CheckKeys({"w", "x", "y", "z"});
    const std::array<double, 4> wxyz = {q.Number("w"), q.Number("x"), q.Number("y"), q.Number("z")};
    const std::string why = BodyFromSensorQuaternion(wxyz, &s.body_from_sensor);
    if (!why.empty()) imu->Fail("quaternion", why);
  }
  if (imu->Has("position_m")) {
    const YamlMap p = imu->Map("position_m");
    p.CheckKeys({"xi_m", "eta_m", "zeta_m"});
    s.position_given = true;
    s.position_m = {p.Number("xi_m"), p.Number("eta_m"), p.Number("zeta_m")};
    s.lever_arm_body_m = s.position_m - r_cm_m;
  }
  if (const std::optional<YamlMap> sf = imu->OptionalMap("scale_factors")) {
    sf->CheckKeys({"gyro", "accelerometer"});
    s.gyro_scale = sf->Bool("gyro", false);
    s.accel_scale = sf->Bool("accelerometer", false);
  }
  if (const std::optional<YamlMap> m = imu->OptionalMap("misalignment")) {
    m->CheckKeys({"free"});
    s.misalignment_free = m->Bool("free", false);
    s.misalignment_line = imu->KeyLine("misalignment");
  }
  if (const std::optional<YamlMap> t = imu->OptionalMap("time_offset")) {
    t->CheckKeys({"gyro", "accelerometer"});
    if (const std::optional<YamlMap> g = t->OptionalMap("gyro"))
      s.gyro_time_offset = ReadTimeOffset(*g);
    if (const std::optional<YamlMap> a = t->OptionalMap("accelerometer"))
      s.accel_time_offset = ReadTimeOffset(*a);
  }
  return s;
}

}  // namespace aerofit::data

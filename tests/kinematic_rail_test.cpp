// The launch rail in the kinematic path (estimation/flight/kinematic_model.hpp,
// KinematicRail) against the closed form of constant thrust along a rail: from rest
// at t_i with the along-rail acceleration a = T/m - g sin(elevation), the travel is
// a (t - t_i)^2 / 2, so the rail of length L is left at t_i + sqrt(2 L / a) with the
// speed sqrt(2 a L). The readings are what an IMU on the rail reads: the specific
// force a u - g_P in body axes (the rail's reaction, normal to it, included), with a
// lateral accelerometer bias and a shock on the pad that the rail must not let move
// the body.
#include <gtest/gtest.h>

#include <cmath>

#include "aerofit/dynamics/rotation.hpp"
#include "estimation/flight/kinematic_model.hpp"

namespace aerofit::estimation {
namespace kinematic_rail_test {

constexpr double kG = 9.80665, kDeg = M_PI / 180;

struct RailCase {
  double elevation = 80 * kDeg, heading = 30 * kDeg, length_m = 6.0;
  double t_ignition_s = 1.0, thrust_accel_m_s2 = 60.0;  // T/m along the body x
  double h_s = 0.0025;                                  // a 400 Hz IMU
  Eigen::Matrix3d t_bp;
  Eigen::Vector3d u;
  RailCase() {
    t_bp = dynamics::BodyToPlanetFromEuler<double>(heading, elevation, 0.0);
    u = t_bp.col(0);
  }
  double along_m_s2() const { return thrust_accel_m_s2 - kG * std::sin(elevation); }
  std::vector<KinematicImuReading> Readings(double lateral_bias, bool shock) const {
    std::vector<KinematicImuReading> out;
    for (int k = 0; k <= 1200; ++k) {
      KinematicImuReading r;
      r.t_s = k * h_s;
      const double a = r.t_s >= t_ignition_s ? along_m_s2() : 0.0;
      r.accel_m_s2 = t_bp.transpose() * (a * u - Eigen::Vector3d(0, 0, kG));
      r.accel_m_s2[1] += lateral_bias;
      if (shock && k == 200) r.accel_m_s2[0] += 18.8;  // a knock on the pad
      out.push_back(r);
    }
    return out;
  }
};

std::vector<KinematicPoint<double>> Fly(const RailCase& c,
                                        const std::vector<KinematicImuReading>& readings,
                                        const KinematicRail* rail) {
  std::vector<KinematicPoint<double>> path;
  const Vec4<double> eps0 = dynamics::QuaternionFromBodyToPlanet<double>(c.t_bp);
  IntegrateKinematic<double>(readings, 0, readings.size() - 1, KinematicMounting{},
                             KinematicImuErrors<double>{}, Vec3<double>::Zero(),
                             Vec3<double>::Zero(), eps0, kG, &path, rail);
  return path;
}

TEST(KinematicRail, LeavesAtTheClosedFormsTimeAndSpeed) {
  const RailCase c;
  const auto readings = c.Readings(0.3, true);
  const KinematicRail rail{c.t_ignition_s, c.length_m};
  const auto path = Fly(c, readings, &rail);
  const double a = c.along_m_s2();
  const double t_exit = c.t_ignition_s + std::sqrt(2 * c.length_m / a);
  const double v_exit = std::sqrt(2 * a * c.length_m);
  std::size_t exit = 0;
  while (exit < path.size() && path[exit].rail != RailPhase::kFree) ++exit;
  ASSERT_LT(exit, path.size());
  // The first reading at or past the exit; the trapezoid and the cubic are exact for
  // a constant acceleration, but the step at ignition takes the thrust as rising
  // over it (half a step's speed, a h / 2, and a quarter step in time).
  EXPECT_GE(path[exit].t_s, t_exit - c.h_s);
  EXPECT_LE(path[exit].t_s, t_exit + c.h_s);
  const double v_at = a * (path[exit].t_s - c.t_ignition_s);
  EXPECT_NEAR(path[exit].v_planet_m_s.norm(), v_at, a * c.h_s) << v_exit;
  for (const auto& p : path) {
    if (p.rail == RailPhase::kFree) break;
    // On the rail: along its line, the velocity along it; at rest before ignition
    // however the bias and the shock read.
    const Eigen::Vector3d off = p.r_planet_m - p.r_planet_m.dot(c.u) * c.u;
    EXPECT_LT(off.norm(), 1e-12) << p.t_s;
    EXPECT_LT((p.v_planet_m_s - p.v_planet_m_s.dot(c.u) * c.u).norm(), 1e-12) << p.t_s;
    if (p.t_s < c.t_ignition_s) {
      EXPECT_EQ(p.rail, RailPhase::kAtRest);
      EXPECT_EQ(p.r_planet_m.norm(), 0.0) << p.t_s;
    }
  }
  // The travel at the exit reading: a (t - t_i)^2 / 2 less the ignition step's share.
  const double s_exit = path[exit].r_planet_m.dot(c.u);
  const double tau = path[exit].t_s - c.t_ignition_s;
  EXPECT_NEAR(s_exit, 0.5 * a * tau * tau, a * c.h_s * tau);
  EXPECT_GE(s_exit, c.length_m);

  // After the exit the path is free: the lateral bias moves it off the rail's line.
  const auto& last = path.back();
  EXPECT_GT((last.r_planet_m - last.r_planet_m.dot(c.u) * c.u).norm(), 1e-3);
}

TEST(KinematicRail, WithoutTheRailTheSameReadingsDrift) {
  // The constraint's point: integrated freely, the pad's second of lateral bias and
  // its shock move the body before it has lifted off.
  const RailCase c;
  const auto readings = c.Readings(0.3, true);
  const auto path = Fly(c, readings, nullptr);
  const auto at_ignition = path[static_cast<std::size_t>(c.t_ignition_s / c.h_s) - 1];
  EXPECT_GT(at_ignition.r_planet_m.norm(), 0.1);  // 0.3 m/s^2 over 1 s: 0.15 m
}

TEST(KinematicRail, TheStopHoldsWhileThrustIsBelowWeight) {
  // Lift-off detected early (thrust still below the weight's share along the rail):
  // the body stays at the stop until the thrust exceeds it, never slides back.
  RailCase c;
  c.thrust_accel_m_s2 = 5.0;  // less than g sin(80 deg): it never moves
  const auto readings = c.Readings(0.0, false);
  const KinematicRail rail{c.t_ignition_s, c.length_m};
  const auto path = Fly(c, readings, &rail);
  for (const auto& p : path) {
    EXPECT_NE(p.rail, RailPhase::kFree);
    EXPECT_EQ(p.v_planet_m_s.norm(), 0.0) << p.t_s;
    EXPECT_EQ(p.r_planet_m.norm(), 0.0) << p.t_s;
  }
}

}  // namespace kinematic_rail_test
}  // namespace aerofit::estimation

namespace aerofit::estimation {
namespace kinematic_rail_test {

// Issue 23, item 2: the propellant's place over the burn. Two tanks draining at their
// flows (Hedy's: LOX 0.56 kg/s, ethanol 0.45 kg/s; positions stated): the mass left
// and its centre by hand, and the burned fraction the force rows use agrees.
TEST(KinematicMotorPlace, TanksDrainAtTheirFlowsAndMoveTheCentreOfMass) {
  KinematicMotor m;
  m.time_s = {0.0, 0.5, 8.5, 9.0};
  m.thrust_n = {0.0, 1500.0, 1200.0, 0.0};
  m.propellant_mass_kg = 4.5 + 3.6;
  m.constant_flow = true;
  m.tanks = {{1.2, 4.5, 0.56}, {2.0, 3.6, 0.45}};
  m.Prepare();
  for (double tau : {0.0, 2.0, 6.0, 7.9, 8.2, 8.9}) {
    const double lox = std::max(0.0, 4.5 - 0.56 * tau), eth = std::max(0.0, 3.6 - 0.45 * tau);
    double left = 0, x = 0;
    m.PropellantAt(tau, &left, &x);
    EXPECT_NEAR(left, lox + eth, 1e-12) << tau;
    if (lox + eth > 0) {
      EXPECT_NEAR(x, (1.2 * lox + 2.0 * eth) / (lox + eth), 1e-12) << tau;
    }
    double thrust = 0, burned = 0;
    m.At(tau, &thrust, &burned);
    if (tau > 0 && tau < 9.0) {
      EXPECT_NEAR(burned, 1 - (lox + eth) / 8.1, 1e-12) << tau;
    }
  }
}

// The lever arm that moves with the centre of mass: a sensor off the centre reads
// omega x (omega x r) beyond the centre's specific force (omega constant: no omega'
// term); with the arm per reading the corrected force is the centre's again.
TEST(KinematicMotorPlace, TheLeverArmPerReadingIsTakenOut) {
  const Eigen::Vector3d w(6.0, 0.4, -0.2), f_cm(55.0, 0.3, -0.1);
  KinematicMounting mount;
  std::vector<KinematicImuReading> readings;
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d r(0.30 - 0.004 * k, 0.01, 0.0);  // the centre moving aft
    mount.lever_arm_by_reading.push_back(r);
    KinematicImuReading in;
    in.t_s = 0.01 * k;
    in.gyro_rad_s = w;
    in.accel_m_s2 = f_cm + w.cross(w.cross(r));
    readings.push_back(in);
  }
  std::vector<Vec3<double>> omega, f, lever;
  CorrectedImu<double>(readings, 0, readings.size() - 1, mount, KinematicImuErrors<double>{},
                       &omega, &f, &lever);
  for (std::size_t k = 0; k < f.size(); ++k) EXPECT_LT((f[k] - f_cm).norm(), 1e-12) << k;
  // The fixed arm of the first reading would leave the centre's motion in the force.
  mount.lever_arm_body_m = mount.lever_arm_by_reading.front();
  mount.lever_arm_by_reading.clear();
  CorrectedImu<double>(readings, 0, readings.size() - 1, mount, KinematicImuErrors<double>{},
                       &omega, &f, &lever);
  EXPECT_GT((f.back() - f_cm).norm(), 0.5);
}

}  // namespace kinematic_rail_test
}  // namespace aerofit::estimation

// The kinematic mode (aerofit/estimation/flight/kinematic_fit.hpp, docs/kinematic.md) against
// synthetic flights made apart from it (tests/imu_flight_data.hpp: the 6-DOF truth
// by Dormand-Prince at rtol 1e-12, the accelerometer from differences of the
// sensor point's velocity, exact time shifts): the IMU's biases, scale factors and
// time offset and the axial force's Mach nodes recovered within 3 sigma, and its
// C_A against the 6-DOF reconstruction's on the same data.
#include "aerofit/estimation/flight/kinematic_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "aerofit/estimation/flight/flight_fit.hpp"
#include "tests/imu_flight_data.hpp"

namespace aerofit {
namespace kinematic_fit_test {

using estimation::CurveId;
using estimation::FreeCoefficient;

constexpr double kInf = std::numeric_limits<double>::infinity();

FreeCoefficient AxialNodes(const dynamics::AeroDatabase<double>& truth,
                           const std::vector<int>& nodes, double factor) {
  FreeCoefficient f{CurveId::kCAT, nodes, {}, {}, {}};
  for (int k : nodes) {
    f.initial.push_back(estimation::CurveOf(truth, CurveId::kCAT).values[k] * factor);
    f.lower.push_back(-kInf);
    f.upper.push_back(kInf);
  }
  return f;
}

testing::MountedImu HedyLikeImu() {
  testing::MountedImu imu;
  imu.body_from_sensor << 0, -1, 0,  //
      1, 0, 0,                       //
      0, 0, 1;
  imu.lever_arm_body_m = Eigen::Vector3d(0.35, 0.04, -0.05);
  return imu;
}

void ExpectWithin(const estimation::KinematicResult& r, const std::string& name, double truth) {
  const estimation::ParameterEstimate* e = estimation::FindKinematicEstimate(r, name);
  ASSERT_NE(e, nullptr) << name;
  std::printf("  %-34s %12.6g +- %-10.3g truth %-11.6g (%+.2f sigma)\n", name.c_str(), e->value,
              e->sigma, truth, (e->value - truth) / e->sigma);
  ASSERT_TRUE(e->determined) << name;
  ASSERT_TRUE(std::isfinite(e->sigma) && e->sigma > 0) << name;
  EXPECT_LT(std::abs(e->value - truth), 3 * e->sigma) << name;
}

// The capsule's entry (Mach 3.2 to 1.9, 20 s, 50 Hz IMU, 1 Hz positions of 5 m),
// the IMU mounted as Hedy's with a lever arm (held, known), gyro and accelerometer
// biases, accelerometer scale factors of 1-2 % and a 4 ms time offset, the force rows
// on all three axes (C_N_T held at the truth): each of the 13 IMU parameters and the
// 3 axial nodes inside the flight within 3 sigma, from the truth's first state with
// the nodes 20 % off. Over the seeds 3 to 7 the 80 estimates' z-scores spread as a
// unit normal (largest 2.67). Gyro scale factors are not freed: through the path
// alone a 2 % error of a 0.05 rad/s coning rate is a 1 mrad/s bias, and they came out
// 9 sigma off with the accelerometer's, the roll axis's undetermined. The force rows
// are the sensor's own readings, (1 + s) F/m + b: as rows of the corrected force,
// (f - b)/(1 + s) - F/m, a larger s shrank every row's noise and the scale factors
// came out 3-4 sigma high on every seed.
TEST(KinematicFit, RecoversImuErrorsAndAxialForceWithinThreeSigma) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(3);
  testing::FlightSpec spec;
  testing::MountedImu mounted = HedyLikeImu();
  mounted.accel_scale = Eigen::Vector3d(-0.01, 0.02, 0.015);
  mounted.gyro_time_offset_s = mounted.accel_time_offset_s = 0.004;
  const auto flight = testing::MakeMountedImuFlight(truth, spec, mounted, &rng);
  estimation::KinematicOptions o;
  o.mounting.body_from_sensor = mounted.body_from_sensor;
  o.mounting.lever_arm_body_m = mounted.lever_arm_body_m;
  o.gyro_bias = o.accel_bias = o.accel_scale = o.time_offset_free = true;
  o.normal_force_rows = true;
  o.has_initial_guess = true;
  o.initial_guess = testing::EntryState();
  o.progress = std::getenv("AEROFIT_PROGRESS") != nullptr;
  const std::vector<FreeCoefficient> free = {AxialNodes(truth.aero, {4, 5, 6, 7}, 1.2)};
  const auto r = estimation::ReconstructKinematic(flight, truth.aero, free, o);
  std::printf("%s", r.FullReport().c_str());
  ASSERT_TRUE(r.converged) << r.termination;
  EXPECT_NEAR(r.reduced_chi_square, 1.0, 0.15);
  for (int a = 0; a < 3; ++a) {
    ExpectWithin(r, std::string("flight gyro bias ") + "pqr"[a] + "_rad_s",
                 spec.gyro_bias_rad_s[a]);
    ExpectWithin(r, std::string("flight accel bias ") + "xyz"[a] + "_m_s2",
                 spec.accel_bias_m_s2[a]);
    ExpectWithin(r, std::string("flight accel scale ") + "xyz"[a], mounted.accel_scale[a]);
  }
  ExpectWithin(r, "flight IMU time offset_s", mounted.accel_time_offset_s);
  const auto& ca = estimation::CurveOf(truth.aero, CurveId::kCAT).values;
  for (int k = 0; k < 4; ++k) {
    const std::string name = free[0].Name(static_cast<std::size_t>(k));
    bool outside = false;
    for (const auto& o2 : r.outside_flown_range) outside = outside || o2.name == name;
    if (outside) continue;  // Mach 3.6 is beyond the flight: reported as such
    ExpectWithin(r, name, ca[static_cast<std::size_t>(4 + k)]);
  }
  // The node beyond the flown range (Mach 3.6 > 3.24) is said to be so.
  bool said = false;
  for (const auto& o2 : r.outside_flown_range) said = said || o2.name == free[0].Name(3);
  EXPECT_TRUE(said);
}

// The same flight (ideal IMU at the centre of mass in body axes, biases only) by
// both modes: the kinematic C_A nodes agree with the 6-DOF reconstruction's within
// twice their combined 1-sigma (a 95 % band were they independent; they read the
// same data, so their difference is, if anything, smaller: here 0.4-1.2 of it, the
// kinematic sigma 4-10 times the 6-DOF one, which also has the gyros and a moment
// model), and the biases within 3 sigma of the truth.
TEST(KinematicFit, AxialForceAgreesWithTheSixDofReconstruction) {
  const auto truth = testing::EntryCapsule();
  std::mt19937 rng(1);
  testing::FlightSpec spec;
  const auto flight = testing::MakeFlight(truth, spec, &rng);
  const std::vector<FreeCoefficient> free = {AxialNodes(truth.aero, {4, 5, 6}, 1.2)};
  estimation::ReconstructOptions six;
  six.segments = 4;
  six.gyro_bias = six.accel_bias = true;
  six.tie_yaw_to_pitch = true;
  const auto r6 = estimation::Reconstruct({flight}, truth.aero, free, six);
  ASSERT_TRUE(r6.converged) << r6.termination;
  estimation::KinematicOptions o;
  o.gyro_bias = o.accel_bias = true;
  o.normal_force_rows = true;
  o.has_initial_guess = true;
  o.initial_guess = testing::EntryState();
  const auto rk = estimation::ReconstructKinematic(flight, truth.aero, free, o);
  std::printf("%s", rk.FullReport().c_str());
  ASSERT_TRUE(rk.converged) << rk.termination;
  for (int a = 0; a < 3; ++a) {
    ExpectWithin(rk, std::string("flight gyro bias ") + "pqr"[a] + "_rad_s",
                 spec.gyro_bias_rad_s[a]);
    ExpectWithin(rk, std::string("flight accel bias ") + "xyz"[a] + "_m_s2",
                 spec.accel_bias_m_s2[a]);
  }
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& a = r6.aero[k];
    const auto& b = rk.aero[k];
    ASSERT_TRUE(a.determined && b.determined) << a.name;
    const double combined = std::hypot(a.sigma, b.sigma);
    std::printf("  %-18s 6-DOF %.6f +- %.2g   kinematic %.6f +- %.2g   (%.2f combined sigma)\n",
                a.name.c_str(), a.value, a.sigma, b.value, b.sigma, (b.value - a.value) / combined);
    EXPECT_LT(std::abs(a.value - b.value), 2 * combined) << a.name;
  }
}

}  // namespace kinematic_fit_test
}  // namespace aerofit

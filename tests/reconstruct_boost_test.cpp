// The 6-DOF reconstruction through a boost (the motor in the forward model,
// aerofit/dynamics/motor.hpp): a sounding rocket leaves the rail 0.4 s after ignition, burns
// to 2.7 s with its centre of mass moving forward 0.12 m, and coasts to 7 s. Its
// IMU data are made by a separate path (tests/flight_data.hpp: Dormand-Prince at
// rtol 1e-12, the specific force from central differences of the velocity, which
// carries the thrust over the burning mass without the estimator's measurement
// model). Free: C_A_T at three Mach nodes, the gyro and accelerometer biases; the
// motor held at the truth, as the 6-DOF mode flies it. The truth comes back within
// 3 sigma; without the motor the same data cannot be fitted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "aerofit/estimation/flight/flight_fit.hpp"
#include "tests/flight_data.hpp"

namespace aerofit {
namespace reconstruct_boost_test {

constexpr double kInf = std::numeric_limits<double>::infinity();

// 20 kg at burnout, 6 kg of grain 0.5 m behind the burnout centre; D = 0.15 m, the
// centre of pressure 0.3 m behind the burnout centre (2 calibres), 0.185 m behind the
// centre of mass at ignition.
dynamics::VehicleModel<double> SoundingRocket() {
  using dynamics::Curve;
  using dynamics::CurveArgument;
  dynamics::VehicleModel<double> m;
  dynamics::MassProperties p;
  p.mass_kg = 20.0;
  p.ixx_kg_m2 = 0.06;
  p.iyy_kg_m2 = p.izz_kg_m2 = 6.0;
  m.body = dynamics::RigidBody(p);
  m.r_cm_m = Eigen::Vector3d(-1.0, 0, 0);  // O at the nose
  m.gravity = dynamics::Gravity::Earth();
  m.atmosphere = dynamics::Atmosphere::Us1976();
  auto& a = m.aero;
  a.reference_length_m = a.roll_length_m = a.pitch_length_m = a.yaw_length_m = 0.15;
  a.reference_area_m2 = M_PI / 4.0 * 0.15 * 0.15;
  a.static_model = dynamics::StaticModel::kAxisymmetric;
  a.c_a_t = Curve<double>::Table(CurveArgument::kMach, {0.05, 0.2, 0.35, 0.5, 0.65},
                                 {0.50, 0.46, 0.44, 0.45, 0.48});
  a.c_n_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.0, 10.0});
  // About O: the normal force at 1.3 m behind the nose, -(1.3 / D) C_N.
  a.c_m0_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.0, -10.0 * 1.3 / 0.15});
  a.c_lp = Curve<double>::Constant(-2.0);
  a.c_m_q_plus_alpha_dot = Curve<double>::Constant(-150.0);
  a.c_n_r_minus_beta_dot = a.c_m_q_plus_alpha_dot;
  auto motor = std::make_shared<dynamics::Motor>();
  motor->time_s = {0.0, 0.05, 2.5, 2.7};
  motor->thrust_n = {0.0, 1500.0, 1300.0, 0.0};
  motor->propellant_mass_kg = 6.0;
  motor->grain_x_m = -1.5;
  motor->propellant_iyy_full_kg_m2 = 0.4;
  motor->propellant_ixx_full_kg_m2 = 0.02;
  motor->nozzle_x_m = -2.0;
  motor->misalignment_pitch_rad = 0.1 * M_PI / 180;
  motor->Prepare();
  m.motor = motor;
  return m;
}

// Off the rail at 0.4 s: 25 m/s along body x, 80 deg up, a little angle of attack
// and rate.
dynamics::QuaternionState<double> RailExit() {
  const double d = M_PI / 180;
  auto x = testing::InitialState(25.0, 0.2, 0.5, 0.5, 0.02, -0.01, 30.0 * d, 80.0 * d, 0.0);
  x[0] = x[1] = 0.0;
  x[2] = -3.0;
  return x;
}

estimation::ReconstructOptions Options() {
  estimation::ReconstructOptions o;
  o.segments = 4;
  o.gyro_bias = o.accel_bias = true;
  o.tie_yaw_to_pitch = true;
  o.progress = std::getenv("AEROFIT_PROGRESS") != nullptr;
  return o;
}

estimation::FlightMeasurements Boost(const dynamics::VehicleModel<double>& truth) {
  std::mt19937 rng(7);
  testing::FlightSpec spec;
  spec.start = RailExit();
  spec.t0_s = 0.4;
  spec.duration_s = 6.6;
  spec.imu_rate_hz = 50.0;
  spec.position_rate_hz = 2.0;
  spec.position_noise_m = 3.0;
  spec.accel_noise_m_s2 = 0.05;
  return testing::MakeFlight(truth, spec, &rng);
}

std::vector<estimation::FreeCoefficient> FreeCa(const dynamics::AeroDatabase<double>& truth,
                                                double factor) {
  estimation::FreeCoefficient f{estimation::CurveId::kCAT, {1, 2, 3}, {}, {}, {}};
  for (int k : f.terms) {
    f.initial.push_back(truth.c_a_t.values[k] * factor);
    f.lower.push_back(-kInf);
    f.upper.push_back(kInf);
  }
  return {f};
}

TEST(ReconstructBoost, BurningRocketsDragAndBiasesComeBackWithinThreeSigma) {
  const auto truth = SoundingRocket();
  const auto flight = Boost(truth);
  // The burn is in the data: the speed at burnout.
  const auto free = FreeCa(truth.aero, 1.2);
  const auto r = estimation::Reconstruct({flight}, truth.aero, free, Options());
  ASSERT_TRUE(r.converged) << r.termination;
  EXPECT_NEAR(r.reduced_chi_square, 1.0, 0.15);
  for (std::size_t k = 0; k < free[0].terms.size(); ++k) {
    const double t = truth.aero.c_a_t.values[free[0].terms[k]];
    const auto& e = r.aero[k];
    ASSERT_TRUE(e.determined) << e.name;
    std::printf("%s: %.4f +- %.4f (truth %.4f)\n", e.name.c_str(), e.value, e.sigma, t);
    EXPECT_LT(std::abs(e.value - t), 3 * e.sigma) << e.name << " " << e.value << " +- " << e.sigma;
    EXPECT_LT(e.sigma, 0.02) << e.name;  // the data do say it
  }
  const testing::FlightSpec spec;
  const auto& fe = r.flights[0];
  for (int a = 0; a < 3; ++a)
    EXPECT_LT(std::abs(fe.accel_bias_m_s2[a] - spec.accel_bias_m_s2[a]), 3 * fe.accel_bias_sigma[a])
        << a;
  // The best-estimate trajectory reaches the burnout speed the truth flew.
  dynamics::SimulationSettings ss;
  ss.relative_tolerance = 1e-11;
  ss.absolute_tolerance = 1e-11;
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;
  plan.times_s = {2.7};
  plan.t_end_s = 2.7;
  const auto burnout = dynamics::Simulate(truth, 0.4, RailExit(), plan, ss);
  ASSERT_TRUE(burnout.ok());
  const double v_burnout = burnout.samples.front().x.segment<3>(3).norm();
  EXPECT_GT(v_burnout, 120.0);  // the boost is the flight: 25 m/s to 134 m/s
  int at_burnout = 0;
  for (const auto& pt : r.trajectories[0]) {
    if (std::abs(pt.t_s - 2.7) > 1e-9) continue;
    ++at_burnout;
    EXPECT_LT(std::abs(pt.x.segment<3>(3).norm() - v_burnout), 3 * pt.speed_sigma_m_s);
  }
  EXPECT_EQ(at_burnout, 1);
}

TEST(ReconstructBoost, WithoutTheMotorTheBoostCannotBeFitted) {
  const auto truth = SoundingRocket();
  auto flight = Boost(truth);
  flight.model.motor.reset();  // the data say thrust; the model has none
  auto o = Options();
  o.restart_when_suspect = false;
  const auto r = estimation::Reconstruct({flight}, truth.aero, FreeCa(truth.aero, 1.2), o);
  // Whatever the solver says of its steps, the fit is not one: the accelerometers'
  // 100 m/s^2 of thrust over 2.3 s against a model with none.
  EXPECT_GT(r.reduced_chi_square, 100.0);
  EXPECT_FALSE(r.converged && r.reduced_chi_square < 2.0);
}

}  // namespace reconstruct_boost_test
}  // namespace aerofit

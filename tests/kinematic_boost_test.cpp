// The boost in the kinematic mode (aerofit/estimation/flight/kinematic_fit.hpp, KinematicMotor)
// against a vertical thrust-minus-drag flight made apart from it: the point-mass
// equation m(t) h'' = s T(t) - q S C_A - m(t) g integrated by RK4 at 0.1 ms (the
// kinematic mode steps at 10 ms with the IMU), a propellant burned at constant flow,
// the accelerometer reading (s T - D) / m along the body axis, 10 Hz altitude fixes
// and 1 Hz horizontal ones (without them the tilt and the horizontal speed trade at
// second order in the altitude, and Levenberg-Marquardt crawls along that valley).
//  - burn and coast: C_A and the thrust scale each within 3 sigma of the truth, their
//    correlation reported;
//  - 2 s of the burn alone (3-5 s: the table's thrust falls 3 %, the dynamic pressure
//    grows 2.5 times): C_A is not determined beyond the thrust scale (correlation
//    0.975 > 0.95, flagged). The whole burn separates them on these clean data (0.48: q grows from
//    0 while the table's thrust is known in shape); a real log's table, vibration and
//    pressure errors need not.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "aerofit/estimation/flight/kinematic_fit.hpp"
#include "estimation/flight/kinematic_model.hpp"

namespace aerofit {
namespace kinematic_boost_test {

using estimation::CurveId;
using estimation::FreeCoefficient;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kBurnoutMass = 17.7, kPropellant = 8.0, kBurn = 8.0, kCa = 0.45, kArea = 0.01385;

estimation::KinematicMotor Motor() {
  estimation::KinematicMotor m;
  m.time_s = {0.0, 0.2, 4.0, 7.8, 8.0};
  m.thrust_n = {0.0, 1500.0, 1400.0, 1300.0, 0.0};
  m.propellant_mass_kg = kPropellant;
  m.constant_flow = true;
  m.Prepare();
  return m;
}

dynamics::VehicleModel<double> Rocket() {
  dynamics::VehicleModel<double> v;
  dynamics::MassProperties p;
  p.mass_kg = kBurnoutMass;
  p.ixx_kg_m2 = 0.03;
  p.iyy_kg_m2 = p.izz_kg_m2 = 17.0;
  v.body = dynamics::RigidBody(p);
  v.gravity = dynamics::Gravity::Earth();
  v.atmosphere = dynamics::Atmosphere::Us1976();
  v.aero.static_model = dynamics::StaticModel::kAxisymmetric;
  v.aero.reference_area_m2 = kArea;
  v.aero.reference_length_m = 0.1328;
  v.aero.c_a_t = dynamics::Curve<double>::Constant(kCa);
  return v;
}

/// The vertical flight from the pad to 14 s: altitude and speed at 0.1 ms steps.
struct Truth {
  std::vector<double> t, h, v, f;  // f: specific force along the body (up)
};

/// `on_pad`: the pad holds the rocket until the thrust exceeds its weight (the reading
/// at rest is the pad's reaction, g along the body), as a rail's stop does.
Truth Fly(const dynamics::VehicleModel<double>& model, double thrust_scale, bool on_pad = false) {
  const estimation::KinematicMotor motor = Motor();
  auto accel = [&](double t, double h, double v, double* f) {
    double thrust = 0, burned = 0;
    motor.At(t, &thrust, &burned);
    const double m = kBurnoutMass + kPropellant * (1 - burned);
    const double rho = model.atmosphere.Evaluate(h).density_kg_m3;
    const double drag = 0.5 * rho * v * std::abs(v) * kArea * kCa;
    *f = (thrust_scale * thrust - drag) / m;
    if (on_pad && h <= 0 && v <= 0 && *f < model.gravity.g_m_s2) {
      *f = model.gravity.g_m_s2;
      return 0.0;
    }
    return *f - model.gravity.g_m_s2;
  };
  Truth tr;
  double h = 0, v = 0, f = 0;
  const double dt = 1e-4;
  for (int i = 0; i <= 140000; ++i) {
    const double t = i * dt;
    accel(t, h, v, &f);
    tr.t.push_back(t);
    tr.h.push_back(h);
    tr.v.push_back(v);
    tr.f.push_back(f);
    double f1, f2, f3, f4;
    const double a1 = accel(t, h, v, &f1),
                 a2 = accel(t + dt / 2, h + dt / 2 * v, v + dt / 2 * a1, &f2);
    const double a3 = accel(t + dt / 2, h + dt / 2 * (v + dt / 2 * a1), v + dt / 2 * a2, &f3);
    const double a4 = accel(t + dt, h + dt * (v + dt / 2 * a2), v + dt * a3, &f4);
    h += dt / 6 * (v + 2 * (v + dt / 2 * a1) + 2 * (v + dt / 2 * a2) + (v + dt * a3));
    v += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
  }
  return tr;
}

/// Samples from t0 to t1: a 100 Hz IMU (the body's x axis up), altitude at 10 Hz.
estimation::FlightMeasurements Samples(const dynamics::VehicleModel<double>& model, const Truth& tr,
                                       double t0, double t1, std::mt19937* rng) {
  std::normal_distribution<double> n01(0, 1);
  estimation::FlightMeasurements f;
  f.id = "boost";
  f.model = model;
  using enum dynamics::FlightChannel;
  for (int k = static_cast<int>(std::lround(t0 * 100)); k <= std::lround(t1 * 100); ++k) {
    const std::size_t i = static_cast<std::size_t>(k) * 100;  // 0.01 s / 1e-4 s
    estimation::FlightSample s;
    s.line = k + 2;
    s.t_s = tr.t[i];
    for (int a = 0; a < 3; ++a) {
      s.present[kFlightP + a] = s.present[kFlightAx + a] = true;
      s.sigma[kFlightP + a] = 1e-4;
      s.value[kFlightP + a] = 1e-4 * n01(*rng);
      s.sigma[kFlightAx + a] = 0.05;
      s.value[kFlightAx + a] = (a == 0 ? tr.f[i] : 0.0) + 0.05 * n01(*rng);
    }
    if (k % 100 == 0)  // 1 Hz horizontal fixes of 5 m: the pad's north and east, 0
      for (int a = 0; a < 2; ++a) {
        s.present[kFlightX + a] = true;
        s.sigma[kFlightX + a] = 5.0;
        s.value[kFlightX + a] = 5.0 * n01(*rng);
      }
    if (k % 10 == 0) {
      s.present[kFlightAltitude] = true;
      s.sigma[kFlightAltitude] = 1.0;
      s.value[kFlightAltitude] = tr.h[i] + n01(*rng);
    }
    f.samples.push_back(s);
  }
  return f;
}

estimation::KinematicOptions Options(const Truth& tr, double t0) {
  estimation::KinematicOptions o;
  o.motor = Motor();
  o.thrust_scale_free = true;
  o.thrust_scale = 1.04;  // start 4 % off
  o.has_initial_guess = true;
  const std::size_t i = static_cast<std::size_t>(std::lround(t0 * 1e4));
  dynamics::QuaternionState<double> x = dynamics::QuaternionState<double>::Zero();
  x[2] = -tr.h[i];
  x[3] = tr.v[i];        // body x up: u = V
  Eigen::Matrix3d t_bp;  // body x up (-Z_P), y east, z north
  t_bp << 0, 0, 1,       //
      0, 1, 0,           //
      -1, 0, 0;
  x.segment<4>(dynamics::kAttitudeIndex) = dynamics::QuaternionFromBodyToPlanet<double>(t_bp);
  o.initial_guess = x;
  return o;
}

TEST(KinematicBoost, ThrustScaleAndAxialForceFromBurnAndCoast) {
  const auto model = Rocket();
  const double scale = 0.97;  // the motor gives 3 % less than its table
  const Truth tr = Fly(model, scale);
  std::mt19937 rng(11);
  const auto flight = Samples(model, tr, 0.5, 14.0, &rng);
  const std::vector<FreeCoefficient> free = {{CurveId::kCAT, {0}, {kCa * 1.3}, {-kInf}, {kInf}}};
  const auto r = estimation::ReconstructKinematic(flight, model.aero, free, Options(tr, 0.5));
  std::printf("%s", r.FullReport().c_str());
  ASSERT_TRUE(r.converged) << r.termination;
  EXPECT_NEAR(r.reduced_chi_square, 1.0, 0.15);
  const auto* s = estimation::FindKinematicEstimate(r, "boost motor thrust scale");
  const auto* ca = estimation::FindKinematicEstimate(r, "C_A_T[0]");
  ASSERT_TRUE(s && ca);
  EXPECT_LT(std::abs(s->value - scale), 3 * s->sigma) << s->value << " +- " << s->sigma;
  EXPECT_LT(std::abs(ca->value - kCa), 3 * ca->sigma) << ca->value << " +- " << ca->sigma;
  ASSERT_EQ(r.thrust_scale_correlation.size(), r.estimates.size());
  EXPECT_TRUE(r.degenerate_with_thrust_scale.empty());
}

TEST(KinematicBoost, AShortBurnDoesNotSeparateDragFromThrust) {
  const auto model = Rocket();
  const Truth tr = Fly(model, 1.0);
  std::mt19937 rng(12);
  const auto flight = Samples(model, tr, 3.0, 5.0, &rng);
  const std::vector<FreeCoefficient> free = {{CurveId::kCAT, {0}, {kCa * 1.3}, {-kInf}, {kInf}}};
  const auto r = estimation::ReconstructKinematic(flight, model.aero, free, Options(tr, 3.0));
  ASSERT_TRUE(r.converged) << r.termination;
  double corr = 0;
  for (std::size_t i = 0; i < r.estimates.size(); ++i)
    if (r.estimates[i].name == "C_A_T[0]") corr = r.thrust_scale_correlation[i];
  std::printf("  burn only: C_A's correlation with the thrust scale %.4f\n", corr);
  EXPECT_GT(std::abs(corr), estimation::kThrustScaleDegenerate);
  ASSERT_EQ(r.degenerate_with_thrust_scale.size(), 1u);
  EXPECT_EQ(r.degenerate_with_thrust_scale[0], "C_A_T[0]");
}

// Issue 23, item 3: the fit's window starts on the launch rail, at rest, a second
// before ignition. The strapdown start detects lift-off in the log; the path is held
// on the rail (at rest before lift-off, along it after) until the last button leaves
// it, and the rail's reaction is no force row. Against the truth: the rail exit's
// reading within an IMU step before to two after the truth's (where its altitude
// reaches the rail's 5 m), its speed within 1 % of the truth's at that reading; C_A
// and the thrust scale within 3 sigma, as from the air.
TEST(KinematicBoost, FromRestOnTheRailThroughTheBoost) {
  const auto model = Rocket();
  const double scale = 0.97, rail_m = 5.0;
  const Truth tr = Fly(model, scale, true);
  std::mt19937 rng(13);
  estimation::FlightMeasurements flight = Samples(model, tr, 0.0, 14.0, &rng);
  // A second at rest before ignition: the pad's reaction g along the body x, the
  // pad's altitude.
  std::normal_distribution<double> n01(0, 1);
  std::vector<estimation::FlightSample> rest;
  using enum dynamics::FlightChannel;
  for (int k = -100; k < 0; ++k) {
    estimation::FlightSample s = flight.samples.front();
    s.t_s = 0.01 * k;
    s.line = k + 200;
    for (int a = 0; a < 3; ++a) {
      s.value[kFlightP + a] = 1e-4 * n01(rng);
      s.value[kFlightAx + a] = (a == 0 ? model.gravity.g_m_s2 : 0.0) + 0.05 * n01(rng);
    }
    s.present[kFlightX] = s.present[kFlightY] = false;
    s.present[kFlightAltitude] = k % 10 == 0;
    s.value[kFlightAltitude] = n01(rng);
    rest.push_back(s);
  }
  flight.samples.insert(flight.samples.begin(), rest.begin(), rest.end());

  estimation::KinematicOptions o;
  o.motor = Motor();
  o.thrust_scale_free = true;
  o.thrust_scale = 1.04;
  estimation::StrapdownOptions sd;
  sd.rail.elevation_rad = M_PI / 2;
  sd.rail.heading_rad = 0.0;
  sd.rail.length_m = rail_m;
  sd.estimate_accel_bias = false;  // the rest's axial reading is the pad's reaction: g
  o.strapdown = sd;
  const std::vector<FreeCoefficient> free = {{CurveId::kCAT, {0}, {kCa * 1.3}, {-kInf}, {kInf}}};
  const auto r = estimation::ReconstructKinematic(flight, model.aero, free, o);
  std::printf("%s", r.FullReport().c_str());
  ASSERT_TRUE(r.converged) << r.termination;
  EXPECT_NEAR(r.reduced_chi_square, 1.0, 0.15);
  ASSERT_TRUE(r.rail.on_rail);

  // The truth's rail exit: the first 0.1 ms step at or past the rail's length. The
  // fitted exit is the first IMU reading past it (10 ms steps), its speed the
  // truth's at that reading.
  std::size_t i = 0;
  while (tr.h[i] < rail_m) ++i;
  const double t_exit = tr.t[i];
  const double v_at_reading = tr.v[static_cast<std::size_t>(std::lround(r.rail.exit_s * 1e4))];
  std::printf("  rail exit: fitted %.4f s at %.3f m/s; truth %.4f s, %.3f m/s at %.4f s\n",
              r.rail.exit_s, r.rail.exit_speed_m_s, t_exit, v_at_reading, r.rail.exit_s);
  EXPECT_GE(r.rail.exit_s, t_exit - 0.01);
  EXPECT_LE(r.rail.exit_s, t_exit + 0.02);
  EXPECT_NEAR(r.rail.exit_speed_m_s, v_at_reading, 0.01 * v_at_reading);
  EXPECT_LT(r.rail.liftoff_s, t_exit);
  const auto* s = estimation::FindKinematicEstimate(r, "boost motor thrust scale");
  const auto* ca = estimation::FindKinematicEstimate(r, "C_A_T[0]");
  ASSERT_TRUE(s && ca);
  EXPECT_LT(std::abs(s->value - scale), 3 * s->sigma) << s->value << " +- " << s->sigma;
  EXPECT_LT(std::abs(ca->value - kCa), 3 * ca->sigma) << ca->value << " +- " << ca->sigma;
  // At rest the path does not move, whatever the readings' noise.
  for (const auto& row : r.trajectory) {
    if (row.t_s >= r.rail.liftoff_s) break;
    EXPECT_EQ(row.v_planet_m_s.norm(), 0.0) << row.t_s;
  }
}

// Issue 23, item 2: a board mounted off the vehicle's axis. The IMU is tilted 2 deg
// about body y and 1 deg about z (it reads R^T f of the vehicle's specific force),
// so the thrust shows on its lateral axes: with the misalignment free and the side
// and normal rows fitted, both angles come back within 3 sigma, and the rows fit.
// The same data with none fitted leave the lateral rows far beyond their sigma.
TEST(KinematicBoost, AnImuMountedOffTheAxisIsFoundFromTheThrust) {
  const auto model = Rocket();
  const Truth tr = Fly(model, 1.0);
  std::mt19937 rng(14);
  auto flight = Samples(model, tr, 0.5, 14.0, &rng);
  const double dy = 2.0 * M_PI / 180, dz = 1.0 * M_PI / 180;
  const Eigen::Matrix3d r = estimation::RotationOfVector<double>(Eigen::Vector3d(0, dy, dz));
  using enum dynamics::FlightChannel;
  for (auto& smp : flight.samples) {
    Eigen::Vector3d f(smp.value[kFlightAx], smp.value[kFlightAy], smp.value[kFlightAz]);
    f = r.transpose() * f;
    for (int a = 0; a < 3; ++a) smp.value[kFlightAx + a] = f[a];
  }
  const std::vector<FreeCoefficient> free = {{CurveId::kCAT, {0}, {kCa * 1.3}, {-kInf}, {kInf}}};
  estimation::KinematicOptions o = Options(tr, 0.5);
  o.normal_force_rows = true;
  const auto without = estimation::ReconstructKinematic(flight, model.aero, free, o);
  o.misalignment = true;
  const auto with = estimation::ReconstructKinematic(flight, model.aero, free, o);
  std::printf("%s", with.FullReport().c_str());
  ASSERT_TRUE(with.converged) << with.termination;
  EXPECT_NEAR(with.reduced_chi_square, 1.0, 0.15);
  const auto* my = estimation::FindKinematicEstimate(with, "boost IMU misalignment y_rad");
  const auto* mz = estimation::FindKinematicEstimate(with, "boost IMU misalignment z_rad");
  ASSERT_TRUE(my && mz);
  EXPECT_LT(std::abs(my->value - dy), 3 * my->sigma) << my->value << " +- " << my->sigma;
  EXPECT_LT(std::abs(mz->value - dz), 3 * mz->sigma) << mz->value << " +- " << mz->sigma;
  EXPECT_GT(without.reduced_chi_square, 10.0) << "the tilt must show without its parameters";
}

// The case's `exclude:` in the force rows: a span of the axial accelerometer's rows
// is not fitted (the reading still drives the path), and a thrust table's stated
// sigma widens the burn's rows. Both leave the truth within 3 sigma, and the rows
// counted are the ones fitted.
TEST(KinematicBoost, ExcludedForceRowsAndTheThrustTablesSigma) {
  const auto model = Rocket();
  const Truth tr = Fly(model, 0.97);
  std::mt19937 rng(15);
  auto flight = Samples(model, tr, 0.5, 14.0, &rng);
  const std::vector<FreeCoefficient> free = {{CurveId::kCAT, {0}, {kCa * 1.3}, {-kInf}, {kInf}}};
  estimation::KinematicOptions o = Options(tr, 0.5);
  const auto all = estimation::ReconstructKinematic(flight, model.aero, free, o);
  int excluded = 0;
  using enum dynamics::FlightChannel;
  for (auto& smp : flight.samples)
    if (smp.t_s >= 7.5 && smp.t_s <= 8.5) {  // the burnout, 101 readings
      smp.excluded[kFlightAx] = true;
      ++excluded;
    }
  o.motor->thrust_sigma_fraction = 0.02;
  const auto r = estimation::ReconstructKinematic(flight, model.aero, free, o);
  ASSERT_TRUE(all.converged && r.converged) << r.termination;
  EXPECT_EQ(excluded, 101);
  EXPECT_EQ(all.measurements - r.measurements, excluded);
  const auto* s = estimation::FindKinematicEstimate(r, "boost motor thrust scale");
  const auto* ca = estimation::FindKinematicEstimate(r, "C_A_T[0]");
  const auto* s_all = estimation::FindKinematicEstimate(all, "boost motor thrust scale");
  ASSERT_TRUE(s && ca && s_all);
  EXPECT_LT(std::abs(s->value - 0.97), 3 * s->sigma) << s->value << " +- " << s->sigma;
  EXPECT_LT(std::abs(ca->value - kCa), 3 * ca->sigma) << ca->value << " +- " << ca->sigma;
  // The table's 2 % widens the thrust scale's sigma (the burn's rows weigh less).
  EXPECT_GT(s->sigma, 2 * s_all->sigma);
}

}  // namespace kinematic_boost_test
}  // namespace aerofit

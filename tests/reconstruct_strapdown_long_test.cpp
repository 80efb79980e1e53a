// The strapdown start from the rail (estimation/strapdown.hpp) on a synthetic
// rail launch: a reconstruction of the coast, started from the strapdown of the
// IMU from the rail on (rest, rail, coast up to the window), converges with the
// truth within 3 sigma on 20 noise seeds. Long: 20 reconstructions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "estimation/flight_fit.hpp"
#include "estimation/strapdown.hpp"
#include "tests/flight_data.hpp"

namespace aerofit {
namespace {

using estimation::CurveId;
using estimation::FreeCoefficient;
using estimation::FlightSample;

constexpr double kDeg = M_PI / 180;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A 20 kg, 133 mm sounding rocket (Hedy's size): C_A_T a table in Mach, C_N_T
/// 10/rad, a static margin of 1.5 calibres, pitch damping.
dynamics::VehicleModel<double> RailRocket() {
  using dynamics::Curve;
  using dynamics::CurveArgument;
  dynamics::VehicleModel<double> m;
  dynamics::MassProperties p;
  p.mass_kg = 20.0;
  p.ixx_kg_m2 = 0.05;
  p.iyy_kg_m2 = p.izz_kg_m2 = 15.0;
  m.body = dynamics::RigidBody(p);
  m.r_cm_m = Eigen::Vector3d::Zero();
  m.gravity = dynamics::Gravity::Earth();
  m.atmosphere = dynamics::Atmosphere::Us1976();
  auto& a = m.aero;
  a.reference_length_m = a.roll_length_m = a.pitch_length_m = a.yaw_length_m = 0.133;
  a.reference_area_m2 = M_PI / 4.0 * 0.133 * 0.133;
  a.static_model = dynamics::StaticModel::kAxisymmetric;
  a.c_a_t = Curve<double>::Table(CurveArgument::kMach, {0.2, 0.4, 0.6, 0.8},
                                 {0.45, 0.45, 0.48, 0.55});
  a.c_n_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.0, 10.0});
  a.c_m0_t = Curve<double>::Polynomial(CurveArgument::kAlphaTotal, {0.0, -15.0});
  a.c_lp = Curve<double>::Constant(-0.01);
  a.c_m_q_plus_alpha_dot = Curve<double>::Constant(-80.0);
  a.c_n_r_minus_beta_dot = a.c_m_q_plus_alpha_dot;
  return m;
}

struct RailLaunch {
  estimation::StrapdownRail rail{84 * kDeg, 184 * kDeg, 40.0};
  double roll_rad = 20 * kDeg;
  double thrust_m_s2 = 500.0;  // along the rail: leaves at 0.4 s with 200 m/s
  double rest_s = 0.5, rate_hz = 100.0, fix_rate_hz = 10.0, coast_s = 4.2;
  Eigen::Vector3d tip_off_rad_s{0.0, 0.2, -0.1};  // the rates on leaving the rail
  double t_exit_s() const { return std::sqrt(2 * rail.length_m / thrust_m_s2); }
};

/// Rest, rail (constant thrust, the lateral reading held by the rail) and coast
/// (tests/flight_data.hpp from the rail's end, no thrust): gyros, accelerometers,
/// position fixes x, y and the altitude h (a barometer) at fix_rate_hz.
std::vector<FlightSample> MakeRailLaunch(const dynamics::VehicleModel<double>& truth,
                                         const RailLaunch& l, const testing::FlightSpec& noise,
                                         std::mt19937* rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double dt = 1.0 / l.rate_hz, g = truth.gravity.g_m_s2, t_exit = l.t_exit_s();
  const Eigen::Vector4d eps = estimation::RailAttitude(l.rail, l.roll_rad);
  const Eigen::Vector3d f_rest = -dynamics::BodyToPlanetFromQuaternion<double>(eps).transpose() *
                                 Eigen::Vector3d(0, 0, g);
  const Eigen::Vector3d u = l.rail.DirectionPlanet();
  const int every = static_cast<int>(std::round(l.rate_hz / l.fix_rate_hz));
  std::vector<FlightSample> out;
  const int first = -static_cast<int>(std::round(l.rest_s * l.rate_hz));
  const int exit_index = static_cast<int>(std::round(t_exit * l.rate_hz));
  for (int i = first; i < exit_index; ++i) {
    FlightSample s;
    s.t_s = i * dt;
    const double t = std::max(0.0, s.t_s);
    Eigen::Vector3d f = f_rest;
    if (s.t_s >= 0) f[0] += l.thrust_m_s2;
    const Eigen::Vector3d r = 0.5 * l.thrust_m_s2 * t * t * u;
    for (int a = 0; a < 3; ++a) {
      s.present[estimation::kFlightP + a] = s.present[estimation::kFlightAx + a] = true;
      s.value[estimation::kFlightP + a] =
          noise.gyro_bias_rad_s[a] + noise.gyro_noise_rad_s * n01(*rng);
      s.value[estimation::kFlightAx + a] =
          f[a] + noise.accel_bias_m_s2[a] + noise.accel_noise_m_s2 * n01(*rng);
      s.sigma[estimation::kFlightP + a] = noise.gyro_noise_rad_s;
      s.sigma[estimation::kFlightAx + a] = noise.accel_noise_m_s2;
    }
    if ((i - first) % every == 0)
      for (int a = 0; a < 3; ++a) {
        s.present[estimation::kFlightX + a] = true;
        s.value[estimation::kFlightX + a] = r[a] + noise.position_noise_m * n01(*rng);
        s.sigma[estimation::kFlightX + a] = noise.position_noise_m;
      }
    out.push_back(s);
  }
  testing::FlightSpec spec = noise;
  spec.duration_s = l.coast_s;
  spec.imu_rate_hz = l.rate_hz;
  spec.position_rate_hz = l.fix_rate_hz;
  spec.t0_s = exit_index * dt;
  spec.accel_at_start = true;
  dynamics::QuaternionState<double> x;
  x.setZero();
  x.segment<3>(0) = l.rail.length_m * u;
  x[3] = l.thrust_m_s2 * t_exit;
  x.segment<3>(6) = l.tip_off_rad_s;
  x.segment<4>(9) = eps;
  spec.start = x;
  const auto coast = testing::MakeFlight(truth, spec, rng);
  out.insert(out.end(), coast.samples.begin(), coast.samples.end());
  // The vertical fix is a barometer's altitude.
  for (FlightSample& s : out)
    if (s.present[estimation::kFlightZ]) {
      s.present[estimation::kFlightZ] = false;
      s.present[estimation::kFlightAltitude] = true;
      s.value[estimation::kFlightAltitude] = -s.value[estimation::kFlightZ];
      s.sigma[estimation::kFlightAltitude] = s.sigma[estimation::kFlightZ];
    }
  return out;
}

TEST(StrapdownStart, ReconstructionOfTheCoastConvergesOnTwentyNoiseSeeds) {
  const auto truth = RailRocket();
  const RailLaunch launch;
  testing::FlightSpec noise;
  noise.gyro_bias_rad_s[0] = 2e-3;  // 0.1 deg/s
  noise.gyro_bias_rad_s[1] = -1.5e-3;
  noise.gyro_bias_rad_s[2] = 1e-3;
  noise.accel_bias_m_s2[0] = 0.05;
  noise.accel_bias_m_s2[1] = -0.03;
  noise.accel_bias_m_s2[2] = 0.04;
  noise.gyro_noise_rad_s = 2e-3;
  noise.accel_noise_m_s2 = 0.05;
  noise.position_noise_m = 2.0;
  const double window_s = 0.6;  // fit the coast from here (0.2 s after the rail)
  // Free: C_A_T at the flown Mach nodes (0.4, 0.6) and the static moment's slope,
  // started 20 % off.
  std::vector<FreeCoefficient> free;
  FreeCoefficient ca{CurveId::kCAT, {1, 2}, {0.45 * 1.2, 0.48 * 1.2}, {-kInf, -kInf}, {kInf, kInf}};
  FreeCoefficient cm{CurveId::kCm0T, {1}, {-15.0 * 1.2}, {-kInf}, {kInf}};
  free = {ca, cm};
  const std::vector<double> truth_terms = {0.45, 0.48, -15.0};

  estimation::ReconstructOptions o;
  o.segments = 2;
  o.gyro_bias = o.accel_bias = true;
  o.tie_yaw_to_pitch = true;
  o.progress = std::getenv("AEROFIT_PROGRESS") != nullptr;
  estimation::StrapdownOptions sd;
  sd.rail = launch.rail;
  o.strapdown = sd;

  const int seeds = 20;
  int converged = 0, outside = 0, checks = 0, plain_converged = 0, plain_runs = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937 rng(100 + seed);
    estimation::FlightMeasurements f;
    f.id = "rail";
    f.file = "synthetic";
    f.model = truth;
    f.start_samples = MakeRailLaunch(truth, launch, noise, &rng);
    for (const FlightSample& s : f.start_samples)
      if (s.t_s >= window_s) f.samples.push_back(s);
    const auto r = estimation::Reconstruct({f}, truth.aero, free, o);
    converged += r.converged;
    EXPECT_TRUE(r.converged) << seed << ": " << r.termination;
    EXPECT_NEAR(r.reduced_chi_square, 1.0, 0.15) << seed;
    if (!r.converged) continue;
    auto count = [&](double value, double sigma, double t, const char* what) {
      ++checks;
      const bool out = !(std::abs(value - t) < 3 * sigma);
      outside += out;
      if (out) std::printf("seed %d: %s %.6g +- %.3g, truth %.6g\n", seed, what, value, sigma, t);
    };
    for (std::size_t k = 0; k < r.aero.size(); ++k)
      count(r.aero[k].value, r.aero[k].sigma, truth_terms[k], r.aero[k].name.c_str());
    const auto& fe = r.flights[0];
    for (int a = 0; a < 3; ++a) {
      count(fe.gyro_bias_rad_s[a], fe.gyro_bias_sigma[a], noise.gyro_bias_rad_s[a], "gyro bias");
      count(fe.accel_bias_m_s2[a], fe.accel_bias_sigma[a], noise.accel_bias_m_s2[a],
            "accelerometer bias");
    }
    if (seed < 3) {
      // The same data from the data-only guesses (no rail, zero roll), for the record.
      estimation::ReconstructOptions plain = o;
      plain.strapdown.reset();
      const auto p = estimation::Reconstruct({f}, truth.aero, free, plain);
      ++plain_runs;
      plain_converged += p.converged && std::abs(p.reduced_chi_square - 1.0) < 0.15;
      std::printf("seed %d: strapdown start %s in %d iterations (chi2/dof %.3f); data guesses %s "
                  "in %d (chi2/dof %.3g)\n",
                  seed, r.termination.c_str(), r.iterations, r.reduced_chi_square,
                  p.termination.c_str(), p.iterations, p.reduced_chi_square);
    }
  }
  std::printf("strapdown start: %d of %d converged; truth outside 3 sigma in %d of %d checks; "
              "data guesses: %d of %d\n",
              converged, seeds, outside, checks, plain_converged, plain_runs);
  EXPECT_EQ(converged, seeds);
  // 9 checks a seed at 3 sigma: 0.0027 x 180 = 0.49 expected outside by chance;
  // three or more has a probability of 1.3 % (Poisson).
  EXPECT_LE(outside, 2);
}

}  // namespace
}  // namespace aerofit

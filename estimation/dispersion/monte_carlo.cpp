// The Monte Carlo engine (aerofit/estimation/dispersion/monte_carlo.hpp): the draws in
// their documented order, then every sample's flights on the threads.
#include "aerofit/estimation/dispersion/monte_carlo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "aerofit/data/numbers.hpp"
#include "aerofit/dynamics/simulate.hpp"
#include "dynamics/derived.hpp"
#include "dynamics/equations_of_motion.hpp"
#include "dynamics/wind_angles.hpp"
#include "estimation/range/state_chart.hpp"
#include "estimation/toolkit/gaussian_draws.hpp"
#include "estimation/toolkit/job_control.hpp"
#include "estimation/toolkit/parallel_for.hpp"

namespace aerofit::estimation {
namespace {

// What a quantity holds until its sample has flown (and after, where it failed).
constexpr double kNotFlown = std::numeric_limits<double>::quiet_NaN();
// Intervals per station interval where the peak alpha_T is sought (as the fit's
// trajectory file samples, aerofit/jobs/summaries/fit_trajectories.hpp).
constexpr int kPeakSubdivisions = 10;

// The deviations of one shot from its 21 standard normals (kShotDraws).
ShotDeviation DeviationOf(const data::Dispersions& d, const double* z) {
  ShotDeviation s;
  for (int k = 0; k < 3; ++k) {
    s.state[k] = d.position_m[k] * z[k];
    s.state[3 + k] = d.velocity_body_m_s[k] * z[3 + k];
    s.state[6 + k] = d.rates_rad_s[k] * z[6 + k];
    // The chart turns the body by twice its step (estimation/range/state_chart.hpp).
    s.state[9 + k] = 0.5 * d.attitude_rad[k] * z[9 + k];
  }
  s.density_scale = 1.0 + d.density_relative * z[12];
  s.mass_scale = 1.0 + d.mass_relative * z[13];
  s.inertia_scale = 1.0 + d.inertia_relative * z[14];
  for (int k = 0; k < 3; ++k) {
    s.centre_of_mass_m[k] = d.centre_of_mass_m[k] * z[15 + k];
    s.wind_ned_m_s[k] = d.wind_ned_m_s[k] * z[18 + k];
  }
  return s;
}

// The shot's model with a sample's database and deviations. A dispersion whose sigma
// is zero leaves its part of the model as it was (no density scale, no wind added),
// so that the nominal flight is the fit's replay digit for digit.
dynamics::VehicleModel<double> SampleModel(const DispersedFlight& shot,
                                           const dynamics::AeroDatabase<double>& aero,
                                           const data::Dispersions& d, const ShotDeviation& s) {
  dynamics::VehicleModel<double> model = shot.model;
  model.aero = aero;
  if (d.density_relative > 0.0) {
    model.scale_density = true;
    model.density_scale *= s.density_scale;
  }
  if (d.mass_relative > 0.0 || d.inertia_relative > 0.0) {
    dynamics::MassProperties p = model.body.properties;
    p.mass_kg *= s.mass_scale;
    for (double* i :
         {&p.ixx_kg_m2, &p.iyy_kg_m2, &p.izz_kg_m2, &p.ixy_kg_m2, &p.ixz_kg_m2, &p.iyz_kg_m2})
      *i *= s.inertia_scale;
    model.body = dynamics::RigidBody(p);
  }
  for (int k = 0; k < 3; ++k) model.r_cm_m[k] += s.centre_of_mass_m[k];
  const bool windy = d.wind_ned_m_s[0] > 0.0 || d.wind_ned_m_s[1] > 0.0 || d.wind_ned_m_s[2] > 0.0;
  if (windy) {
    if (model.wind.IsZero()) {
      model.wind = dynamics::Wind<double>::Steady(
          dynamics::Vec3<double>(s.wind_ned_m_s[0], s.wind_ned_m_s[1], s.wind_ned_m_s[2]));
    } else {
      for (double& w : model.wind.north_m_s) w += s.wind_ned_m_s[0];
      for (double& w : model.wind.east_m_s) w += s.wind_ned_m_s[1];
      for (double& w : model.wind.down_m_s) w += s.wind_ned_m_s[2];
    }
  }
  return model;
}

// The fitted database with drawn terms.
dynamics::AeroDatabase<double> SampleDatabase(const MonteCarloInputs& in,
                                              const Eigen::VectorXd& v) {
  dynamics::AeroDatabase<double> db = in.database;
  for (std::size_t k = 0; k < in.terms.size(); ++k) {
    FreeCoefficient f;
    f.curve = in.terms[k].curve;
    f.terms = {in.terms[k].term};
    ApplyFreeCoefficient(f, &v[static_cast<Eigen::Index>(k)], &db);
  }
  if (in.tie_yaw_to_pitch) TieYawToPitch(&db);
  return db;
}

// Flies one shot of one sample to its station times. Writes G * Q values and the
// largest alpha_T; returns why it failed, empty when it flew.
// The plan's times are the station times with kPeakSubdivisions - 1 more between each
// two: `station_of[k]` is the station of time k, -1 for one between, where only alpha_T
// is taken (the pitch and yaw cycle can be shorter than two stations, and the peak
// alpha_T is a study's answer).
std::string FlyShot(const dynamics::VehicleModel<double>& model, const data::FittedShotState& x0,
                    const std::array<double, 12>& step, const dynamics::OutputPlan& plan,
                    const std::vector<int>& station_of,
                    const dynamics::SimulationSettings& settings, double* out,
                    double* alpha_t_max_deg) {
  dynamics::QuaternionState<double> start = x0.x;
  if (std::any_of(step.begin(), step.end(), [](double v) { return v != 0.0; })) {
    StateChart chart;
    chart.Plus(x0.x.data(), step.data(), start.data());
  }
  const dynamics::SimulationResult r = dynamics::Simulate(model, x0.t0_s, start, plan, settings);
  if (!r.ok())
    return "integration failed at t = " + data::FormatG(r.t_final_s, 9) + " s: " + r.termination;
  const std::size_t t_count = plan.times_s.size();
  std::vector<char> seen(t_count, 0);
  *alpha_t_max_deg = 0.0;
  for (const auto& smp : r.samples) {
    if (smp.kind != dynamics::SampleKind::kTime || smp.index < 0 ||
        smp.index >= static_cast<int>(t_count))
      continue;
    seen[smp.index] = 1;
    const int g = station_of[smp.index];
    if (g < 0) {
      const double a =
          dynamics::ComputeWindAngles<double>(
              dynamics::AirVelocityBody<double, dynamics::kQuaternionStateSize>(model, smp.x),
              false)
              .alpha_total_rad *
          data::kDegPerRad;
      *alpha_t_max_deg = std::max(*alpha_t_max_deg, a);
      continue;
    }
    const dynamics::FlightQuantities<double> f =
        dynamics::ComputeFlightQuantities(model, smp.x, smp.t_s);
    double* o = out + static_cast<std::size_t>(g) * kDispersedQuantities;
    o[kDispersedX] = smp.x[dynamics::kPositionIndex];
    o[kDispersedY] = smp.x[dynamics::kPositionIndex + 1];
    o[kDispersedZ] = smp.x[dynamics::kPositionIndex + 2];
    o[kDispersedAltitude] = f.altitude_m;
    o[kDispersedAirspeed] = f.airspeed_m_s;
    o[kDispersedMach] = f.mach;
    o[kDispersedAlphaTotal] = f.alpha_total_rad * data::kDegPerRad;
    *alpha_t_max_deg = std::max(*alpha_t_max_deg, o[kDispersedAlphaTotal]);
  }
  for (std::size_t k = 0; k < t_count; ++k)
    if (!seen[k]) return "no sample at t = " + data::FormatG(plan.times_s[k], 9) + " s";
  if (!std::isfinite(*alpha_t_max_deg)) return "an alpha_T that is not finite";
  const std::size_t stations = static_cast<std::size_t>(
      std::count_if(station_of.begin(), station_of.end(), [](int g) { return g >= 0; }));
  for (std::size_t k = 0; k < stations * kDispersedQuantities; ++k)
    if (!std::isfinite(out[k])) return "a quantity that is not finite";
  return "";
}

}  // namespace

const char* DispersedQuantityName(int q) {
  static const char* const kNames[kDispersedQuantities] = {
      "x_m", "y_m", "z_m", "altitude_m", "airspeed_m_s", "mach", "alpha_t_deg"};
  return kNames[q];
}

int MonteCarloStudy::FailedSamples() const {
  int failed = 0;
  for (int s = 0; s < Samples(); ++s) {
    bool ok = true;
    for (const DispersedShot& shot : shots) ok = ok && std::isfinite(shot.alpha_t_max_deg[s]);
    failed += ok ? 0 : 1;
  }
  return failed;
}

MonteCarloStudy FlyMonteCarlo(const MonteCarloInputs& in, const MonteCarloOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const int first = o.First(), count = o.Count();
  MonteCarloStudy run;
  run.first_sample = first;
  const data::Dispersions& d = in.dispersions;
  const std::size_t p = in.terms.size();
  const std::size_t shots = in.flights.size();

  GaussianDraws draws;
  if (d.aero_from_fit) {
    std::string error;
    if (!draws.Factor(in.covariance, &error))
      throw MonteCarloError(MonteCarloError::Kind::kCovariance, "correlation: " + error);
  }
  Eigen::VectorXd mean(p);
  for (std::size_t k = 0; k < p; ++k) mean[static_cast<Eigen::Index>(k)] = in.terms[k].value;

  // The draws, in the documented order; cheap beside the flights, so done first and
  // on one thread.
  run.aero_draws.resize(count, static_cast<Eigen::Index>(p));
  run.deviations.assign(count, std::vector<ShotDeviation>(shots));
  for (int s = 0; s < count; ++s) {
    std::mt19937_64 rng = SampleGenerator(o.seed, static_cast<std::uint64_t>(first + s));
    Eigen::VectorXd z(static_cast<Eigen::Index>(p));
    for (std::size_t k = 0; k < p; ++k) z[static_cast<Eigen::Index>(k)] = StandardNormal(&rng);
    run.aero_draws.row(s) =
        (d.aero_from_fit ? Eigen::VectorXd(mean + draws.Deviation(z)) : mean).transpose();
    for (std::size_t j = 0; j < shots; ++j) {
      double zs[kShotDraws];
      for (double& v : zs) v = StandardNormal(&rng);
      run.deviations[s][j] = DeviationOf(d, zs);
    }
  }

  const dynamics::SimulationSettings& settings = in.settings;
  const dynamics::AeroDatabase<double> nominal_db = SampleDatabase(in, mean);
  std::vector<dynamics::OutputPlan> plans(shots);
  std::vector<std::vector<int>> station_of(shots);
  run.shots.resize(shots);
  for (std::size_t j = 0; j < shots; ++j) {
    const DispersedFlight& shot = in.flights[j];
    DispersedShot& out = run.shots[j];
    out.shot = shot.id;
    out.times_s = shot.times_s;
    plans[j].stop_at_ground = false;  // as the fit and replay fly a range shot
    for (std::size_t g = 0; g < out.times_s.size(); ++g) {
      if (g > 0)
        for (int k = 1; k < kPeakSubdivisions; ++k) {
          plans[j].times_s.push_back(out.times_s[g - 1] +
                                     (out.times_s[g] - out.times_s[g - 1]) * k / kPeakSubdivisions);
          station_of[j].push_back(-1);
        }
      plans[j].times_s.push_back(out.times_s[g]);
      station_of[j].push_back(static_cast<int>(g));
    }
    plans[j].t_end_s = out.times_s.back();
    plans[j].reserve_samples = plans[j].times_s.size() + 2;
    out.nominal.assign(out.times_s.size() * kDispersedQuantities, kNotFlown);
    const std::string error =
        FlyShot(SampleModel(shot, nominal_db, d, ShotDeviation{}), shot.start, {}, plans[j],
                station_of[j], settings, out.nominal.data(), &out.nominal_alpha_t_max_deg);
    if (!error.empty())
      throw MonteCarloError(MonteCarloError::Kind::kNominalFlight,
                            shot.id + ": the fitted flight: " + error);
    out.values.assign(static_cast<std::size_t>(count) * out.nominal.size(), kNotFlown);
    out.alpha_t_max_deg.assign(count, kNotFlown);
  }

  std::vector<std::string> why(static_cast<std::size_t>(count) * shots);
  ParallelFor(count, ThreadCount(o.threads), [&](int s) {
    if (Cancelled()) return;  // Ctrl-C from Python: the rest are skipped
    const dynamics::AeroDatabase<double> db = SampleDatabase(in, run.aero_draws.row(s).transpose());
    for (std::size_t j = 0; j < shots; ++j) {
      const DispersedFlight& shot = in.flights[j];
      DispersedShot& out = run.shots[j];
      const std::size_t n = out.nominal.size();
      std::vector<double> v(n, kNotFlown);
      double peak = kNotFlown;
      std::string error;
      const ShotDeviation& dev = run.deviations[s][j];
      try {
        if (!(dev.density_scale > 0.0 && dev.mass_scale > 0.0 && dev.inertia_scale > 0.0))
          throw std::runtime_error("drew a scale factor that is not positive (density " +
                                   data::FormatG(dev.density_scale, 6) + ", mass " +
                                   data::FormatG(dev.mass_scale, 6) + ", inertia " +
                                   data::FormatG(dev.inertia_scale, 6) + ")");
        error =
            FlyShot(SampleModel(shot, db, d, run.deviations[s][j]), shot.start,
                    run.deviations[s][j].state, plans[j], station_of[j], settings, v.data(), &peak);
      } catch (const std::exception& e) {
        error = e.what();
      }
      if (!error.empty()) {
        why[static_cast<std::size_t>(s) * shots + j] = error;
        continue;
      }
      std::copy(v.begin(), v.end(), out.values.begin() + static_cast<std::ptrdiff_t>(s * n));
      out.alpha_t_max_deg[s] = peak;
    }
  });
  ThrowIfCancelled();
  for (int s = 0; s < count; ++s)
    for (std::size_t j = 0; j < shots; ++j)
      if (!why[s * shots + j].empty())
        run.failures.push_back("sample " + std::to_string(first + s) + " shot " + in.flights[j].id +
                               ": " + why[s * shots + j]);
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

}  // namespace aerofit::estimation

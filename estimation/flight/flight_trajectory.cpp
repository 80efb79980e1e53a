// The reconstruction's best-estimate trajectory at every sample time, segment by
// segment, with the 1-sigma of altitude, speed, Mach and alpha_T: g^T C g, g their
// gradient (carried by a Jet through the integration) in the tangent space of
// [segment state, free terms, density scale, wind nodes].
#include <ceres/ceres.h>

#include <cmath>
#include <exception>
#include <limits>

#include "aerofit/dynamics/simulate.hpp"
#include "dynamics/equations_of_motion.hpp"
#include "dynamics/wind_angles.hpp"
#include "estimation/flight/flight_stages.hpp"
#include "estimation/flight/segment_sensitivities.hpp"
#include "estimation/range/shot_residual.hpp"
#include "estimation/toolkit/parallel_for.hpp"

namespace aerofit::estimation {

namespace {

constexpr int kStateSize = kFlightStateSize;

/// As SegmentSensitivitiesN, on the narrowest Jet that holds every lane (40 for a
/// database's terms; 72 with a wind profile). False with more lanes, or when the
/// integration fails.
bool SegmentSensitivities(const dynamics::VehicleModel<double>& base, const SegmentParameters& sp,
                          const std::array<double, kStateSize>& x0, double t0,
                          const std::vector<double>& times, const dynamics::RungeKuttaSettings& rk,
                          Gradients* out) {
  if (times.empty()) return false;
  const int lanes = sp.Lanes();
  if (lanes <= 40) return SegmentSensitivitiesN<40>(base, sp, x0, t0, times, rk, out);
  if (lanes <= 72) return SegmentSensitivitiesN<72>(base, sp, x0, t0, times, rk, out);
  return false;
}

}  // namespace

void BestEstimateTrajectories(const FlightStart& s, const std::vector<FreeCoefficient>& free,
                              const ReconstructOptions& o, const FlightCovariance& covariance,
                              ReconstructResult* result) {
  ReconstructResult& res = *result;
  const std::vector<FlightMeasurements>& flights = s.flights;
  const std::vector<FlightBlocks>& fb = s.blocks;
  const std::vector<std::vector<double>>& aero = s.aero;
  const bool cov_ok = covariance.ok;
  const Eigen::MatrixXd& cov = covariance.matrix;
  const int n_aero = covariance.aero_terms;
  res.trajectories.resize(flights.size());
  for (std::size_t f = 0; f < flights.size(); ++f) {
    dynamics::VehicleModel<double> model = flights[f].model;
    model.aero = res.database;
    model.scale_density = o.density_scale;
    model.density_scale = fb[f].density;
    // The fitted wind (StartFlights made the flight's wind the profile on the nodes).
    std::vector<double>* wind[3] = {&model.wind.north_m_s, &model.wind.east_m_s,
                                    &model.wind.down_m_s};
    for (int c = 0; c < 3 && FreeWindComponents(o) > 0; ++c)
      if (o.wind_free[c]) *wind[c] = fb[f].wind[c];
    SegmentParameters sp{&free,
                         &aero,
                         o.tie_yaw_to_pitch,
                         o.density_scale,
                         fb[f].density,
                         &fb[f].wind,
                         FreeWindComponents(o) > 0 ? o.wind_free : std::array<bool, 3>{}};
    const int n_seg = static_cast<int>(fb[f].states.size());
    auto segment_trajectory = [&](int k, std::vector<TrajectoryPoint>* points) {
      dynamics::OutputPlan plan;
      plan.stop_at_ground = false;
      const double ta = fb[f].segment_start_s[k];
      const double tb =
          k + 1 < n_seg ? fb[f].segment_start_s[k + 1] : flights[f].samples.back().t_s;
      for (const auto& s : flights[f].samples)
        if (s.t_s >= ta && (k + 1 < n_seg ? s.t_s < tb : s.t_s <= tb))
          plan.times_s.push_back(s.t_s);
      if (plan.times_s.empty()) return;
      plan.t_end_s = plan.times_s.back();
      dynamics::SimulationSettings ss;
      ss.integrator = dynamics::IntegratorKind::kDop853;
      ss.relative_tolerance = o.integration.relative_tolerance;
      ss.absolute_tolerance = o.integration.absolute_tolerance;
      ss.max_steps = o.integration.max_steps;
      dynamics::QuaternionState<double> x0;
      for (int i = 0; i < kStateSize; ++i) x0[i] = fb[f].states[k][i];
      const auto r = dynamics::Simulate(model, ta, x0, plan, ss);
      // 1-sigma of altitude, speed, Mach, alpha_T: g^T C g with g their gradient
      // in the tangent space of [segment state, free terms, density scale].
      Gradients sens;
      const bool with_sigma =
          cov_ok && SegmentSensitivities(flights[f].model, sp, fb[f].states[k], ta, plan.times_s,
                                         o.integration, &sens);
      std::vector<int> cols;
      Eigen::MatrixXd to_tangent = Eigen::MatrixXd::Zero(sp.Lanes(), 0);
      if (with_sigma) {
        const int n_lanes = sp.Lanes();
        const int n_tan = n_lanes - 1;
        to_tangent = Eigen::MatrixXd::Zero(n_lanes, n_tan);
        to_tangent.topLeftCorner(9, 9).setIdentity();
        double plus[12];
        ceres::EigenQuaternionManifold().PlusJacobian(fb[f].states[k].data() + 9, plus);
        for (int r4 = 0; r4 < 4; ++r4)
          for (int c3 = 0; c3 < 3; ++c3) to_tangent(9 + r4, 9 + c3) = plus[r4 * 3 + c3];
        for (int a = 0; a < n_lanes - kStateSize; ++a) to_tangent(kStateSize + a, 12 + a) = 1.0;
        for (int i = 0; i < 12; ++i) cols.push_back(covariance.state_first_column[f][k] + i);
        for (int a = 0; a < n_aero; ++a) cols.push_back(a);
        if (o.density_scale) cols.push_back(covariance.density_column[f]);
        for (int c = 0; c < 3; ++c)
          if (sp.wind_free[c])
            for (std::size_t n = 0; n < fb[f].wind[c].size(); ++n)
              cols.push_back(covariance.wind_first_column[f][c] + static_cast<int>(n));
      }
      std::size_t point = 0;
      auto sigma_at = [&](const Eigen::VectorXd& g_ambient) {
        const Eigen::VectorXd g = to_tangent.transpose() * g_ambient;
        double var = 0.0;
        for (std::size_t i = 0; i < cols.size(); ++i)
          for (std::size_t j = 0; j < cols.size(); ++j) var += g[i] * cov(cols[i], cols[j]) * g[j];
        return std::sqrt(std::max(0.0, var));
      };
      for (const auto& smp : r.samples) {
        if (smp.kind != dynamics::SampleKind::kTime) continue;
        TrajectoryPoint pt;
        pt.t_s = smp.t_s;
        pt.x = smp.x;
        const auto air = model.atmosphere.Evaluate(-smp.x[2]);
        const double rho = air.density_kg_m3 * (o.density_scale ? fb[f].density : 1.0);
        const dynamics::Vec3<double> v =
            dynamics::AirVelocityBody<double, kStateSize>(model, smp.x);
        const auto a = dynamics::ComputeWindAngles<double>(v, false);
        pt.mach = a.airspeed_m_s / air.speed_of_sound_m_s;
        pt.airspeed_m_s = a.airspeed_m_s;
        pt.altitude_m = -smp.x[2];
        pt.dynamic_pressure_pa = 0.5 * rho * a.airspeed_m_s * a.airspeed_m_s;
        pt.alpha_total_rad = a.alpha_total_rad;
        if (with_sigma && point < sens.size()) {
          pt.altitude_sigma_m = sigma_at(sens[point][0]);
          pt.speed_sigma_m_s = sigma_at(sens[point][1]);
          pt.mach_sigma = sigma_at(sens[point][2]);
          pt.alpha_total_sigma_rad = sigma_at(sens[point][3]);
        } else {
          pt.altitude_sigma_m = pt.speed_sigma_m_s = pt.mach_sigma = pt.alpha_total_sigma_rad =
              std::numeric_limits<double>::quiet_NaN();
        }
        ++point;
        points->push_back(pt);
      }
    };
    // The segments are independent (each flies from its own fitted state): on every
    // thread, each into its own slot, joined in time order, so that the result does
    // not depend on the thread count.
    std::vector<std::vector<TrajectoryPoint>> by_segment(n_seg);
    std::vector<std::exception_ptr> failure(n_seg);
    ParallelFor(n_seg, ThreadCount(o.threads), [&](int k) {
      try {
        segment_trajectory(k, &by_segment[k]);
      } catch (...) {
        failure[k] = std::current_exception();
      }
    });
    for (int k = 0; k < n_seg; ++k) {
      if (failure[k]) std::rethrow_exception(failure[k]);
      for (auto& pt : by_segment[k]) res.trajectories[f].push_back(std::move(pt));
    }
  }
}

}  // namespace aerofit::estimation

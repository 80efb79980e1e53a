// The reconstruction's problem: the flights' segments and their starting states,
// the Ceres problem of segment costs, continuity and smoothing, and its solve.
#include <ceres/product_manifold.h>

#include <cmath>
#include <stdexcept>

#include "aerofit/dynamics/simulate.hpp"
#include "aerofit/estimation/toolkit/trust_region.hpp"
#include "estimation/flight/flight_stages.hpp"
#include "estimation/flight/imu_prediction.hpp"
#include "estimation/flight/named_scalars.hpp"
#include "estimation/flight/smoothness_residual.hpp"
#include "estimation/toolkit/job_control.hpp"
#include "estimation/toolkit/parallel_for.hpp"
#include "estimation/toolkit/prior_residual.hpp"
#include "estimation/toolkit/progress_printer.hpp"
#include "estimation/toolkit/solver_totals.hpp"
#include "estimation/toolkit/term_bounds.hpp"
#include "estimation/toolkit/trust_region_options.hpp"

namespace aerofit::estimation {

namespace {

constexpr int kStateSize = kFlightStateSize;

dynamics::RungeKuttaSettings JacobianSettings(const ReconstructOptions& o) {
  dynamics::RungeKuttaSettings j = o.integration;
  j.relative_tolerance = 0.0;  // "the same"
  if (o.jacobian_relative_tolerance > o.integration.relative_tolerance) {
    j.relative_tolerance = o.jacobian_relative_tolerance;
    j.absolute_tolerance =
        std::max(o.integration.absolute_tolerance, 1e-3 * o.jacobian_relative_tolerance);
  }
  return j;
}

FlightProblem Build(const std::vector<FlightMeasurements>& flights,
                    const std::vector<FreeCoefficient>& free, const ReconstructOptions& o,
                    const std::vector<std::array<bool, kFlightChannels>>& fitted,
                    std::vector<FlightBlocks>* fb, std::vector<std::vector<double>>* aero,
                    const dynamics::AeroDatabase<double>& start, bool aero_free, FlightStart* s) {
  FlightProblem p;
  const auto& held = s->held;
  auto held_of = [&](const double* block) {
    const auto it = held.find(block);
    return it == held.end() ? std::vector<int>{} : it->second;
  };
  p.problem = std::make_unique<ceres::Problem>();
  for (std::size_t f = 0; f < flights.size(); ++f) {
    const FlightMeasurements& fl = flights[f];
    FlightBlocks& b = (*fb)[f];
    const int n_seg = static_cast<int>(b.states.size());
    for (int k = 0; k < n_seg; ++k) {
      auto* m = new SegmentModel;
      m->flight = &fl;
      m->free = &free;
      m->tie_yaw_to_pitch = o.tie_yaw_to_pitch;
      m->density_free = o.density_scale;
      if (FreeWindComponents(o) > 0) {
        m->wind_free = o.wind_free;
        m->wind_nodes = static_cast<int>(o.wind_altitude_m.size());
      }
      if (!o.imu.AtCentreOfMassInBodyAxes()) m->imu = &o.imu;
      m->static_source = StaticSourceOf(o);
      m->static_k_free = o.static_k_free;
      m->static_k_held = b.static_k;
      m->gnss_latency_free = o.gnss_latency_free;
      m->gnss_latency_held_s = b.gnss_latency;
      m->integration = o.integration;
      m->jacobian_integration = JacobianSettings(o);
      m->t_start_s = b.segment_start_s[k];
      m->with_end_state = k + 1 < n_seg;
      m->t_end_s = m->with_end_state ? b.segment_start_s[k + 1] : fl.samples.back().t_s;
      for (std::size_t s = 0; s < fl.samples.size(); ++s) {
        const double t = fl.samples[s].t_s;
        const bool inside =
            t >= m->t_start_s && (m->with_end_state ? t < m->t_end_s : t <= m->t_end_s);
        if (!inside) continue;
        bool any = false;
        for (int c = 0; c < kFlightChannels; ++c)
          if (fitted[f][c] && fl.samples[s].present[c]) {
            m->outputs.push_back({static_cast<int>(s), c});
            any = true;
          }
        if (any) m->samples.push_back(static_cast<int>(s));
      }
      auto* cost = new SegmentCost(m, o.gyro_bias, o.accel_bias, o.imu.gyro_scale_free,
                                   o.imu.accel_scale_free);
      std::vector<double*> blocks = {b.states[k].data()};
      for (auto& a : *aero) blocks.push_back(a.data());
      if (o.density_scale) blocks.push_back(&b.density);
      for (int c = 0; c < 3 && FreeWindComponents(o) > 0; ++c)
        if (o.wind_free[c]) blocks.push_back(b.wind[c].data());
      if (m->imu && o.imu.gyro_time_offset.free) blocks.push_back(&b.gyro_time_offset_s);
      if (m->imu && o.imu.accel_time_offset.free) blocks.push_back(&b.accel_time_offset_s);
      if (o.static_k_free) blocks.push_back(b.static_k.data());
      if (o.gnss_latency_free) blocks.push_back(&b.gnss_latency);
      if (o.gyro_bias) blocks.push_back(b.gyro.data());
      if (o.accel_bias) blocks.push_back(b.accel.data());
      if (o.imu.gyro_scale_free) blocks.push_back(b.gyro_scale.data());
      if (o.imu.accel_scale_free) blocks.push_back(b.accel_scale.data());
      if (m->with_end_state) blocks.push_back(b.states[k + 1].data());
      p.data_blocks.push_back(p.problem->AddResidualBlock(cost, nullptr, blocks));
      p.segments.push_back(cost);
    }
    for (int k = 0; k < n_seg; ++k) {
      // Held components of the first state: a subset of position, velocity and rates
      // (an attitude angle is held by a prior only; named_scalars.hpp).
      const std::vector<int> h = held_of(b.states[k].data());
      if (!h.empty())
        p.problem->SetManifold(
            b.states[k].data(),
            new ceres::ProductManifold<ceres::SubsetManifold, ceres::EigenQuaternionManifold>(
                ceres::SubsetManifold(9, h), ceres::EigenQuaternionManifold()));
      else
        p.problem->SetManifold(
            b.states[k].data(),
            new ceres::ProductManifold<ceres::EuclideanManifold<9>, ceres::EigenQuaternionManifold>(
                ceres::EuclideanManifold<9>(), ceres::EigenQuaternionManifold()));
    }
    // The wind's smoothness: as a Mach table's, over the nodes in altitude. Held
    // with the aero in a first stage (the states alone meet the data first).
    for (int c = 0; c < 3 && FreeWindComponents(o) > 0; ++c) {
      if (!o.wind_free[c]) continue;
      double* w = b.wind[c].data();
      if (o.wind_smoothness_m_s > 0.0) {
        auto rows = ProfileSmoothnessRows(o.wind_altitude_m, 1.0 / o.wind_smoothness_m_s);
        if (!rows.empty())
          p.problem->AddResidualBlock(
              new SmoothnessResidual(std::move(rows), static_cast<int>(o.wind_altitude_m.size())),
              nullptr, w);
      }
      if (!aero_free) p.problem->SetParameterBlockConstant(w);
    }
    // K and the latency are sensor parameters, as the biases: free in every stage.
    if (o.density_scale) {
      p.problem->SetParameterLowerBound(&b.density, 0, 0.2);
      p.problem->SetParameterUpperBound(&b.density, 0, 5.0);
      if (!aero_free) p.problem->SetParameterBlockConstant(&b.density);
    }
  }
  for (std::size_t f = 0; f < free.size(); ++f) {
    double* a = (*aero)[f].data();
    if (o.regularisation_weight > 0.0) {
      auto rows = SmoothnessRows(free[f], start, o.regularisation_weight);
      if (!rows.empty())
        p.problem->AddResidualBlock(
            new SmoothnessResidual(std::move(rows), static_cast<int>(free[f].terms.size())),
            nullptr, a);
    }
    if (!aero_free) {
      p.problem->SetParameterBlockConstant(a);
      continue;
    }
    for (std::size_t k = 0; k < free[f].terms.size(); ++k) {
      if (std::isfinite(free[f].lower[k]))
        p.problem->SetParameterLowerBound(a, k, free[f].lower[k]);
      if (std::isfinite(free[f].upper[k]))
        p.problem->SetParameterUpperBound(a, k, free[f].upper[k]);
    }
  }
  // Holds of the other blocks: a whole block constant, a part of one on a
  // SubsetManifold (the states' are in their product manifolds above).
  for (const auto& [block, h] : held) {
    p.held_count += static_cast<int>(h.size());
    double* b = const_cast<double*>(block);
    if (!p.problem->HasParameterBlock(b) || p.problem->HasManifold(b)) continue;
    const int size = p.problem->ParameterBlockSize(b);
    if (static_cast<int>(h.size()) == size)
      p.problem->SetParameterBlockConstant(b);
    else
      p.problem->SetManifold(b, new ceres::SubsetManifold(size, h));
  }
  // Priors: one residual row each, in its own block (prior_residual.hpp).
  std::vector<std::string> ids;
  for (const auto& fl : flights) ids.push_back(fl.id);
  const std::vector<NamedScalar> named = NamedScalars(ids, free, o, s);
  for (std::size_t i = 0; i < o.priors.size(); ++i) {
    const ParameterPrior& pr = o.priors[i];
    if (pr.held) continue;
    const NamedScalar* n = FindNamedScalar(named, pr.name);
    if (n == nullptr)
      throw std::invalid_argument("a prior on '" + pr.name +
                                  "', which is no parameter of the reconstruction");
    ceres::CostFunction* cost =
        n->euler ? EulerAnglePrior::Create(n->index, pr.value, pr.sigma)
                 : new ComponentPrior(n->block_size, n->index, n->sign, pr.value, pr.sigma);
    p.prior_blocks.push_back(
        {static_cast<int>(i), p.problem->AddResidualBlock(cost, nullptr, n->block), n->block});
  }
  return p;
}

}  // namespace

FlightStart StartFlights(const std::vector<FlightMeasurements>& flights_in,
                         const dynamics::AeroDatabase<double>& start,
                         const std::vector<FreeCoefficient>& free, const ReconstructOptions& o) {
  FlightStart st;
  st.flights = flights_in;
  std::vector<FlightMeasurements>& flights = st.flights;
  for (auto& f : flights) {
    f.model.aero = start;
    f.model.scale_density = o.density_scale;
  }
  // The channels fitted: those present in each flight.
  std::vector<std::array<bool, kFlightChannels>> fitted(flights.size());
  for (std::size_t f = 0; f < flights.size(); ++f)
    for (const auto& s : flights[f].samples)
      for (int c = 0; c < kFlightChannels; ++c) fitted[f][c] = fitted[f][c] || s.present[c];

  // Segment starts and initial states.
  std::vector<FlightBlocks> fb(flights.size());
  for (std::size_t f = 0; f < flights.size(); ++f) {
    const auto& fl = flights[f];
    const double t0 = fl.samples.front().t_s, t1 = fl.samples.back().t_s;
    const int n_seg = std::max(1, o.segments);
    for (int k = 0; k < n_seg; ++k) fb[f].segment_start_s.push_back(t0 + (t1 - t0) * k / n_seg);
    // The guesses read body rates: a mounted IMU's gyros rotated into body axes.
    const bool rotated = o.imu.body_from_sensor != Eigen::Matrix3d::Identity();
    const FlightMeasurements body_rates =
        rotated ? GyrosInBodyAxes(fl, o.imu) : FlightMeasurements{};
    const FlightMeasurements& guess_data = rotated ? body_rates : fl;
    std::vector<dynamics::QuaternionState<double>> guesses;
    if (o.strapdown) {
      // From the rail, over the rows before the fitted window too, with the IMU's
      // readings in body axes (the lever arm is not undone: on the rail and in a
      // coast its omega terms are far below the accelerometers' noise).
      if (std::string why; !o.strapdown->IsValid(&why))
        throw std::invalid_argument("the strapdown start: " + why);
      StrapdownOptions sd_options = *o.strapdown;
      sd_options.until_s = t1;  // up to the window's end, aided over the window
      sd_options.aiding_from_s = t0;
      const std::vector<FlightSample> imu_body =
          ImuInBodyAxes(fl.start_samples.empty() ? fl.samples : fl.start_samples, o.imu);
      const StrapdownResult sd = StrapdownFromRail(imu_body, fl.model.gravity.g_m_s2, sd_options);
      if (sd.points.empty())
        throw std::invalid_argument("flight " + fl.id +
                                    ": the strapdown start needs samples with all six IMU "
                                    "channels (p, q, r, ax, ay, az)");
      for (double t : fb[f].segment_start_s) guesses.push_back(sd.StateAt(t));
      // The strapdown's biases are in body axes; the fit's in the sensor's.
      const Eigen::Vector3d gyro_sensor =
          o.imu.body_from_sensor.transpose() *
          Eigen::Vector3d(sd.gyro_bias_rad_s[0], sd.gyro_bias_rad_s[1], sd.gyro_bias_rad_s[2]);
      const Eigen::Vector3d accel_sensor =
          o.imu.body_from_sensor.transpose() *
          Eigen::Vector3d(sd.accel_bias_m_s2[0], sd.accel_bias_m_s2[1], sd.accel_bias_m_s2[2]);
      for (int a = 0; a < 3; ++a) {
        if (o.gyro_bias) fb[f].gyro[a] = gyro_sensor[a];
        if (o.accel_bias) fb[f].accel[a] = accel_sensor[a];
      }
    }
    const dynamics::QuaternionState<double> x0 = o.strapdown ? guesses.front()
                                                 : (o.has_initial_guess && f == 0)
                                                     ? o.initial_guess
                                                     : InitialFlightGuess(guess_data);
    if (o.strapdown) {
      // The segment starts are the strapdown's (above).
    } else if (o.segment_states_from_data) {
      guesses = SegmentGuessesFromData(guess_data, x0, fb[f].segment_start_s);
    } else {
      // One integration of the starting model from x0: the segments start on the
      // single-shooting trajectory.
      dynamics::SimulationSettings s;
      s.integrator = dynamics::IntegratorKind::kDop853;
      s.relative_tolerance = o.integration.relative_tolerance;
      s.absolute_tolerance = o.integration.absolute_tolerance;
      dynamics::OutputPlan plan;
      plan.stop_at_ground = false;
      plan.t_end_s = fb[f].segment_start_s.back();
      plan.times_s = fb[f].segment_start_s;
      const auto r = dynamics::Simulate(fl.model, t0, x0, plan, s);
      for (const auto& smp : r.samples)
        if (smp.kind == dynamics::SampleKind::kTime) guesses.push_back(smp.x);
      while (guesses.size() < fb[f].segment_start_s.size()) guesses.push_back(x0);
    }
    for (const auto& g : guesses) {
      std::array<double, kStateSize> a;
      for (int i = 0; i < kStateSize; ++i) a[i] = g[i];
      fb[f].states.push_back(a);
    }
    fb[f].density = o.density_scale_initial;
    fb[f].gyro_time_offset_s = o.imu.gyro_time_offset.value_s;
    fb[f].accel_time_offset_s = o.imu.accel_time_offset.value_s;
    fb[f].static_k = o.static_k_initial;
    fb[f].static_k.resize(static_cast<std::size_t>(StaticSourceOf(o).KCount()),
                          o.static_k_initial.empty() ? 0.0 : o.static_k_initial.back());
    fb[f].gnss_latency = o.gnss_latency_initial_s;
    if (FreeWindComponents(o) > 0) {
      // The flight's wind becomes the profile on the estimated nodes, started at its
      // own values there (zero without one); SegmentModel overwrites the free ones.
      dynamics::Wind<double> profile;
      profile.altitude_m = o.wind_altitude_m;
      std::vector<double>* columns[3] = {&profile.north_m_s, &profile.east_m_s, &profile.down_m_s};
      for (double h : o.wind_altitude_m) {
        const dynamics::Vec3<double> w =
            flights[f].model.wind.IsZero() ? dynamics::Vec3<double>::Zero()
                                           : flights[f].model.wind.Evaluate(h).velocity_planet_m_s;
        for (int c = 0; c < 3; ++c) columns[c]->push_back(w[c]);
      }
      for (int c = 0; c < 3; ++c)
        if (o.wind_free[c]) fb[f].wind[c] = *columns[c];
      flights[f].model.wind = std::move(profile);
    }
  }
  st.fitted = std::move(fitted);
  st.blocks = std::move(fb);
  for (const auto& f : free) st.aero.push_back(f.initial);
  st.held = ApplyHolds(free, o, &st);
  return st;
}

FlightProblem SolveFlights(const std::vector<FreeCoefficient>& free,
                           const dynamics::AeroDatabase<double>& start, const ReconstructOptions& o,
                           FlightStart* s, ceres::Solver::Summary* summary,
                           ReconstructResult* res) {
  // (The accelerometers see C_A and the static moment directly, so holding a
  // database 30 % off while the states move only drags the states away from the
  // data; measured on cases/capsule_descent.)
  FlightProblem p;
  for (int stage = o.states_first ? 0 : 1; stage < 2; ++stage) {
    const bool aero_free = stage == 1;
    p = Build(s->flights, free, o, s->fitted, &s->blocks, &s->aero, start, aero_free, s);
    ceres::Solver::Options so;
    // The Jacobian is block-sparse (each segment sees its own state, the next one,
    // and the shared terms): sparse Cholesky of J^T J when a sparse library is
    // there; dense QR otherwise.
    so.linear_solver_type = ceres::DENSE_QR;
    if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
      so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
      so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      so.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    }
    so.max_num_iterations = o.max_iterations;
    so.function_tolerance = aero_free ? o.function_tolerance : 1e-6;
    so.gradient_tolerance = o.gradient_tolerance;
    so.parameter_tolerance = o.parameter_tolerance;
    so.num_threads = ThreadCount(o.threads);
    so.logging_type = ceres::SILENT;
    ApplyTrustRegion(o.trust_region, &so);
    ProgressPrinter printer(aero_free ? "all" : "states");
    if (o.progress) so.callbacks.push_back(&printer);
    ThrowIfCancelled();  // before a stage, not only after it
    JobControlCallback control(aero_free ? "all" : "states");
    so.callbacks.push_back(&control);
    ceres::Solve(so, p.problem.get(), summary);
    ThrowIfCancelled();
    AddSolverSummary(*summary, res);
    if (summary->termination_type == ceres::FAILURE) break;
  }
  return p;
}

}  // namespace aerofit::estimation

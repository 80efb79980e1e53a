// The reconstruction's problem: the flights' segments and their starting states,
// the Ceres problem of segment costs, continuity and smoothing, and its solve.
#include <ceres/product_manifold.h>

#include <cmath>

#include "dynamics/simulate.hpp"
#include "estimation/flight_stages.hpp"
#include "estimation/parallel_for.hpp"
#include "estimation/progress_printer.hpp"
#include "estimation/smoothness_residual.hpp"
#include "estimation/solver_totals.hpp"
#include "estimation/term_bounds.hpp"
#include "estimation/trust_region.hpp"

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
                    const dynamics::AeroDatabase<double>& start, bool aero_free) {
  FlightProblem p;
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
      auto* cost = new SegmentCost(m, o.gyro_bias, o.accel_bias);
      std::vector<double*> blocks = {b.states[k].data()};
      for (auto& a : *aero) blocks.push_back(a.data());
      if (o.density_scale) blocks.push_back(&b.density);
      for (int c = 0; c < 3 && FreeWindComponents(o) > 0; ++c)
        if (o.wind_free[c]) blocks.push_back(b.wind[c].data());
      if (o.static_k_free) blocks.push_back(b.static_k.data());
      if (o.gnss_latency_free) blocks.push_back(&b.gnss_latency);
      if (o.gyro_bias) blocks.push_back(b.gyro.data());
      if (o.accel_bias) blocks.push_back(b.accel.data());
      if (m->with_end_state) blocks.push_back(b.states[k + 1].data());
      p.data_blocks.push_back(p.problem->AddResidualBlock(cost, nullptr, blocks));
      p.segments.push_back(cost);
    }
    for (int k = 0; k < n_seg; ++k)
      p.problem->SetManifold(
          b.states[k].data(),
          new ceres::ProductManifold<ceres::EuclideanManifold<9>, ceres::EigenQuaternionManifold>(
              ceres::EuclideanManifold<9>(), ceres::EigenQuaternionManifold()));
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
    const dynamics::QuaternionState<double> x0 =
        (o.has_initial_guess && f == 0) ? o.initial_guess : InitialFlightGuess(fl);
    std::vector<dynamics::QuaternionState<double>> guesses;
    if (o.segment_states_from_data) {
      guesses = SegmentGuessesFromData(fl, x0, fb[f].segment_start_s);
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
    p = Build(s->flights, free, o, s->fitted, &s->blocks, &s->aero, start, aero_free);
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
    ceres::Solve(so, p.problem.get(), summary);
    AddSolverSummary(*summary, res);
    if (summary->termination_type == ceres::FAILURE) break;
  }
  return p;
}

}  // namespace aerofit::estimation

// The range fit's start: linear theory, the coefficients it starts, each shot's
// starting state; and which terms the data can see at all.
#include <cmath>
#include <limits>

#include "aerofit/estimation/linear/linear_reduction.hpp"
#include "estimation/linear/linear_start.hpp"
#include "estimation/range/initial_state.hpp"
#include "estimation/range/range_stages.hpp"
#include "estimation/toolkit/parallel_for.hpp"

namespace aerofit::estimation {

namespace {

/// Curves that act on the roll rate only (a rolling moment): the data see them
/// directly only through phi.
bool RollOnly(CurveId id) {
  return id == CurveId::kClp || id == CurveId::kCl0T || id == CurveId::kCl;
}

/// Sum of squared residuals of one shot flown from `x0` with the free terms at their
/// starting values, over its first `fraction` of stations (infinite if the flight
/// fails).
double StartCost(const ShotMeasurements& shot, const std::vector<FreeCoefficient>& free,
                 const dynamics::QuaternionState<double>& x0, const FitOptions& o,
                 double fraction) {
  const int last = LastStationOfArc(static_cast<int>(shot.stations.size()), fraction);
  ShotResidual f{&shot, &free, o.tie_yaw_to_pitch, o.integration, last, MakeLoss(o)};
  f.non_rolling = FliesNonRolling(shot, x0[6], o.frame, o.tie_yaw_to_pitch);
  std::vector<const double*> p = {x0.data()};
  for (const auto& c : free) p.push_back(c.initial.data());
  std::vector<double> r(f.NumResiduals());
  if (!f(p.data(), r.data())) return std::numeric_limits<double>::infinity();
  double sum = 0;
  for (double v : r) sum += v * v;
  return std::isfinite(sum) ? sum : std::numeric_limits<double>::infinity();
}

/// The shot's starting state: the linear-theory reduction's (docs/linear-theory.md),
/// where it finds an epicyclic motion and flies closer to the first quarter of the
/// data than the quadratic guess; else the quadratic through the first stations.
dynamics::QuaternionState<double> StartingState(const ShotMeasurements& shot,
                                                const LinearReduction& lin,
                                                const std::vector<FreeCoefficient>& free,
                                                const FitOptions& o) {
  const auto quadratic = InitialStateFromData(shot, o.initial_guess_stations);
  if (o.initial_state != InitialStateSource::kLinearTheory) return quadratic;
  if (!lin.has_initial_state || !lin.epicyclic) return quadratic;
  const double fraction = 0.25;
  return StartCost(shot, free, lin.initial_state, o, fraction) <
                 StartCost(shot, free, quadratic, o, fraction)
             ? lin.initial_state
             : quadratic;
}

}  // namespace

RangeStart StartShots(const std::vector<ShotMeasurements>& shots_in,
                      const dynamics::AeroDatabase<double>& start,
                      const std::vector<FreeCoefficient>& free_in, const FitOptions& o,
                      FitResult* res) {
  RangeStart s;
  s.free = free_in;
  s.shots = shots_in;
  for (auto& shot : s.shots) shot.model.aero = start;
  const int threads = ThreadCount(o.threads);
  std::vector<LinearReduction> reductions(s.shots.size());
  const bool linear = o.initial_state == InitialStateSource::kLinearTheory;
  if (linear)
    ParallelFor(static_cast<int>(s.shots.size()), threads,
                [&](int i) { reductions[i] = ReduceShot(s.shots[i]); });
  if (linear && o.coefficients_from_linear_theory)
    res->start_notes = StartFromLinearTheory(start, reductions, &s.free);
  res->free = s.free;
  for (const auto& f : s.free) s.blocks.aero.push_back(f.initial);
  s.blocks.states.resize(s.shots.size());
  ParallelFor(static_cast<int>(s.shots.size()), threads, [&](int i) {
    auto x0 = StartingState(s.shots[i], reductions[i], s.free, o);
    // A roll-less shot starts at its given spin (a twist's p0 = 2 pi V0 / twist at
    // the starting speed; the hold or prior keeps p/V so while V0 is fitted).
    const GivenSpin& spin = s.shots[i].spin;
    if (spin.Given() && !MeasuresRoll(s.shots[i])) x0[6] = spin.P0(x0.segment<3>(3).norm());
    for (int k = 0; k < kRangeStateSize; ++k) s.blocks.states[i][k] = x0[k];
    s.shots[i].non_rolling = FliesNonRolling(s.shots[i], x0[6], o.frame, o.tie_yaw_to_pitch);
  });
  for (const auto& shot : s.shots) res->non_rolling.push_back(shot.non_rolling);
  res->linear_theory = std::move(reductions);
  return s;
}

RangeStructure StructureOf(const std::vector<ShotMeasurements>& shots,
                           const std::vector<FreeCoefficient>& free) {
  RangeStructure st;
  bool roll_measured = false;
  for (const auto& s : shots) {
    st.shot_measures_roll.push_back(MeasuresRoll(s));
    st.shot_spin_held.push_back(!st.shot_measures_roll.back() && s.spin.Held());
    roll_measured = roll_measured || st.shot_measures_roll.back();
  }
  st.structural.assign(free.size(), false);
  for (std::size_t f = 0; f < free.size(); ++f)
    st.structural[f] = !roll_measured && RollOnly(free[f].curve);
  st.aero_column.assign(free.size(), -1);
  int columns = kRangeStateTangent * static_cast<int>(shots.size());
  for (std::size_t f = 0; f < free.size(); ++f)
    if (!st.structural[f]) {
      st.aero_column[f] = columns;
      columns += static_cast<int>(free[f].terms.size());
    }
  return st;
}

std::vector<double*> AnalysisOrder(const StageProblem& p, const RangeStructure& structure) {
  std::vector<double*> order = p.state_blocks;
  for (std::size_t f = 0; f < structure.structural.size(); ++f)
    if (!structure.structural[f]) order.push_back(p.aero_blocks[f]);
  return order;
}

}  // namespace aerofit::estimation

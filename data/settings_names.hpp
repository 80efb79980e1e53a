// The names of the simulation choices as written in case files and summaries
// (docs/case-format.md, "settings"), one table each, so that reader and writers agree.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "aerofit/dynamics/aero_database.hpp"
#include "aerofit/dynamics/simulation_settings.hpp"

namespace aerofit::data {

template <typename E>
using NameTable = std::vector<std::pair<std::string, E>>;

const NameTable<dynamics::AttitudeForm>& AttitudeNames();      // quaternion, euler
const NameTable<dynamics::Formulation>& FormulationNames();    // exact, implicit, ...
const NameTable<dynamics::IntegratorKind>& IntegratorNames();  // dopri5, rk4, ...
const NameTable<dynamics::RateNondim>& RateNondimNames();      // D/2V, D/V
const NameTable<dynamics::DampingRates>& DampingRatesNames();  // non_rolling, body_axes
const NameTable<dynamics::StaticModel>& StaticModelNames();    // axisymmetric, body_axes

/// The name of `value` in `table` ("?" if absent, which a complete table never is).
template <typename E>
std::string NameOf(const NameTable<E>& table, E value) {
  for (const auto& [name, v] : table)
    if (v == value) return name;
  return "?";
}

}  // namespace aerofit::data

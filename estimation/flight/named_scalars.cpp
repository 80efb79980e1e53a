#include "estimation/flight/named_scalars.hpp"

#include <algorithm>
#include <stdexcept>

namespace aerofit::estimation {

std::vector<NamedScalar> NamedScalars(const std::vector<std::string>& ids,
                                      const std::vector<FreeCoefficient>& free,
                                      const ReconstructOptions& o, FlightStart* s) {
  std::vector<NamedScalar> all;
  auto add = [&](std::string name, double* block, int size, int index, double sign = 1.0,
                 bool euler = false, bool state = false) {
    all.push_back({std::move(name), block, size, index, sign, euler, state});
  };
  for (std::size_t f = 0; f < free.size(); ++f)
    for (std::size_t k = 0; k < free[f].terms.size(); ++k)
      add(free[f].Name(k), s ? s->aero[f].data() : nullptr, static_cast<int>(free[f].terms.size()),
          static_cast<int>(k));
  for (std::size_t f = 0; f < ids.size(); ++f) {
    const std::string& id = ids[f];
    FlightBlocks* b = s ? &s->blocks[f] : nullptr;
    // The names the covariance gives them (estimation/flight/flight_estimates.cpp).
    if (o.gyro_bias)
      for (int a = 0; a < 3; ++a)
        add(id + " gyro bias " + "pqr"[a] + "_rad_s", b ? b->gyro.data() : nullptr, 3, a);
    if (o.accel_bias)
      for (int a = 0; a < 3; ++a)
        add(id + " accel bias " + "xyz"[a] + "_m_s2", b ? b->accel.data() : nullptr, 3, a);
    if (o.density_scale) add(id + " density scale", b ? &b->density : nullptr, 1, 0);
    const int nodes = static_cast<int>(o.wind_altitude_m.size());
    for (int c = 0; c < 3 && FreeWindComponents(o) > 0; ++c)
      if (o.wind_free[c])
        for (int k = 0; k < nodes; ++k)
          add(WindNodeName(id, c, o.wind_altitude_m[k]), b ? b->wind[c].data() : nullptr, nodes, k);
    // The first segment's state at the first sample: position (planet axes, and the
    // altitude h = -z), velocity (body axes u, v, w), rates, Euler angles of T_BP.
    double* x0 = b ? b->states[0].data() : nullptr;
    const std::string p = id + " initial ";
    constexpr int n = kFlightStateSize;
    add(p + "x_m", x0, n, 0, 1.0, false, true);
    add(p + "y_m", x0, n, 1, 1.0, false, true);
    add(p + "z_m", x0, n, 2, 1.0, false, true);
    add(p + "altitude_m", x0, n, 2, -1.0, false, true);
    for (int a = 0; a < 3; ++a)
      add(p + "uvw"[a] + "_m_s", x0, n, dynamics::kVelocityIndex + a, 1.0, false, true);
    for (int a = 0; a < 3; ++a)
      add(p + "pqr"[a] + "_rad_s", x0, n, dynamics::kRateIndex + a, 1.0, false, true);
    add(p + "phi_rad", x0, n, 0, 1.0, true, true);
    add(p + "theta_rad", x0, n, 1, 1.0, true, true);
    add(p + "psi_rad", x0, n, 2, 1.0, true, true);
  }
  return all;
}

const NamedScalar* FindNamedScalar(const std::vector<NamedScalar>& all, const std::string& name) {
  for (const NamedScalar& n : all)
    if (n.name == name) return &n;
  return nullptr;
}

std::map<const double*, std::vector<int>> ApplyHolds(const std::vector<FreeCoefficient>& free,
                                                     const ReconstructOptions& o, FlightStart* s) {
  std::map<const double*, std::vector<int>> held;
  std::vector<std::string> ids;
  for (const auto& f : s->flights) ids.push_back(f.id);
  const std::vector<NamedScalar> all = NamedScalars(ids, free, o, s);
  for (const ParameterPrior& p : o.priors) {
    if (!p.held) continue;
    const NamedScalar* n = FindNamedScalar(all, p.name);
    if (n == nullptr || n->euler)
      throw std::invalid_argument("cannot hold '" + p.name +
                                  "': not a holdable parameter of the reconstruction");
    n->block[n->index] = p.value / n->sign;
    std::vector<int>& h = held[n->block];
    if (std::find(h.begin(), h.end(), n->index) == h.end()) h.push_back(n->index);
  }
  for (auto& [block, h] : held) std::sort(h.begin(), h.end());
  return held;
}

std::vector<PriorTarget> PriorTargets(const std::vector<FlightMeasurements>& flights,
                                      const std::vector<FreeCoefficient>& free,
                                      const ReconstructOptions& o) {
  std::vector<std::string> ids;
  for (const auto& f : flights) ids.push_back(f.id);
  std::vector<PriorTarget> out;
  for (const NamedScalar& n : NamedScalars(ids, free, o, nullptr))
    out.push_back({n.name, !n.euler});
  return out;
}

}  // namespace aerofit::estimation

#include "aerofit/data/trajectory_writer.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/numbers.hpp"
#include "dynamics/derived.hpp"

namespace aerofit::data {
namespace {

constexpr int kDigits = 15;

const char* EventName(dynamics::SampleKind k) {
  switch (k) {
    case dynamics::SampleKind::kTime:
      return "time";
    case dynamics::SampleKind::kStation:
      return "station";
    case dynamics::SampleKind::kGround:
      return "ground";
    case dynamics::SampleKind::kEnd:
      return "end";
    case dynamics::SampleKind::kStart:
      return "start";
  }
  return "?";
}

bool SameTime(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(a)); }

}  // namespace

const std::vector<std::string>& TrajectoryColumns() {
  static const std::vector<std::string> kColumns = {"t_s",
                                                    "x_m",
                                                    "y_m",
                                                    "z_m",
                                                    "h_m",
                                                    "u_m_s",
                                                    "v_m_s",
                                                    "w_m_s",
                                                    "p_deg_s",
                                                    "q_deg_s",
                                                    "r_deg_s",
                                                    "e1",
                                                    "e2",
                                                    "e3",
                                                    "e4",
                                                    "psi_deg",
                                                    "theta_deg",
                                                    "phi_deg",
                                                    "alpha_deg",
                                                    "beta_deg",
                                                    "alpha_t_deg",
                                                    "phi_alpha_t_deg",
                                                    "alpha_dot_deg_s",
                                                    "beta_dot_deg_s",
                                                    "gamma_deg",
                                                    "V_m_s",
                                                    "mach",
                                                    "q_inf_pa",
                                                    "rho_kg_m3",
                                                    "wind_north_m_s",
                                                    "wind_east_m_s",
                                                    "wind_down_m_s",
                                                    "u_air_m_s",
                                                    "v_air_m_s",
                                                    "w_air_m_s",
                                                    "event"};
  return kColumns;
}

TrajectoryTable MakeTrajectoryTable(const dynamics::VehicleModel<double>& model,
                                    const dynamics::SimulationResult& result) {
  TrajectoryTable table;
  table.values.resize(TrajectoryColumns().size() - 1);
  const auto& samples = result.samples;
  for (auto& column : table.values) column.reserve(samples.size());
  table.events.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    if (s.kind == dynamics::SampleKind::kEnd && i > 0 && SameTime(s.t_s, samples[i - 1].t_s))
      continue;
    const dynamics::FlightQuantities<double> f =
        dynamics::ComputeFlightQuantities(model, s.x, s.t_s);
    const double values[] = {s.t_s,
                             s.x[0],
                             s.x[1],
                             s.x[2],
                             f.altitude_m,
                             s.x[3],
                             s.x[4],
                             s.x[5],
                             s.x[6] * kDegPerRad,
                             s.x[7] * kDegPerRad,
                             s.x[8] * kDegPerRad,
                             s.x[9],
                             s.x[10],
                             s.x[11],
                             s.x[12],
                             f.euler.psi_rad * kDegPerRad,
                             f.euler.theta_rad * kDegPerRad,
                             f.euler.phi_rad * kDegPerRad,
                             f.alpha_rad * kDegPerRad,
                             f.beta_rad * kDegPerRad,
                             f.alpha_total_rad * kDegPerRad,
                             f.phi_alpha_total_rad * kDegPerRad,
                             f.alpha_dot_rad_s * kDegPerRad,
                             f.beta_dot_rad_s * kDegPerRad,
                             f.flight_path_angle_rad * kDegPerRad,
                             f.airspeed_m_s,
                             f.mach,
                             f.dynamic_pressure_pa,
                             f.density_kg_m3,
                             f.wind_planet_m_s[0],
                             f.wind_planet_m_s[1],
                             f.wind_planet_m_s[2],
                             f.air_velocity_body_m_s[0],
                             f.air_velocity_body_m_s[1],
                             f.air_velocity_body_m_s[2]};
    static_assert(std::size(values) + 1 == 36, "one value per column but the event");
    for (std::size_t c = 0; c < std::size(values); ++c) table.values[c].push_back(values[c]);
    table.events.emplace_back(EventName(s.kind));
  }
  return table;
}

std::string TrajectoryCsv(const TrajectoryTable& table) {
  std::string csv;
  for (const std::string& c : TrajectoryColumns()) csv += (csv.empty() ? "" : ",") + c;
  csv += "\n";
  for (std::size_t row = 0; row < table.rows(); ++row) {
    for (const auto& column : table.values) csv += FormatG(column[row], kDigits) + ",";
    csv += table.events[row];
    csv += "\n";
  }
  return csv;
}

std::string TrajectoryCsv(const dynamics::VehicleModel<double>& model,
                          const dynamics::SimulationResult& result) {
  return TrajectoryCsv(MakeTrajectoryTable(model, result));
}

void WriteTrajectory(const std::string& path, const dynamics::VehicleModel<double>& model,
                     const dynamics::SimulationResult& result) {
  WriteFileAtomically(path, TrajectoryCsv(model, result));
}

}  // namespace aerofit::data

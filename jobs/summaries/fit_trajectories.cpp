#include "aerofit/jobs/summaries/fit_trajectories.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "aerofit/data/numbers.hpp"
#include "aerofit/data/range_data.hpp"
#include "aerofit/dynamics/rotation.hpp"
#include "aerofit/dynamics/simulate.hpp"
#include "dynamics/derived.hpp"
#include "dynamics/wind_angles.hpp"

namespace aerofit::jobs {
namespace {

namespace fs = std::filesystem;

using enum dynamics::RangeChannel;

void AppendRow(std::string* csv, const std::vector<std::string>& cells) {
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (k) csv->push_back(',');
    csv->append(cells[k]);
  }
  csv->push_back('\n');
}

std::string Header(const std::vector<std::string>& columns) {
  std::string s;
  AppendRow(&s, columns);
  return s;
}

// The sample times: every station time, and kTrajectorySubdivisions - 1 evenly
// spaced times in each interval between stations. `station_at[i]` is the index of
// the station sampled at times[i], or -1.
void SampleTimes(const data::RangeShotData& d, std::vector<double>* times,
                 std::vector<int>* station_at) {
  const auto& st = d.stations;
  for (std::size_t k = 0; k < st.size(); ++k) {
    times->push_back(st[k].t_s);
    station_at->push_back(static_cast<int>(k));
    if (k + 1 == st.size()) break;
    const double t0 = st[k].t_s, t1 = st[k + 1].t_s;
    for (int j = 1; j < kTrajectorySubdivisions; ++j) {
      times->push_back(t0 + (t1 - t0) * j / kTrajectorySubdivisions);
      station_at->push_back(-1);
    }
  }
}

}  // namespace

const std::vector<std::string>& TrajectoryFileColumns() {
  static const std::vector<std::string> kColumns = {
      "t_s",           "station",         "x_m",     "y_m",       "z_m",       "vx_planet_m_s",
      "vy_planet_m_s", "vz_planet_m_s",   "V_m_s",   "mach",      "alpha_deg", "beta_deg",
      "alpha_t_deg",   "phi_alpha_t_deg", "phi_deg", "theta_deg", "psi_deg",   "p_deg_s",
      "q_deg_s",       "r_deg_s"};
  return kColumns;
}

const std::vector<std::string>& StationsFileColumns() {
  static const std::vector<std::string> kColumns = {"shot",
                                                    "station",
                                                    "line",
                                                    "t_s",
                                                    "measured_x_m",
                                                    "measured_phi_deg",
                                                    "measured_theta_deg",
                                                    "measured_psi_deg",
                                                    "phi_measured",
                                                    "measured_alpha_deg",
                                                    "measured_beta_deg",
                                                    "measured_alpha_t_deg",
                                                    "simulated_x_m",
                                                    "simulated_alpha_deg",
                                                    "simulated_beta_deg",
                                                    "simulated_alpha_t_deg",
                                                    "vx_planet_m_s",
                                                    "vy_planet_m_s",
                                                    "vz_planet_m_s"};
  return kColumns;
}

ShotTrajectory FlyShotTrajectory(const data::FitShot& shot,
                                 const dynamics::AeroDatabase<double>& aero, double t0_s,
                                 const dynamics::QuaternionState<double>& x0,
                                 const dynamics::SimulationSettings& settings) {
  dynamics::VehicleModel<double> model = shot.model;
  model.aero = aero;
  dynamics::OutputPlan plan;
  plan.stop_at_ground = false;  // as the fit and replay
  std::vector<int> station_at;
  SampleTimes(shot.data, &plan.times_s, &station_at);
  plan.t_end_s = plan.times_s.back();
  const dynamics::SimulationResult result = dynamics::Simulate(model, t0_s, x0, plan, settings);
  if (!result.ok())
    throw std::runtime_error("integration failed at t = " + data::FormatG(result.t_final_s, 9) +
                             " s: " + result.termination);
  std::vector<const dynamics::QuaternionState<double>*> at(plan.times_s.size(), nullptr);
  for (const auto& smp : result.samples)
    if (smp.kind == dynamics::SampleKind::kTime && smp.index >= 0 &&
        smp.index < static_cast<int>(at.size()))
      at[smp.index] = &smp.x;

  ShotTrajectory out;
  out.shot = shot.id;
  out.trajectory_csv = Header(TrajectoryFileColumns());
  out.stations_csv = Header(StationsFileColumns());
  for (std::size_t i = 0; i < at.size(); ++i) {
    if (!at[i])
      throw std::runtime_error("no sample at t = " + data::FormatG(plan.times_s[i], 9) + " s");
    const auto& x = *at[i];
    const dynamics::FlightQuantities<double> f = dynamics::ComputeFlightQuantities(model, x);
    const Eigen::Vector3d& vp = f.velocity_planet_m_s;
    const int k = station_at[i];
    AppendRow(&out.trajectory_csv, {data::CsvCell(plan.times_s[i]),
                                    k >= 0 ? std::to_string(shot.data.stations[k].station) : "",
                                    data::CsvCell(x[0]),
                                    data::CsvCell(x[1]),
                                    data::CsvCell(x[2]),
                                    data::CsvCell(vp[0]),
                                    data::CsvCell(vp[1]),
                                    data::CsvCell(vp[2]),
                                    data::CsvCell(f.airspeed_m_s),
                                    data::CsvCell(f.mach),
                                    data::CsvCell(f.alpha_rad * data::kDegPerRad),
                                    data::CsvCell(f.beta_rad * data::kDegPerRad),
                                    data::CsvCell(f.alpha_total_rad * data::kDegPerRad),
                                    data::CsvCell(f.phi_alpha_total_rad * data::kDegPerRad),
                                    data::CsvCell(f.euler.phi_rad * data::kDegPerRad),
                                    data::CsvCell(f.euler.theta_rad * data::kDegPerRad),
                                    data::CsvCell(f.euler.psi_rad * data::kDegPerRad),
                                    data::CsvCell(x[6] * data::kDegPerRad),
                                    data::CsvCell(x[7] * data::kDegPerRad),
                                    data::CsvCell(x[8] * data::kDegPerRad)});
    if (k < 0) continue;

    // The measured attitude against the simulated air-relative velocity:
    // v_air = T_BP^T (V_P - W_P).
    const data::RangeStation& m = shot.data.stations[k];
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const bool phi_measured = m.present[kRangePhi];
    double alpha = nan, beta = nan, alpha_t = nan;
    if (m.present[kRangeTheta] && m.present[kRangePsi]) {
      const double phi = phi_measured ? m.value[kRangePhi] : f.euler.phi_rad;
      const Eigen::Matrix3d t_bp =
          dynamics::BodyToPlanetFromEuler<double>(m.value[kRangePsi], m.value[kRangeTheta], phi);
      const Eigen::Vector3d v_body = t_bp.transpose() * (vp - f.wind_planet_m_s);
      const dynamics::WindAngles<double> w = dynamics::ComputeWindAngles<double>(v_body);
      alpha = w.alpha_rad * data::kDegPerRad;
      beta = w.beta_rad * data::kDegPerRad;
      alpha_t = w.alpha_total_rad * data::kDegPerRad;
    }
    auto measured = [&](int c, double scale) { return m.present[c] ? m.value[c] * scale : nan; };
    AppendRow(&out.stations_csv,
              {shot.id, std::to_string(m.station), std::to_string(m.line), data::CsvCell(m.t_s),
               data::CsvCell(measured(kRangeX, 1.0)),
               data::CsvCell(measured(kRangePhi, data::kDegPerRad)),
               data::CsvCell(measured(kRangeTheta, data::kDegPerRad)),
               data::CsvCell(measured(kRangePsi, data::kDegPerRad)), phi_measured ? "1" : "0",
               data::CsvCell(alpha), data::CsvCell(beta), data::CsvCell(alpha_t),
               data::CsvCell(x[0]), data::CsvCell(f.alpha_rad * data::kDegPerRad),
               data::CsvCell(f.beta_rad * data::kDegPerRad),
               data::CsvCell(f.alpha_total_rad * data::kDegPerRad), data::CsvCell(vp[0]),
               data::CsvCell(vp[1]), data::CsvCell(vp[2])});
  }
  return out;
}

std::vector<fs::path> ShotTrajectoryPaths(const fs::path& dir, const std::string& prefix,
                                          const data::FitCase& c) {
  std::vector<fs::path> paths;
  for (const data::FitShot& s : c.shots) {
    paths.push_back(dir / (prefix + "_trajectory_" + s.id + ".csv"));
    paths.push_back(dir / (prefix + "_stations_" + s.id + ".csv"));
  }
  return paths;
}

std::vector<fs::path> WriteShotTrajectories(const fs::path& dir, const std::string& prefix,
                                            const std::vector<ShotTrajectory>& shots,
                                            data::AtomicFileSet* files) {
  std::vector<fs::path> paths;
  for (const ShotTrajectory& s : shots) {
    paths.push_back(dir / (prefix + "_trajectory_" + s.shot + ".csv"));
    files->Write(paths.back().string(), s.trajectory_csv);
    paths.push_back(dir / (prefix + "_stations_" + s.shot + ".csv"));
    files->Write(paths.back().string(), s.stations_csv);
  }
  return paths;
}

}  // namespace aerofit::jobs

// Packing a study's samples into numbers and back, for a study run in parts (the MPI
// ranks of jobs/disperse_mpi.cpp gather them into one).
#include <stdexcept>
#include <string>

#include "aerofit/estimation/dispersion/monte_carlo.hpp"

namespace aerofit::estimation {

namespace {
std::size_t PackedSize(const MonteCarloStudy& run) {
  std::size_t n = static_cast<std::size_t>(run.aero_draws.cols());
  for (const DispersedShot& shot : run.shots) n += kShotDraws + shot.nominal.size() + 1;
  return n;
}
}  // namespace

std::vector<double> PackedSamples(const MonteCarloStudy& run) {
  std::vector<double> out;
  out.reserve(PackedSize(run) * static_cast<std::size_t>(run.Samples()));
  for (int s = 0; s < run.Samples(); ++s) {
    for (Eigen::Index k = 0; k < run.aero_draws.cols(); ++k) out.push_back(run.aero_draws(s, k));
    for (std::size_t j = 0; j < run.shots.size(); ++j) {
      const ShotDeviation& d = run.deviations[s][j];
      out.insert(out.end(), d.state.begin(), d.state.end());
      out.insert(out.end(), {d.density_scale, d.mass_scale, d.inertia_scale});
      out.insert(out.end(), d.centre_of_mass_m.begin(), d.centre_of_mass_m.end());
      out.insert(out.end(), d.wind_ned_m_s.begin(), d.wind_ned_m_s.end());
      const DispersedShot& shot = run.shots[j];
      const std::size_t n = shot.nominal.size();
      const auto first = shot.values.begin() + static_cast<std::ptrdiff_t>(s * n);
      out.insert(out.end(), first, first + static_cast<std::ptrdiff_t>(n));
      out.push_back(shot.alpha_t_max_deg[s]);
    }
  }
  return out;
}

void AppendPackedSamples(const std::vector<double>& packed, int count,
                         const std::vector<std::string>& failures, MonteCarloStudy* run) {
  const std::size_t per = PackedSize(*run);
  if (count < 0 || packed.size() != per * static_cast<std::size_t>(count))
    throw std::invalid_argument(
        "packed samples of another study: " + std::to_string(packed.size()) + " numbers for " +
        std::to_string(count) + " samples of " + std::to_string(per));
  const int before = run->Samples();
  const Eigen::Index p = run->aero_draws.cols();
  run->aero_draws.conservativeResize(before + count, p);
  const double* x = packed.data();
  for (int s = 0; s < count; ++s) {
    for (Eigen::Index k = 0; k < p; ++k) run->aero_draws(before + s, k) = *x++;
    std::vector<ShotDeviation> devs(run->shots.size());
    for (std::size_t j = 0; j < run->shots.size(); ++j) {
      ShotDeviation& d = devs[j];
      for (double& v : d.state) v = *x++;
      d.density_scale = *x++;
      d.mass_scale = *x++;
      d.inertia_scale = *x++;
      for (double& v : d.centre_of_mass_m) v = *x++;
      for (double& v : d.wind_ned_m_s) v = *x++;
      DispersedShot& shot = run->shots[j];
      shot.values.insert(shot.values.end(), x, x + shot.nominal.size());
      x += shot.nominal.size();
      shot.alpha_t_max_deg.push_back(*x++);
    }
    run->deviations.push_back(std::move(devs));
  }
  run->failures.insert(run->failures.end(), failures.begin(), failures.end());
}

}  // namespace aerofit::estimation

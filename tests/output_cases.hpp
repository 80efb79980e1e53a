// The capsule shot, its fit case and a snapshot of a folder, shared by the tests of
// what commands write (tests/app_output_guard_test.cpp, tests/app_output_set_test.cpp).
#pragma once

#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "aerofit/data/numbers.hpp"
#include "tests/app_run.hpp"

namespace aerofit::testing {

namespace fs = std::filesystem;

// A capsule shot flown level down-range (theta = alpha, psi = -beta), stations
// every 3 m to 30 m: a short shot, so that its fit takes a fraction of a second.
inline std::string ShotCase() {
  const double at = 10.0 * data::kRadPerDeg, pa = 30.0 * data::kRadPerDeg;
  const double alpha = std::atan2(std::sin(at) * std::cos(pa), std::cos(at));
  const double beta = std::asin(std::sin(at) * std::sin(pa));
  return "name: shot\n"
         "vehicle:\n"
         "  mass_kg: 0.092\n  ixx_kg_m2: 2.4e-6\n  iyy_kg_m2: 1.9e-6\n  izz_kg_m2: 1.9e-6\n"
         "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0.00025}\n"
         "environment:\n"
         "  gravity: {preset: earth}\n"
         "  atmosphere: {model: constant, rho_kg_m3: 0.5, speed_of_sound_m_s: 343.0}\n"
         "aero: capsule.aero.yaml\n"
         "initial_state:\n"
         "  position_m: {x_m: 0, y_m: 0, altitude_m: 3.0}\n"
         "  speed_m_s: 1000\n  alpha_t_deg: 10\n  phi_alpha_t_deg: 30\n"
         "  psi_deg: " +
         data::FormatExact(-beta / data::kRadPerDeg) +
         "\n  theta_deg: " + data::FormatExact(alpha / data::kRadPerDeg) +
         "\n  phi_deg: 0\n  p_deg_s: 300\n  q_deg_s: 0\n  r_deg_s: 0\n"
         "output:\n  t_end_s: 0.5\n  stations_x_m: [3, 6, 9, 12, 15, 18, 21, 24, 27, 30]\n"
         "  stop_after_last_station: true\n"
         "settings: {integrator: dop853, relative_tolerance: 1.0e-12, absolute_tolerance: "
         "1.0e-14}\n";
}

// A fit of C_A_T's c0 (truth 1.50) to the shot, from 20 % off; `aero` and `data`
// relative to the case file.
inline std::string FitCase(const std::string& aero, const std::string& data,
                           const std::string& extra_settings = "") {
  return "name: refit\n"
         "vehicle:\n"
         "  mass_kg: 0.092\n  ixx_kg_m2: 2.4e-6\n  iyy_kg_m2: 1.9e-6\n  izz_kg_m2: 1.9e-6\n"
         "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0.00025}\n"
         "environment:\n"
         "  gravity: {preset: earth}\n"
         "  atmosphere: {model: constant, rho_kg_m3: 0.5, speed_of_sound_m_s: 343.0}\n"
         "aero: " +
         aero +
         "\n"
         "free:\n"
         "  - coefficient: C_A_T\n    terms: [0]\n    initial: [1.8]\n"
         "settings:\n"
         "  function_tolerance: 1.0e-12\n  gradient_tolerance: 1.0e-12\n"
         "  parameter_tolerance: 1.0e-10\n" +
         extra_settings + "shots:\n  - id: s1\n    data: " + data + "\n";
}

// Every entry under `root`, not following links: a folder as "D", a link as "L"
// and its target, a FIFO as "P", a file as "F" and its bytes.
inline std::map<std::string, std::string> Snapshot(const fs::path& root) {
  std::map<std::string, std::string> s;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string key = fs::relative(e.path(), root).string();
    if (e.is_symlink())
      s[key] = "L" + fs::read_symlink(e.path()).string();
    else if (e.is_directory())
      s[key] = "D";
    else if (e.is_fifo())  // never opened: a read would wait for a writer
      s[key] = "P";
    else
      s[key] = "F" + Read(e.path());
  }
  return s;
}

}  // namespace aerofit::testing

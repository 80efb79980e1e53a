// NASA NESC atmospheric check-cases 02 (tumbling brick) and 03 (tumbling brick with
// rate damping), NASA/TM-2015-218675: aerofit's body rates and Euler angles over
// 30 s against the median of the reference tools; and 07 (sphere in a steady wind)
// and 08 (sphere in a wind shear): the wind's effect on the ground velocity (below).
//
// The reference data are not part of the project: they are read from
// $AEROFIT_NESC_DIR, or ../shared/checkcases/nesc beside the source tree; without
// them the test is skipped with a message.
//
// Tolerance, derived from what a flat non-rotating planet leaves out (see
// docs/decisions.md, "NESC check-cases on a flat planet"):
//  - The reference Euler angles are relative to the local north-east-down frame,
//    which turns about north at omega_E relative to inertial space; aerofit's planet
//    frame is inertial. A rotation delta = omega_E t about north changes the Euler
//    angles by (dpsi, dtheta, dphi) = delta (cos psi tan theta, -sin psi,
//    cos psi / cos theta) to first order. (Write the rotation vector (delta, 0, 0)
//    in planet axes as dpsi k + dtheta Rz(psi) j + dphi Rz(psi) Ry(theta) i and solve.)
//    So |dphi| <= delta/|cos theta|, |dtheta| <= delta, |dpsi| <= delta |tan theta|.
//  - Body rates relative to inertial space are unaffected by that frame rotation.
//  - What remains: the reference tools' own spread (case 02: within 0.003 deg/s and
//    0.002 deg of each other apart from sim 2; case 03: within 0.1 deg), and in case
//    03 the airspeed, hence the damping, differing by a few parts in a thousand
//    through gravity (J2, 1/r^2, Coriolis) over the fall.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "aerofit/data/case_file.hpp"
#include "aerofit/dynamics/simulate.hpp"
#include "dynamics/derived.hpp"

namespace aerofit {
namespace nesc_checkcase_test {

namespace fs = std::filesystem;
constexpr double kDeg = M_PI / 180.0;
constexpr double kEarthRate_rad_s = 7.292115e-5;

std::string NescDir() {
  if (const char* env = std::getenv("AEROFIT_NESC_DIR")) return env;
  return std::string(AEROFIT_SOURCE_DIR) + "/../shared/checkcases/nesc";
}

// Channels: psi, theta, phi (deg); p, q, r (deg/s), keyed by time in tenths of a second.
using Row = std::array<double, 6>;
std::map<int, Row> ReadReference(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  const char* wanted[7] = {"time",
                           "eulerAngle_deg_Yaw",
                           "eulerAngle_deg_Pitch",
                           "eulerAngle_deg_Roll",
                           "bodyAngularRateWrtEi_deg_s_Roll",
                           "bodyAngularRateWrtEi_deg_s_Pitch",
                           "bodyAngularRateWrtEi_deg_s_Yaw"};
  int col[7];
  for (int k = 0; k < 7; ++k) {
    col[k] = static_cast<int>(std::find(names.begin(), names.end(), wanted[k]) - names.begin());
    if (col[k] >= static_cast<int>(names.size())) return {};
  }
  std::map<int, Row> rows;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::strtod(c.c_str(), nullptr));
    if (v.size() < names.size()) continue;
    Row r;
    for (int k = 0; k < 6; ++k) r[k] = v[col[k + 1]];
    rows[static_cast<int>(std::lround(v[col[0]] * 10))] = r;
  }
  return rows;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Tolerance {
  double angle_base_deg;   // reference spread
  double rate_base_deg_s;  // reference spread
  double rate_relative;    // damping differences (case 03)
};

void CompareWithReference(const std::string& case_dir, const std::string& nesc_folder,
                          const Tolerance& tol) {
  const fs::path ref_dir = fs::path(NescDir()) / nesc_folder;
  if (!fs::exists(ref_dir))
    GTEST_SKIP() << "NESC reference data not found at " << ref_dir
                 << " (set AEROFIT_NESC_DIR to the checkcases/nesc folder)";
  std::vector<std::map<int, Row>> sims;
  for (const auto& e : fs::directory_iterator(ref_dir))
    if (e.path().extension() == ".csv") sims.push_back(ReadReference(e.path()));
  ASSERT_GE(sims.size(), 3u);

  const auto c = data::ReadCase(std::string(AEROFIT_SOURCE_DIR) + "/cases/" + case_dir + "/" +
                                case_dir + ".yaml");
  const auto result = dynamics::Simulate(c.model, c.t0_s, c.initial_state, c.plan, c.settings);
  ASSERT_TRUE(result.ok()) << result.termination;

  int compared = 0;
  double worst_angle_margin = 0, worst_rate_margin = 0;
  for (const auto& smp : result.samples) {
    const int key = static_cast<int>(std::lround(smp.t_s * 10));
    if (std::abs(smp.t_s * 10 - key) > 1e-6 || key == 0) continue;
    std::vector<std::vector<double>> ch(6);
    for (const auto& s : sims) {
      const auto it = s.find(key);
      if (it == s.end()) continue;
      for (int k = 0; k < 6; ++k) ch[k].push_back(it->second[k]);
    }
    if (ch[0].size() < 3) continue;
    // Unwrap yaw and roll about the first tool's value before taking medians.
    for (int k : {0, 2})
      for (double& v : ch[k]) v = ch[k][0] + std::remainder(v - ch[k][0], 360.0);
    Row ref;
    for (int k = 0; k < 6; ++k) ref[k] = Median(ch[k]);

    const auto e = dynamics::EulerFromBodyToPlanet<double>(
        dynamics::BodyToPlanet<double, dynamics::kQuaternionStateSize>(smp.x));
    const double ours[6] = {e.psi_rad / kDeg, e.theta_rad / kDeg, e.phi_rad / kDeg,
                            smp.x[6] / kDeg,  smp.x[7] / kDeg,    smp.x[8] / kDeg};
    const double delta_deg = kEarthRate_rad_s * smp.t_s / kDeg;
    const double cth = std::cos(ref[1] * kDeg), tth = std::abs(std::tan(ref[1] * kDeg));
    const double angle_tol[3] = {delta_deg * tth + tol.angle_base_deg,
                                 delta_deg + tol.angle_base_deg,
                                 delta_deg / std::abs(cth) + tol.angle_base_deg};
    for (int k = 0; k < 3; ++k) {
      const double diff = std::abs(std::remainder(ours[k] - ref[k], 360.0));
      worst_angle_margin = std::max(worst_angle_margin, diff / angle_tol[k]);
      EXPECT_LE(diff, angle_tol[k]) << "angle " << k << " at t = " << smp.t_s << ": ours "
                                    << ours[k] << " reference median " << ref[k];
    }
    for (int k = 3; k < 6; ++k) {
      const double rate_tol = tol.rate_base_deg_s + tol.rate_relative * std::abs(ref[k]);
      const double diff = std::abs(ours[k] - ref[k]);
      worst_rate_margin = std::max(worst_rate_margin, diff / rate_tol);
      EXPECT_LE(diff, rate_tol) << "rate " << k - 3 << " at t = " << smp.t_s << ": ours " << ours[k]
                                << " reference median " << ref[k];
    }
    ++compared;
  }
  EXPECT_GE(compared, 299);
  std::printf("%s: %d times compared; worst angle error %.2f of its tolerance, worst rate %.2f\n",
              case_dir.c_str(), compared, worst_angle_margin, worst_rate_margin);
}

TEST(NescCheckCase, TumblingBrickNoDamping02) {
  CompareWithReference("nesc02", "Atmos_02_TumblingBrickNoDamping", {0.02, 0.005, 0.0});
}

TEST(NescCheckCase, TumblingBrickWithDamping03) {
  CompareWithReference("nesc03", "Atmos_03_TumblingBrickDamping", {0.1, 0.01, 0.005});
}

// Check-cases 07 (sphere in a steady wind) and 08 (sphere in a two-dimensional
// wind shear): the wind's effect on the sphere's ground velocity over 30 s against
// the reference tools, read as above.
//
// Flat-planet treatment (as for cases 02 and 03, docs/decisions.md, "NESC
// check-cases on a flat planet"):
//  - East velocity. The tools fly a rotating Earth: a body falling at the equator
//    drifts east by the Coriolis acceleration 2 Omega v_down, 1.84 ft/s at 30 s in
//    case 06 (no wind), which a non-rotating planet does not have. The east motion
//    is linear in (v_east - W_east), with the same drag factor rho V S C_D / (2 m) in
//    06 and in 07/08 (V is the vertical speed to 3e-4 relative), so the wind's part
//    is each tool's 07 (or 08) minus its own 06, and it is what aerofit flies.
//    Tolerance: the tools' spread of that difference, plus 1e-3 of it (aerofit's
//    drag factor differs from theirs by the gravity difference below, < 0.1 %),
//    plus 0.002 ft/s.
//  - Down velocity. Flat gravity is the J2 gravity at the start; the tools' grows
//    as the sphere falls, as 2 (h0 - h) / R. The shortfall is at most
//    Delta v(t) = integral of g 2 (h0 - h) / R dt (drag only reduces it), computed
//    along aerofit's own trajectory; tolerance 1.2 Delta v plus the tools' spread.

constexpr double kFt = 0.3048;
constexpr double kEquatorRadius_m = 6378137.0;

struct Ground {
  double east_ft_s, down_ft_s;
};

// One tool's east and down ground velocity (ft/s), keyed by time in tenths of a second.
std::map<int, Ground> ReadTool(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  auto column = [&](const char* name) {
    return static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  const int t = column("time"), e = column("feVelocity_ft_s_Y"), d = column("feVelocity_ft_s_Z");
  const int n = static_cast<int>(names.size());
  if (t >= n || e >= n || d >= n) return {};
  std::map<int, Ground> rows;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::strtod(c.c_str(), nullptr));
    if (static_cast<int>(v.size()) < n) continue;
    rows[static_cast<int>(std::lround(v[t] * 10))] = {v[e], v[d]};
  }
  return rows;
}

// The tools of a case folder, by file name (sim_01 ... sim_06).
std::map<std::string, std::map<int, Ground>> ReadTools(const fs::path& dir) {
  std::map<std::string, std::map<int, Ground>> tools;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".csv") {
      const std::string name = e.path().stem().string();  // Atmos_07_sim_03
      tools[name.substr(name.size() - 6)] = ReadTool(e.path());
    }
  return tools;
}

void CompareWind(const std::string& case_dir, const std::string& nesc_folder) {
  const fs::path ref_dir = fs::path(NescDir()) / nesc_folder;
  const fs::path calm_dir = fs::path(NescDir()) / "Atmos_06_DroppedSphereEllipsoidalNoWind";
  if (!fs::exists(ref_dir) || !fs::exists(calm_dir))
    GTEST_SKIP() << "NESC reference data not found at " << ref_dir << " and " << calm_dir
                 << " (set AEROFIT_NESC_DIR to the checkcases/nesc folder)";
  const auto windy = ReadTools(ref_dir), calm = ReadTools(calm_dir);

  const auto c = data::ReadCase(std::string(AEROFIT_SOURCE_DIR) + "/cases/" + case_dir + "/" +
                                case_dir + ".yaml");
  ASSERT_FALSE(c.model.wind.IsZero());
  const auto result = dynamics::Simulate(c.model, c.t0_s, c.initial_state, c.plan, c.settings);
  ASSERT_TRUE(result.ok()) << result.termination;

  const double h0 = -c.initial_state[2];
  double gravity_shortfall_m_s = 0.0, t_prev = c.t0_s, h_prev = h0;
  int compared = 0;
  double worst_east = 0, worst_down = 0;
  for (const auto& smp : result.samples) {
    if (smp.kind != dynamics::SampleKind::kTime) continue;
    const double h = -smp.x[2];
    gravity_shortfall_m_s += c.model.gravity.g_m_s2 * ((h0 - h) + (h0 - h_prev)) /
                             kEquatorRadius_m * (smp.t_s - t_prev);  // trapezoid of g 2 dh / R
    t_prev = smp.t_s;
    h_prev = h;
    const int key = static_cast<int>(std::lround(smp.t_s * 10));
    if (std::abs(smp.t_s * 10 - key) > 1e-6 || key == 0) continue;
    std::vector<double> wind_east, down;
    for (const auto& [tool, rows] : windy) {
      const auto it = rows.find(key);
      const auto calm_tool = calm.find(tool);
      if (it == rows.end() || calm_tool == calm.end()) continue;
      const auto jt = calm_tool->second.find(key);
      if (jt == calm_tool->second.end()) continue;
      wind_east.push_back(it->second.east_ft_s - jt->second.east_ft_s);
      down.push_back(it->second.down_ft_s);
    }
    if (wind_east.size() < 3) continue;
    const auto f = dynamics::ComputeFlightQuantities(c.model, smp.x);
    const double east = f.velocity_planet_m_s[1] / kFt, v_down = f.velocity_planet_m_s[2] / kFt;
    const auto [e_lo, e_hi] = std::minmax_element(wind_east.begin(), wind_east.end());
    const auto [d_lo, d_hi] = std::minmax_element(down.begin(), down.end());
    const double east_ref = Median(wind_east), down_ref = Median(down);
    const double east_tol = (*e_hi - *e_lo) + 1e-3 * std::abs(east_ref) + 0.002;
    const double down_tol = (*d_hi - *d_lo) + 1.2 * gravity_shortfall_m_s / kFt;
    worst_east = std::max(worst_east, std::abs(east - east_ref) / east_tol);
    worst_down = std::max(worst_down, std::abs(v_down - down_ref) / down_tol);
    EXPECT_NEAR(east, east_ref, east_tol) << "wind's east velocity at t = " << smp.t_s;
    EXPECT_NEAR(v_down, down_ref, down_tol) << "down velocity at t = " << smp.t_s;
    ++compared;
  }
  EXPECT_GE(compared, 299);
  std::printf("%s: %d times compared; worst east error %.2f of its tolerance, down %.2f\n",
              case_dir.c_str(), compared, worst_east, worst_down);
}

TEST(NescCheckCase, SphereInSteadyWind07) {
  CompareWind("nesc07", "Atmos_07_DroppedSphereSteadyWind");
}

TEST(NescCheckCase, SphereInWindShear08) {
  CompareWind("nesc08", "Atmos_08_DroppedSphere2DWindShear");
}

}  // namespace nesc_checkcase_test
}  // namespace aerofit

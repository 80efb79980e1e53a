// NASA NESC atmospheric check-cases 02 (tumbling brick) and 03 (tumbling brick with
// rate damping), NASA/TM-2015-218675: aerofit's body rates and Euler angles over
// 30 s against the median of the reference tools.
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
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "data/case_file.hpp"
#include "dynamics/derived.hpp"
#include "dynamics/simulate.hpp"

namespace aerofit {
namespace {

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

}  // namespace
}  // namespace aerofit

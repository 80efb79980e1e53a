// A group's start from its shots' linear theory (estimation/linear_start): the robust
// weighted mean no single shot dominates, against the plain numbers it is made of.
#include "estimation/linear/linear_start.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/spin_models.hpp"

namespace aerofit {
namespace linear_start_test {

using estimation::LinearReduction;

LinearReduction Shot(const std::string& id, double c_m_alpha, double sigma) {
  LinearReduction r;
  r.shot = id;
  r.ok = r.epicyclic = true;
  r.c_m_alpha = {c_m_alpha, sigma, ""};
  return r;
}

estimation::FreeCoefficient CmAlphaFree() {
  estimation::FreeCoefficient f;
  f.curve = estimation::CurveId::kCm0T;
  f.terms = {1};
  f.initial = {0.0};  // missing: starts from linear theory
  f.lower = {-std::numeric_limits<double>::infinity()};
  f.upper = {std::numeric_limits<double>::infinity()};
  return f;
}

double StartOf(const std::vector<LinearReduction>& shots, std::string* note = nullptr) {
  std::vector<estimation::FreeCoefficient> free = {CmAlphaFree()};
  const auto notes =
      estimation::StartFromLinearTheory(testing::ShellModel(4.0, 0.6).aero, shots, &free);
  if (note) *note = notes.empty() ? "" : notes.front();
  return free[0].initial[0];
}

// The case: one shot with a tiny sigma far from the others set the group's
// start (there C_lp -1.13 against -22.35). Now it is named and left out.
TEST(LinearStart, AnOutlierWithATinySigmaIsNamedAndLeftOut) {
  std::string note;
  const double v = StartOf({Shot("a", -22.0, 1.0), Shot("b", -23.0, 1.2), Shot("c", -22.4, 0.9),
                            Shot("odd", -1.13, 0.001)},
                           &note);
  // The inverse-variance mean of a, b and c alone (the DerSimonian-Laird scatter is 0
  // here: their spread is within their sigmas).
  const double w[3] = {1.0, 1 / 1.44, 1 / 0.81};
  const double mean = (-22.0 * w[0] - 23.0 * w[1] - 22.4 * w[2]) / (w[0] + w[1] + w[2]);
  EXPECT_NEAR(v, mean, 1e-9);
  EXPECT_NE(note.find("outliers left out: odd (-1.13)"), std::string::npos) << note;
}

// Two shots: neither takes more than half the weight, whatever their sigmas.
TEST(LinearStart, NoShotAboveHalfTheWeight) {
  EXPECT_NEAR(StartOf({Shot("a", 3.0, 0.001), Shot("b", 3.2, 0.1)}), 3.1, 1e-9);
}

// Shots that disagree beyond their sigmas: the scatter between them (tau^2) enters
// every weight, so the mean moves toward the equal-weight one.
TEST(LinearStart, ScatterBeyondTheSigmasFlattensTheWeights) {
  const std::vector<LinearReduction> shots = {Shot("a", 3.0, 0.01), Shot("b", 3.5, 0.02),
                                              Shot("c", 4.0, 0.04)};
  const double v = StartOf(shots);
  const double plain = (3.0 / 1e-4 + 3.5 / 4e-4 + 4.0 / 16e-4) / (1 / 1e-4 + 1 / 4e-4 + 1 / 16e-4);
  EXPECT_GT(v, plain + 0.1);  // the plain mean, 3.21, sits on the most precise shot
  EXPECT_NEAR(v, 3.5, 0.05);  // tau = 0.5 dwarfs the sigmas: near the equal-weight mean
}

// A held value (C_N_alpha without a swerve fit) is no measurement: not used.
TEST(LinearStart, HeldValuesAreNotUsed) {
  LinearReduction held = Shot("h", 9.0, 0.001);
  held.c_m_alpha.held = true;
  EXPECT_NEAR(StartOf({Shot("a", 3.0, 0.1), held}), 3.0, 1e-12);
}

}  // namespace linear_start_test
}  // namespace aerofit

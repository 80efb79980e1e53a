// The range fit recovers known coefficients from synthetic data made by a separate
// integration path (tests/range_shots.hpp).
#include "aerofit/estimation/range/range_fit.hpp"

#include <gtest/gtest.h>

#include "tests/range_shots.hpp"

namespace aerofit {
namespace range_fit_test {

using estimation::CurveId;
using estimation::FreeCoefficient;

std::vector<FreeCoefficient> CapsuleFree(const dynamics::AeroDatabase<double>& truth, double off) {
  const double inf = std::numeric_limits<double>::infinity();
  auto make = [&](CurveId id, std::vector<int> terms) {
    FreeCoefficient f{id, terms, {}, {}, {}};
    const auto& c = estimation::CurveOf(truth, id);
    for (int t : terms) {
      f.initial.push_back(c.coefficients[t] * (1.0 + off));
      f.lower.push_back(-inf);
      f.upper.push_back(inf);
    }
    return f;
  };
  return {make(CurveId::kCAT, {0}), make(CurveId::kCNT, {1}), make(CurveId::kCm0T, {1}),
          make(CurveId::kCmqPlusAlphaDot, {0, 2})};
}

TEST(RangeFit, NoiseFreeSingleShotRecoversCoefficients) {
  const auto truth = testing::CapsuleModel();
  std::mt19937 rng(1);
  const auto shot = testing::MakeShot("1", truth, {}, {}, &rng);
  ASSERT_GE(shot.stations.size(), 90u);
  const auto free = CapsuleFree(truth.aero, 0.4);
  estimation::FitOptions o;
  o.tie_yaw_to_pitch = true;
  o.progress = true;
  const auto r = estimation::FitRange({shot}, truth.aero, free, o);
  std::printf("termination: %s, %d iterations, %.2f s\n", r.termination.c_str(), r.iterations,
              r.wall_time_s);
  ASSERT_TRUE(r.converged);
  for (std::size_t f = 0; f < free.size(); ++f)
    for (std::size_t k = 0; k < free[f].terms.size(); ++k) {
      const double want =
          estimation::CurveOf(truth.aero, free[f].curve).coefficients[free[f].terms[k]];
      const double got = r.free[f].initial[k];
      std::printf("%s: truth %.10g fitted %.10g\n", free[f].Name(k).c_str(), want, got);
      EXPECT_NEAR(got, want, 1e-6 * std::abs(want)) << free[f].Name(k);
    }
}

}  // namespace range_fit_test
}  // namespace aerofit

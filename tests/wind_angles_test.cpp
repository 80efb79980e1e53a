// Relative-wind angles (lecture eqs 64-77): the rate formulas against finite
// differences of the angles along a smooth velocity history, the angle
// conversions against each other and against the velocity, and the undefined
// points (V = 0, u = w = 0, v = w = 0) against NaN.
#include "dynamics/wind_angles.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>

namespace aerofit {
namespace wind_angles_test {

using dynamics::ComputeWindAngleRates;
using dynamics::ComputeWindAngles;
using dynamics::Vec3;

// A smooth velocity history, m/s, in which u changes sign (alpha in all four
// quadrants) and v and w both change sign (phi_alphaT in all four quadrants).
struct History {
  Vec3<double> V(double t) const {
    return {200 + 600 * std::cos(1.3 * t), 300 * std::sin(2.1 * t + 0.4),
            400 * std::cos(0.9 * t + 1.0)};
  }
  Vec3<double> dV(double t) const {
    return {-780 * std::sin(1.3 * t), 630 * std::cos(2.1 * t + 0.4),
            -360 * std::sin(0.9 * t + 1.0)};
  }
};

// Difference of two angles wrapped into (-pi, pi], so that a finite difference
// across the atan2 branch cut of alpha or phi_alphaT is the small true change.
double AngleDiff(double a, double b) { return std::remainder(a - b, 2 * M_PI); }

// eqs (74)-(77) against Richardson-extrapolated central differences of eqs
// (66)-(69): D = (4 D(h/2) - D(h)) / 3 with D(h) = (f(t+h) - f(t-h)) / 2h has
// truncation O(h^4 f^(5)); with h = 2e-4 s and angular frequencies ~2 rad/s
// amplified by at most V/sqrt(u^2+w^2) <= 10 (the points kept), that is < 1e-12.
// Round-off is ~ 1e-16 * pi / 1e-4 ~ 3e-12 rad/s. Tolerance 1e-8 (1 + |rate|)
// stays far above both and far below any wrong term (which is O(rate)).
TEST(WindAngles, RatesEqualFiniteDifferencesOfAngles) {
  const History hist;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ut(0.0, 30.0);
  int checked = 0;
  double worst = 0;
  for (int k = 0; k < 400; ++k) {
    const double t = ut(rng);
    const Vec3<double> v = hist.V(t);
    const double v2 = v.squaredNorm();
    // Keep the points where all four angles are well conditioned (the rates grow
    // like V / sqrt(u^2 + w^2) and V / sqrt(v^2 + w^2)).
    if (v[0] * v[0] + v[2] * v[2] < 0.01 * v2 || v[1] * v[1] + v[2] * v[2] < 0.01 * v2) continue;
    ++checked;
    const auto rates = ComputeWindAngleRates<double>(v, hist.dV(t));
    auto central = [&](double h, auto angle) {
      return AngleDiff(angle(ComputeWindAngles<double>(hist.V(t + h))),
                       angle(ComputeWindAngles<double>(hist.V(t - h)))) /
             (2 * h);
    };
    auto richardson = [&](auto angle) {
      const double h = 2e-4;
      return (4 * central(h / 2, angle) - central(h, angle)) / 3;
    };
    const double fd[4] = {richardson([](const auto& a) { return a.alpha_rad; }),
                          richardson([](const auto& a) { return a.beta_rad; }),
                          richardson([](const auto& a) { return a.alpha_total_rad; }),
                          richardson([](const auto& a) { return a.phi_alpha_total_rad; })};
    const double formula[4] = {rates.alpha_dot_rad_s, rates.beta_dot_rad_s,
                               rates.alpha_total_dot_rad_s, rates.phi_alpha_total_dot_rad_s};
    const char* names[4] = {"alpha_dot (74)", "beta_dot (75)", "alphaT_dot (76)",
                            "phi_aT_dot (77)"};
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(formula[i], fd[i], 1e-8 * (1 + std::abs(fd[i]))) << names[i] << " t=" << t;
      worst = std::max(worst, std::abs(formula[i] - fd[i]) / (1 + std::abs(fd[i])));
    }
  }
  EXPECT_GE(checked, 300);  // the conditioning filter must not hollow the test out
  std::ostringstream os;
  os << std::scientific << worst;
  RecordProperty("worst_relative_error", os.str());
}

// The cos/sin of phi_alphaT kept without trig calls equal cos/sin of the angle;
// alpha_T from atan2 equals eq (68)'s acos(u/V) where acos is well conditioned.
TEST(WindAngles, AnglesMatchDefinitions) {
  const History hist;
  for (double t = 0; t < 10; t += 0.37) {
    const Vec3<double> v = hist.V(t);
    const auto a = ComputeWindAngles<double>(v);
    const double V = v.norm();
    EXPECT_NEAR(a.airspeed_m_s, V, 1e-13 * V);                // eq (64)
    EXPECT_NEAR(a.alpha_rad, std::atan2(v[2], v[0]), 1e-15);  // eq (66)
    EXPECT_NEAR(a.beta_rad, std::asin(v[1] / V), 1e-14);      // eq (67)
    if (std::abs(v[0] / V) < 0.9) {  // acos loses digits near +-1 (dacos = 1/sqrt(1-x^2))
      EXPECT_NEAR(a.alpha_total_rad, std::acos(v[0] / V), 1e-14);  // eq (68)
    }
    EXPECT_NEAR(a.phi_alpha_total_rad, std::atan2(v[1], v[2]), 1e-15);  // eq (69)
    EXPECT_NEAR(a.cos_phi_alpha_total, std::cos(a.phi_alpha_total_rad), 1e-15);
    EXPECT_NEAR(a.sin_phi_alpha_total, std::sin(a.phi_alpha_total_rad), 1e-15);
  }
}

// eqs (70)-(73): from (alpha_T, phi_alphaT) to (alpha, beta) and back, and both
// against the angles of the velocity itself, V (cos aT, sin aT sin phi, sin aT cos
// phi) from eqs (68)-(69). The last comparison is the one that catches the
// misprint of eq (71) (cos phi_alphaT in place of sin phi_alphaT, see the errata).
TEST(WindAngles, ConversionsRoundTripAndAgreeWithVelocity) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u_at(0.01, M_PI - 0.01), u_phi(-M_PI + 0.01, M_PI);
  for (int k = 0; k < 500; ++k) {
    const double at = u_at(rng), phi = u_phi(rng);
    double alpha = 0, beta = 0;
    dynamics::AlphaBetaFromTotal(at, phi, &alpha, &beta);
    const Vec3<double> v(std::cos(at), std::sin(at) * std::sin(phi), std::sin(at) * std::cos(phi));
    const auto direct = ComputeWindAngles<double>(Vec3<double>(250.0 * v));
    // Round-off of a few trig evaluations; asin near +-pi/2 (|beta| -> 90 deg)
    // amplifies it as 1/cos(beta), which stays < 100 for these draws.
    EXPECT_NEAR(alpha, direct.alpha_rad, 1e-12) << at << " " << phi;
    EXPECT_NEAR(beta, direct.beta_rad, 1e-10) << at << " " << phi;
    double at2 = 0, phi2 = 0;
    dynamics::TotalFromAlphaBeta(alpha, beta, &at2, &phi2);
    // eq (72) is acos: its round-off is eps / sin(aT) <= 1e-14 / 0.01.
    EXPECT_NEAR(at2, at, 1e-10) << at << " " << phi;
    EXPECT_NEAR(AngleDiff(phi2, phi), 0.0, 1e-10) << at << " " << phi;
  }
}

// VelocityFromAlphaBeta inverts eqs (64), (66), (67), both ways round.
TEST(WindAngles, VelocityFromAlphaBetaInvertsWindAngles) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u_v(1.0, 3000.0), u_a(-M_PI + 1e-3, M_PI),
      u_b(-M_PI / 2 + 1e-3, M_PI / 2 - 1e-3), u_c(-1000.0, 1000.0);
  for (int k = 0; k < 500; ++k) {
    const double V = u_v(rng), alpha = u_a(rng), beta = u_b(rng);
    const auto w = ComputeWindAngles<double>(dynamics::VelocityFromAlphaBeta(V, alpha, beta));
    EXPECT_NEAR(w.airspeed_m_s, V, 1e-13 * V);
    EXPECT_NEAR(AngleDiff(w.alpha_rad, alpha), 0.0, 1e-12);
    // asin(v/V) near +-pi/2 amplifies round-off by 1/cos(beta) <= 1e3 here.
    EXPECT_NEAR(w.beta_rad, beta, 1e-11);

    const Vec3<double> vel(u_c(rng), u_c(rng), u_c(rng));
    const auto a = ComputeWindAngles<double>(vel);
    const Vec3<double> back =
        dynamics::VelocityFromAlphaBeta(a.airspeed_m_s, a.alpha_rad, a.beta_rad);
    EXPECT_LT((back - vel).norm(), 1e-12 * vel.norm());
  }
}

template <typename T>
bool AllFinite(const T& x) {
  if constexpr (std::is_same_v<T, double>) {
    return std::isfinite(x);
  } else {
    return std::isfinite(x.a) && x.v.allFinite();
  }
}

template <typename T>
void ExpectNoNan(const Vec3<T>& vel, const Vec3<T>& dvel, const char* where) {
  const auto a = ComputeWindAngles<T>(vel);
  EXPECT_TRUE(AllFinite(a.airspeed_m_s)) << where;
  EXPECT_TRUE(AllFinite(a.alpha_rad)) << where;
  EXPECT_TRUE(AllFinite(a.beta_rad)) << where;
  EXPECT_TRUE(AllFinite(a.alpha_total_rad)) << where;
  EXPECT_TRUE(AllFinite(a.phi_alpha_total_rad)) << where;
  EXPECT_TRUE(AllFinite(a.cos_phi_alpha_total)) << where;
  EXPECT_TRUE(AllFinite(a.sin_phi_alpha_total)) << where;
  const auto r = ComputeWindAngleRates<T>(vel, dvel);
  EXPECT_TRUE(AllFinite(r.alpha_dot_rad_s)) << where;
  EXPECT_TRUE(AllFinite(r.beta_dot_rad_s)) << where;
  EXPECT_TRUE(AllFinite(r.alpha_total_dot_rad_s)) << where;
  EXPECT_TRUE(AllFinite(r.phi_alpha_total_dot_rad_s)) << where;
}

// The undefined points (lecture, "Relative Wind Angles") are ordinary states for
// aerofit: no NaN in values, nor, under ceres::Jet<double, 13> with (u, v, w)
// seeded as in the state vector (indices 3-5) and (u', v', w') carrying other
// derivatives, in any derivative part.
TEST(WindAngles, UndefinedPointsProduceNoNan) {
  using J = ceres::Jet<double, 13>;
  const double cases[][3] = {
      {0, 0, 0},      // V = 0
      {0, 5, 0},      // u = w = 0, flow along +y
      {0, -5, 0},     // u = w = 0, flow along -y
      {7, 0, 0},      // v = w = 0, flow along the axis
      {-7, 0, 0},     // v = w = 0, flow from behind
      {1e-12, 0, 0},  // below kMinAirspeed
      {0, 0, 3},      // u = v = 0: alpha = 90 deg, alpha_T = 90 deg
  };
  for (const auto& c : cases) {
    const Vec3<double> v(c[0], c[1], c[2]);
    const Vec3<double> dv(1.5, -2.0, 0.7);
    ExpectNoNan<double>(v, dv, "double");
    Vec3<J> vj, dvj;
    for (int i = 0; i < 3; ++i) {
      vj[i] = J(v[i], 3 + i);
      dvj[i] = J(dv[i]);
      dvj[i].v[6 + i] = 1.0;
      dvj[i].v[9] = 0.5;
    }
    ExpectNoNan<J>(vj, dvj, "Jet");
  }
}

// Near pure sideslip (u, w << v) beta -> +-90 deg, where asin(v/V) has an infinite
// slope although beta itself is smooth: d beta/d(u, v, w) =
// (-u v, u^2 + w^2, -w v) / (V^2 sqrt(u^2 + w^2)), bounded by 1/V. The Jet
// derivative must be that, not inf or NaN. Tolerance: round-off relative to the
// 1/V scale of the gradient.
TEST(WindAngles, BetaDerivativeNearPureSideslip) {
  using J = ceres::Jet<double, 3>;
  for (const auto& c : {Vec3<double>(1e-6, 5, 0), Vec3<double>(0, -5, 1e-7),
                        Vec3<double>(3e-9, 40, -2e-9), Vec3<double>(1e-3, 5, 2e-3)}) {
    Vec3<J> vj;
    for (int i = 0; i < 3; ++i) vj[i] = J(c[i], i);
    const J beta = ComputeWindAngles<J>(vj).beta_rad;
    const double v2 = c.squaredNorm(), rho = std::hypot(c[0], c[2]);
    const Eigen::Vector3d expected(-c[0] * c[1] / (v2 * rho), rho * rho / (v2 * rho),
                                   -c[2] * c[1] / (v2 * rho));
    ASSERT_TRUE(beta.v.allFinite()) << c.transpose();
    EXPECT_LT((beta.v - expected).norm(), 1e-9 / std::sqrt(v2)) << c.transpose();
    EXPECT_NEAR(beta.a, std::atan2(c[1], rho), 1e-15) << c.transpose();
  }
}

}  // namespace wind_angles_test
}  // namespace aerofit

// The autodiff Jacobians of the right-hand side (lecture eqs 1-91 as implemented in
// dynamics::EvaluateRhs) against central finite differences of the double
// evaluation: with respect to the state (13-state quaternion form and 12-state
// Euler form) and with respect to aerodynamic coefficients, as a fit uses them.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "dynamics/equations_of_motion.hpp"
#include "tests/test_models.hpp"

namespace aerofit {
namespace jacobian_test {

using dynamics::EulerState;
using dynamics::QuaternionState;
using dynamics::VehicleModel;

constexpr double kDeg = M_PI / 180.0;

// A capsule state at V = 1000 m/s with total angle of attack alpha_T at clock
// angle phi_aT (eqs 68-69 inverted), body rates (rad/s) and an attitude.
QuaternionState<double> CapsuleState(double alpha_t, double phi_at, double p, double q, double r,
                                     double psi, double theta, double phi) {
  const double v = 1000.0;
  QuaternionState<double> x =
      testing::InitialState(v * std::cos(alpha_t), v * std::sin(alpha_t) * std::sin(phi_at),
                            v * std::sin(alpha_t) * std::cos(phi_at), p, q, r, psi, theta, phi);
  x[0] = 35.0;
  x[1] = -2.0;
  x[2] = -1500.0;
  return x;
}

std::vector<QuaternionState<double>> States() {
  return {CapsuleState(10 * kDeg, 30 * kDeg, 3.0, -4.0, 2.0, 0.2, 0.1, -0.3),
          CapsuleState(5 * kDeg, 120 * kDeg, 10.0, 5.0, -6.0, -1.0, 0.6, 2.0),
          CapsuleState(15 * kDeg, -100 * kDeg, -2.0, 8.0, 3.0, 2.5, -0.8, 0.7)};
}

// The capsule, and the capsule in the US 1976 atmosphere so that the altitude
// column (d f / d Z_P through rho(h) and a(h)) is not identically zero.
std::vector<VehicleModel<double>> Models() {
  VehicleModel<double> standard = testing::CapsuleModel();
  standard.atmosphere = dynamics::Atmosphere::Us1976();
  return {testing::CapsuleModel(), standard};
}

// Step scale per state component: its magnitude, floored by the size of the
// group it belongs to (so that X_P = 0 or a small e_i still get a sensible step).
template <int N>
double ComponentScale(const Eigen::Matrix<double, N, 1>& x, int j) {
  const double floor = j < 3 ? 100.0 : j < 6 ? 100.0 : j < 9 ? 1.0 : 0.1;
  return std::max(std::abs(x[j]), floor);
}

// J_ad from ceres::Jet<double, N> seeded with the unit vectors of the state, and
// J_fd from central differences with step h_j = 1e-5 s_j. Error of the central
// difference for entry (i, j): truncation h_j^2 / 6 |d3 f_i / dx_j^3| ~ 2e-11 of
// the natural scale of the entry when f varies on the scale s_j, plus round-off
// ~ eps / 1e-5 ~ 2e-11 of it. The natural scale of row i is R_i / s_j with
// R_i = max_k |J_ik| s_k (the change of f_i under a unit relative change of any
// state), so that entries that are zero or tiny are compared on the row's scale.
// Measured worst: 6e-11 (reported as the test property worst_scaled_error). The
// tolerance 1e-8 (|J_ij| + R_i / s_j) leaves a factor ~100 for the higher
// derivatives being larger than the scale suggests, and a term of the Jacobian
// that is wrong by more than 1e-8 of the row's scale fails.
template <int N>
void CompareStateJacobian(const VehicleModel<double>& model, const Eigen::Matrix<double, N, 1>& x,
                          double* worst_out) {
  using J = ceres::Jet<double, N>;
  const VehicleModel<J> model_j = model.template cast<J>();
  Eigen::Matrix<J, N, 1> xj, fj;
  for (int j = 0; j < N; ++j) xj[j] = J(x[j], j);
  ASSERT_TRUE((dynamics::EvaluateRhs<J, N>(model_j, xj, &fj)));

  Eigen::Matrix<double, N, 1> f0;
  ASSERT_TRUE((dynamics::EvaluateRhs<double, N>(model, x, &f0)));
  Eigen::Matrix<double, N, N> jad, jfd;
  for (int i = 0; i < N; ++i) {
    EXPECT_NEAR(fj[i].a, f0[i], 1e-12 * (1 + std::abs(f0[i]))) << "value of f_" << i;
    jad.row(i) = fj[i].v.transpose();
  }
  Eigen::Matrix<double, N, 1> scale;
  for (int j = 0; j < N; ++j) {
    scale[j] = ComponentScale<N>(x, j);
    const double h = 1e-5 * scale[j];
    Eigen::Matrix<double, N, 1> xp = x, xm = x, fp, fm;
    xp[j] += h;
    xm[j] -= h;
    ASSERT_TRUE((dynamics::EvaluateRhs<double, N>(model, xp, &fp)));
    ASSERT_TRUE((dynamics::EvaluateRhs<double, N>(model, xm, &fm)));
    jfd.col(j) = (fp - fm) / (2 * h);
  }
  double worst = 0;
  for (int i = 0; i < N; ++i) {
    const double row_scale = (jad.row(i).cwiseAbs().transpose().cwiseProduct(scale)).maxCoeff();
    for (int j = 0; j < N; ++j) {
      const double natural = std::abs(jad(i, j)) + row_scale / scale[j];
      EXPECT_NEAR(jad(i, j), jfd(i, j), 1e-8 * natural + 1e-300) << "d f_" << i << " / d x_" << j;
      if (natural > 0) worst = std::max(worst, std::abs(jad(i, j) - jfd(i, j)) / natural);
    }
  }
  // The Jacobian is not trivially small: the pitch-rate row responds to the
  // velocity (static stability) and to q (damping).
  EXPECT_GT(std::abs(jad(7, 5)), 0.0);
  EXPECT_GT(std::abs(jad(7, 7)), 0.0);
  *worst_out = std::max(*worst_out, worst);
}

TEST(Jacobian, QuaternionFormStateJacobianEqualsFiniteDifference) {
  double worst = 0;
  for (const auto& model : Models())
    for (const auto& x : States()) CompareStateJacobian<13>(model, x, &worst);
  std::ostringstream os;
  os << std::scientific << worst;
  RecordProperty("worst_scaled_error", os.str());
}

TEST(Jacobian, EulerFormStateJacobianEqualsFiniteDifference) {
  double worst = 0;
  for (const auto& model : Models())
    for (const auto& x : States()) {
      const EulerState<double> xe = dynamics::ToEulerState<double>(x);
      CompareStateJacobian<12>(model, xe, &worst);
    }
  std::ostringstream os;
  os << std::scientific << worst;
  RecordProperty("worst_scaled_error", os.str());
}

// The altitude column is non-trivial in the US 1976 atmosphere (catches a dropped
// derivative through rho(h)), and zero for the constant atmosphere.
TEST(Jacobian, AltitudeColumnFollowsAtmosphere) {
  using J = ceres::Jet<double, 13>;
  const auto models = Models();
  const QuaternionState<double> x = States()[0];
  Eigen::Matrix<J, 13, 1> xj, fj;
  for (int j = 0; j < 13; ++j) xj[j] = J(x[j], j);
  ASSERT_TRUE((dynamics::EvaluateRhs<J, 13>(models[0].cast<J>(), xj, &fj)));
  EXPECT_EQ(fj[3].v[2], 0.0);
  ASSERT_TRUE((dynamics::EvaluateRhs<J, 13>(models[1].cast<J>(), xj, &fj)));
  // du/dt is dominated by drag, -q S C_A / m, so d(du/dt)/dZ = -(du/dt)_aero *
  // d ln rho / dh ~ 1e-4 of du/dt per metre.
  EXPECT_GT(std::abs(fj[3].v[2]), 1e-5 * std::abs(fj[3].a));
}

// Jacobian with respect to aero coefficients: the polynomial coefficients of
// C_m(q+alpha_dot)(alpha) (3) and C_m0T(alpha_T) (4), seeded in a Jet<double, 7>
// model at a double state. f is linear in these coefficients (they enter only the
// pitch and yaw moments, eqs 62 and 86-87, and alpha_dot comes from u', v', w',
// which do not depend on them), so a central difference has no truncation error
// whatever the step, and a large step h = 0.1 keeps its round-off, eps |f_i| / h
// ~ 1e-16 * 1e5 / 0.1 = 1e-10, small. Tolerance 1e-9 (|J_ij| + 1) (J in rad/s^2
// per unit coefficient; measured worst reported as worst_scaled_error). A
// nonlinearity that should not be there would also show up as a mismatch.
TEST(Jacobian, CoefficientJacobianEqualsFiniteDifference) {
  constexpr int kP = 7;
  using J = ceres::Jet<double, kP>;
  double worst = 0;
  for (const auto& model : Models()) {
    VehicleModel<J> model_j = model.cast<J>();
    for (int k = 0; k < 3; ++k) model_j.aero.c_m_q_plus_alpha_dot.coefficients[k].v[k] = 1.0;
    for (int k = 0; k < 4; ++k) model_j.aero.c_m0_t.coefficients[k].v[3 + k] = 1.0;
    for (const auto& x : States()) {
      const Eigen::Matrix<J, 13, 1> xj = x.cast<J>();
      Eigen::Matrix<J, 13, 1> fj;
      ASSERT_TRUE((dynamics::EvaluateRhs<J, 13>(model_j, xj, &fj)));
      for (int k = 0; k < kP; ++k) {
        const double h = 0.1;
        VehicleModel<double> mp = model, mm = model;
        auto& cp = k < 3 ? mp.aero.c_m_q_plus_alpha_dot.coefficients[k]
                         : mp.aero.c_m0_t.coefficients[k - 3];
        auto& cm = k < 3 ? mm.aero.c_m_q_plus_alpha_dot.coefficients[k]
                         : mm.aero.c_m0_t.coefficients[k - 3];
        cp += h;
        cm -= h;
        QuaternionState<double> fp, fm;
        ASSERT_TRUE((dynamics::EvaluateRhs<double, 13>(mp, x, &fp)));
        ASSERT_TRUE((dynamics::EvaluateRhs<double, 13>(mm, x, &fm)));
        const QuaternionState<double> fd = (fp - fm) / (2 * h);
        for (int i = 0; i < 13; ++i) {
          EXPECT_NEAR(fj[i].v[k], fd[i], 1e-9 * (std::abs(fd[i]) + 1)) << "f_" << i << " c_" << k;
          worst = std::max(worst, std::abs(fj[i].v[k] - fd[i]) / (std::abs(fd[i]) + 1));
        }
        // Only the angular accelerations depend on moment coefficients.
        for (int i : {0, 1, 2, 3, 4, 5, 9, 10, 11, 12}) EXPECT_EQ(fj[i].v[k], 0.0);
        // Each coefficient acts on q' (the weakest, the alpha^2 term of C_m(q+alpha_dot),
        // by ~0.2 rad/s^2 per unit here), so the comparison above is not 0 == 0.
        EXPECT_GT(std::abs(fd[7]), 1e-2) << "coefficient " << k << " has no effect on q'";
      }
    }
  }
  std::ostringstream os;
  os << std::scientific << worst;
  RecordProperty("worst_scaled_error", os.str());
}

// At rest (V = 0, NESC cases 03 and 06) and in pure sideslip (u = w = 0) the wind
// angles are undefined; the Jacobian there must still be finite.
TEST(Jacobian, FiniteAtUndefinedWindAngles) {
  using J = ceres::Jet<double, 13>;
  const auto model_j = testing::CapsuleModel().cast<J>();
  for (const auto& x : {testing::InitialState(0, 0, 0, 0.1, 0.2, 0.3, 0.2, 0.1, -0.3),
                        testing::InitialState(0, 50, 0, 1, -2, 3, 0.2, 0.1, -0.3),
                        testing::InitialState(300, 0, 0, 1, -2, 3, 0.2, 0.1, -0.3)}) {
    Eigen::Matrix<J, 13, 1> xj, fj;
    for (int j = 0; j < 13; ++j) xj[j] = J(x[j], j);
    ASSERT_TRUE((dynamics::EvaluateRhs<J, 13>(model_j, xj, &fj)));
    for (int i = 0; i < 13; ++i) {
      EXPECT_TRUE(std::isfinite(fj[i].a)) << i;
      EXPECT_TRUE(fj[i].v.allFinite()) << "row " << i << " at " << x.segment<3>(3).transpose();
    }
  }
}

}  // namespace jacobian_test
}  // namespace aerofit

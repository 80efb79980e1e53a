#include "aerofit/estimation/linear/epicyclic.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

namespace aerofit::estimation {
namespace {

const Complex kI(0.0, 1.0);

// The dimensional groups of the linearised equations, per metre of flight
// (docs/linear-theory.md, "The linear system").
struct Groups {
  double k_a;      // rho S C_A / (2 m): drag
  double k_n;      // rho S (C_N_alpha - C_A) / (2 m): lift slope
  double k_y;      // rho S D C_Y_p_alpha / (2 k m): Magnus force, per unit nu
  double kappa_m;  // rho S D / (2 I): per unit C_m_alpha
  double kappa_q;  // rho S D^2 / (4 k I): per unit C_m(q+alpha_dot)
  double kappa_p;  // rho S D^2 / (2 k I): per unit C_n_p_alpha, per unit nu
  double c_gyro;   // 1 - I_x / I
};

Groups MakeGroups(const EpicyclicBody& b, const EpicyclicCoefficients& c) {
  const double rs = b.density_kg_m3 * b.area_m2;
  Groups g;
  g.k_a = rs * c.c_drag / (2 * b.mass_kg);
  g.k_n = rs * (c.c_n_alpha - c.c_drag) / (2 * b.mass_kg);
  g.k_y = rs * b.length_m * c.c_y_p_alpha / (2 * b.rate_divisor * b.mass_kg);
  g.kappa_m = rs * b.length_m / (2 * b.iyy_kg_m2);
  g.kappa_q = rs * b.length_m * b.length_m / (4 * b.rate_divisor * b.iyy_kg_m2);
  g.kappa_p = rs * b.length_m * b.length_m / (2 * b.rate_divisor * b.iyy_kg_m2);
  g.c_gyro = 1.0 - b.ixx_kg_m2 / b.iyy_kg_m2;
  return g;
}

// a11 = -i nu - k_n - i k_y nu: the yaw's own rate from the roll of the axes, lift
// and the Magnus force.
Complex A11(const Groups& g, double nu) { return -kI * nu - g.k_n - kI * g.k_y * nu; }

}  // namespace

Eigen::Matrix2cd EpicyclicMatrix(const EpicyclicBody& b, const EpicyclicCoefficients& c,
                                 double nu) {
  const Groups g = MakeGroups(b, c);
  const Complex a11 = A11(g, nu);
  const double k_m = g.kappa_m * c.c_m_alpha;
  const double k_q = g.kappa_q * c.c_mq_alpha_dot;
  const double k_p = g.kappa_p * c.c_n_p_alpha;
  // w~_s = b1 xi + b2 w~ + b3 xi_s (static, damping with the non-rolling rates,
  // Magnus, gyroscopic coupling, and the drag's decay of V in w~ = (q + i r)/V).
  const Complex b1 = -kI * k_m + (c.body_axes_damping_rates ? 0.0 : k_q * nu) + k_p * nu;
  const Complex b2 = k_q - kI * g.c_gyro * nu + g.k_a;
  const Complex b3 = -kI * k_q;
  Eigen::Matrix2cd a;
  a << a11, kI, b1 + b3 * a11, b2 + kI * b3;
  return a;
}

EpicyclicArms PredictArms(const EpicyclicBody& b, const EpicyclicCoefficients& c, double nu) {
  const Eigen::Matrix2cd a = EpicyclicMatrix(b, c, nu);
  const Eigen::ComplexEigenSolver<Eigen::Matrix2cd> es(a, false);
  Complex e[2] = {es.eigenvalues()[0] + kI * nu, es.eigenvalues()[1] + kI * nu};
  if (std::abs(e[0].imag()) < std::abs(e[1].imag())) std::swap(e[0], e[1]);
  EpicyclicArms arms;
  arms.fast = {e[0].real(), e[0].imag()};
  arms.slow = {e[1].real(), e[1].imag()};
  const Groups g = MakeGroups(b, c);
  const double p_gyro = b.ixx_kg_m2 / b.iyy_kg_m2 * nu;
  const double m_static = g.kappa_m * c.c_m_alpha;
  arms.gyroscopic_stability =
      m_static != 0.0 ? p_gyro * p_gyro / (4 * m_static) : std::numeric_limits<double>::infinity();
  return arms;
}

bool EstimateMomentCoefficients(const EpicyclicBody& b, const EpicyclicCoefficients& known,
                                double nu, Complex exponent_1, Complex exponent_2,
                                const MomentUnknowns& unknowns, EpicyclicCoefficients* out) {
  const Groups g = MakeGroups(b, known);
  const Complex a11 = A11(g, nu);
  // Body-axis eigenvalues: the non-rolling ones less i nu.
  const Complex l1 = exponent_1 - kI * nu, l2 = exponent_2 - kI * nu;
  const Complex trace = l1 + l2, det = l1 * l2;
  // trace A = 2 K_q + (a11 - i c nu + k_a)
  // det A   = K_q (a11 - i nu) - K_m - i nu K_p + a11 (k_a - i c nu)
  // with K_m = kappa_m C_m_alpha, K_q = kappa_q C_mqa, K_p = kappa_p C_n_p_alpha.
  const Complex trace_rhs = trace - (a11 - kI * g.c_gyro * nu + g.k_a);
  const double held_k_p = g.kappa_p * known.c_n_p_alpha;
  Complex det_rhs = det - a11 * (g.k_a - kI * g.c_gyro * nu);
  if (!unknowns.magnus_moment) det_rhs += kI * nu * held_k_p;
  const Complex dq = a11 - kI * nu;  // d det / d K_q
  const int n = unknowns.magnus_moment ? 3 : 2;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(3, n);
  Eigen::Vector3d rhs(trace_rhs.real(), det_rhs.real(), det_rhs.imag());
  // columns: K_m, K_q[, K_p]
  m(0, 1) = 2.0;
  m(1, 0) = -1.0;
  m(1, 1) = dq.real();
  m(2, 1) = dq.imag();
  if (unknowns.magnus_moment) m(2, 2) = -nu;  // -i nu K_p: imaginary part -nu
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(m);
  if (qr.rank() < n) return false;
  const Eigen::VectorXd x = qr.solve(rhs);
  *out = known;
  out->c_m_alpha = x[0] / g.kappa_m;
  out->c_mq_alpha_dot = x[1] / g.kappa_q;
  if (unknowns.magnus_moment) out->c_n_p_alpha = x[2] / g.kappa_p;
  return std::isfinite(out->c_m_alpha) && std::isfinite(out->c_mq_alpha_dot) &&
         std::isfinite(out->c_n_p_alpha);
}

}  // namespace aerofit::estimation

// Attitude (lecture eqs 23-39, 51-53) against independent constructions: the
// quaternion built from the three elementary rotations by the Hamilton product,
// Eigen's axis-angle matrices, the exponential map of a constant body rate, and
// the closed forms of the gravity components.
#include "aerofit/dynamics/rotation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "aerofit/dynamics/gravity.hpp"

namespace aerofit {
namespace rotation_test {

using dynamics::BodyToPlanetFromEuler;
using dynamics::BodyToPlanetFromQuaternion;
using dynamics::Mat3;
using dynamics::Vec4;

// Hamilton product of scalar-last quaternions (x, y, z, w).
Vec4<double> Multiply(const Vec4<double>& a, const Vec4<double>& b) {
  const Eigen::Vector3d av = a.head<3>(), bv = b.head<3>();
  Vec4<double> c;
  c.head<3>() = a[3] * bv + b[3] * av + av.cross(bv);
  c[3] = a[3] * b[3] - av.dot(bv);
  return c;
}

// Rotation by `angle` about the unit `axis`, scalar-last.
Vec4<double> AxisAngle(const Eigen::Vector3d& axis, double angle) {
  Vec4<double> q;
  q.head<3>() = axis * std::sin(angle / 2);
  q[3] = std::cos(angle / 2);
  return q;
}

// The body-to-planet attitude of the psi (z), theta (y), phi (x) sequence as the
// product of its elementary rotations: q = qz(psi) (x) qy(theta) (x) qx(phi).
// Independent of eqs (23) and (32)-(36).
Vec4<double> QuaternionOfSequence(double psi, double theta, double phi) {
  return Multiply(Multiply(AxisAngle(Eigen::Vector3d::UnitZ(), psi),
                           AxisAngle(Eigen::Vector3d::UnitY(), theta)),
                  AxisAngle(Eigen::Vector3d::UnitX(), phi));
}

// Same quaternion up to the sign (q and -q are one attitude).
double QuaternionDistance(const Vec4<double>& a, const Vec4<double>& b) {
  return std::min((a - b).norm(), (a + b).norm());
}

struct Draw {
  std::mt19937 rng{17};
  std::uniform_real_distribution<double> angle{-M_PI, M_PI};
  std::uniform_real_distribution<double> elevation{-M_PI / 2 + 1e-3, M_PI / 2 - 1e-3};
  Eigen::Vector3d Axis() {
    std::normal_distribution<double> n;
    return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  }
};

// Round-off on products of a few O(1) trigonometric values: 1e-15 per entry
// would do; 4e-15 is kept as margin (any algebraic slip is O(0.1)).
constexpr double kMatrixTol = 4e-15;

// eq (23) and eq (28) are the same matrix for the same attitude, and both equal
// Rz(psi) Ry(theta) Rx(phi) from Eigen's axis-angle constructor.
TEST(Rotation, EulerAndQuaternionMatricesAgree) {
  Draw d;
  for (int k = 0; k < 500; ++k) {
    const double psi = d.angle(d.rng), theta = d.elevation(d.rng), phi = d.angle(d.rng);
    const Mat3<double> t_euler = BodyToPlanetFromEuler(psi, theta, phi);
    const Mat3<double> t_quat =
        BodyToPlanetFromQuaternion<double>(QuaternionOfSequence(psi, theta, phi));
    const Eigen::Matrix3d t_eigen = (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
                                        .toRotationMatrix();
    EXPECT_LT((t_euler - t_quat).cwiseAbs().maxCoeff(), kMatrixTol);
    EXPECT_LT((t_euler - t_eigen).cwiseAbs().maxCoeff(), kMatrixTol);
  }
}

// T_BP is a proper rotation: orthonormal with determinant +1 (a reflection would
// have -1), for both forms.
TEST(Rotation, BodyToPlanetIsProperOrthonormal) {
  Draw d;
  for (int k = 0; k < 200; ++k) {
    const double psi = d.angle(d.rng), theta = d.elevation(d.rng), phi = d.angle(d.rng);
    const std::vector<Mat3<double>> both = {
        BodyToPlanetFromEuler(psi, theta, phi),
        BodyToPlanetFromQuaternion<double>(AxisAngle(d.Axis(), d.angle(d.rng)))};
    for (const Mat3<double>& t : both) {
      EXPECT_LT((t.transpose() * t - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
                kMatrixTol);
      EXPECT_NEAR(t.determinant(), 1.0, kMatrixTol);
    }
  }
}

// eqs (29)-(31) invert eq (23) on the principal ranges psi, phi in (-pi, pi],
// theta in [-pi/2, pi/2]. Away from theta = +-pi/2 the atan2 extraction is
// well conditioned: the error is round-off / cos(theta) <= 1e-15 / 1e-3.
TEST(Rotation, EulerExtractionInvertsEulerMatrix) {
  Draw d;
  for (int k = 0; k < 500; ++k) {
    const double psi = d.angle(d.rng), theta = d.elevation(d.rng), phi = d.angle(d.rng);
    const auto e = dynamics::EulerFromBodyToPlanet<double>(BodyToPlanetFromEuler(psi, theta, phi));
    EXPECT_NEAR(std::remainder(e.psi_rad - psi, 2 * M_PI), 0.0, 1e-12);
    // asin near +-pi/2 (the draw stops 1e-3 short): error eps / cos(theta) ~ 1e-13.
    EXPECT_NEAR(e.theta_rad, theta, 1e-12);
    EXPECT_NEAR(std::remainder(e.phi_rad - phi, 2 * M_PI), 0.0, 1e-12);
  }
}

// eqs (32)-(36) invert eq (28), for random attitudes and for rotations by pi and
// nearly pi about random and principal axes, where e4 -> 0 and the lecture's
// division by 4 e4 breaks down. The result must rebuild T_BP and equal +-q.
TEST(Rotation, QuaternionExtractionInvertsQuaternionMatrix) {
  Draw d;
  std::vector<Vec4<double>> cases;
  for (int k = 0; k < 300; ++k) cases.push_back(AxisAngle(d.Axis(), d.angle(d.rng)));
  for (const double angle : {M_PI, M_PI - 1e-9, M_PI - 1e-5, -M_PI + 1e-7, M_PI - 0.1}) {
    const std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitX(),
                                               Eigen::Vector3d::UnitY(),
                                               Eigen::Vector3d::UnitZ(),
                                               Eigen::Vector3d(1, 1, 0).normalized(),
                                               Eigen::Vector3d(0, -1, 1).normalized(),
                                               d.Axis(),
                                               d.Axis(),
                                               d.Axis()};
    for (const Eigen::Vector3d& axis : axes) cases.push_back(AxisAngle(axis, angle));
  }
  for (const Vec4<double>& q : cases) {
    const Mat3<double> t = BodyToPlanetFromQuaternion<double>(q);
    const Vec4<double> e = dynamics::QuaternionFromBodyToPlanet<double>(t);
    // Each branch divides by the largest parameter, >= 1/2: round-off ~ 1e-15.
    EXPECT_LT(QuaternionDistance(e, q), 1e-14) << q.transpose();
    EXPECT_GE(e[3], 0.0);  // the documented sign choice
    EXPECT_NEAR(e.norm(), 1.0, 1e-14);
    EXPECT_LT((BodyToPlanetFromQuaternion<double>(e) - t).cwiseAbs().maxCoeff(), 1e-14);
  }
  // And from an Euler matrix, through the independent product quaternion.
  for (int k = 0; k < 200; ++k) {
    const double psi = d.angle(d.rng), theta = d.elevation(d.rng), phi = d.angle(d.rng);
    const Vec4<double> e =
        dynamics::QuaternionFromBodyToPlanet<double>(BodyToPlanetFromEuler(psi, theta, phi));
    EXPECT_LT(QuaternionDistance(e, QuaternionOfSequence(psi, theta, phi)), 1e-14);
  }
}

// eqs (38)-(39) with the errata: ALL four parameters are multiplied by K. The
// result has unit norm and is parallel to the input component by component
// (rescaling only e4, as printed, would change the direction).
TEST(Rotation, RenormalisationRescalesAllFourComponents) {
  Draw d;
  std::normal_distribution<double> n;
  for (int k = 0; k < 100; ++k) {
    const Vec4<double> q(n(d.rng), n(d.rng), n(d.rng), n(d.rng));
    const Vec4<double> r = dynamics::RenormalisedQuaternion<double>(q);
    EXPECT_NEAR(r.norm(), 1.0, 1e-15);
    const double k_eps = 1.0 / q.norm();  // eq (38)
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(r[i], k_eps * q[i], 1e-15 * (1 + std::abs(r[i]))) << i;
  }
  // A drifted unit quaternion, as after integration: a slightly long one.
  const Vec4<double> q = 1.001 * AxisAngle(Eigen::Vector3d(0.6, 0.0, 0.8), 1.1);
  EXPECT_LT((dynamics::RenormalisedQuaternion<double>(q) - q / 1.001).norm(), 1e-15);
}

// eqs (24)-(27) against the exact motion under a constant body rate w:
// q(t) = q0 (x) exp(w t / 2) (the body-frame increment multiplies on the right,
// since T_BP maps body to planet). The derivative of q(t) is taken by a
// Richardson-extrapolated central difference, truncation O(h^4 |w|^5) ~ 1e-13
// for h = 1e-3 s, |w| <= 10 rad/s; round-off 1e-16 / 1e-3 = 1e-13.
TEST(Rotation, QuaternionRateEqualsDerivativeOfConstantRateMotion) {
  Draw d;
  std::uniform_real_distribution<double> u_rate(-6, 6);
  for (int k = 0; k < 100; ++k) {
    const Vec4<double> q0 = AxisAngle(d.Axis(), d.angle(d.rng));
    const Eigen::Vector3d w(u_rate(d.rng), u_rate(d.rng), u_rate(d.rng));
    auto q_at = [&](double t) { return Multiply(q0, AxisAngle(w.normalized(), w.norm() * t)); };
    const double t = 0.37;
    auto central = [&](double h) { return Vec4<double>((q_at(t + h) - q_at(t - h)) / (2 * h)); };
    const double h = 1e-3;
    const Vec4<double> fd = (4 * central(h / 2) - central(h)) / 3;
    const Vec4<double> rate = dynamics::QuaternionRate<double>(q_at(t), w[0], w[1], w[2]);
    EXPECT_LT((rate - fd).norm(), 1e-11 * (1 + w.norm()));
  }
}

// d|eps|^2/dt = 2 eps . deps/dt = 0 for ANY eps (the matrix of eqs 24-27 is
// skew-symmetric), so the norm drifts only by integration error. Round-off only.
TEST(Rotation, QuaternionRatePreservesNorm) {
  Draw d;
  std::normal_distribution<double> n;
  for (int k = 0; k < 200; ++k) {
    const Vec4<double> q(n(d.rng), n(d.rng), n(d.rng), n(d.rng));  // not unit on purpose
    const double p = 10 * n(d.rng), qr = 10 * n(d.rng), r = 10 * n(d.rng);
    const Vec4<double> rate = dynamics::QuaternionRate<double>(q, p, qr, r);
    EXPECT_NEAR(q.dot(rate), 0.0,
                1e-14 * q.squaredNorm() * (std::abs(p) + std::abs(qr) + std::abs(r)));
    // Non-trivial: the rate itself is of size |q| |w| / 2.
    EXPECT_GT(rate.norm(), 1e-3 * q.norm() * std::sqrt(p * p + qr * qr + r * r));
  }
}

// Gravity in body axes, eqs (48)-(53): [T_BP]^T (0, 0, m g), and the closed forms
// printed in (51)-(53) for Euler angles and for Euler parameters.
TEST(Rotation, GravityForceInBodyAxes) {
  Draw d;
  const dynamics::Gravity g = dynamics::Gravity::Earth();
  const double mass = 0.092, weight = mass * g.g_m_s2;
  for (int k = 0; k < 200; ++k) {
    const double psi = d.angle(d.rng), theta = d.elevation(d.rng), phi = d.angle(d.rng);
    const Vec4<double> e = QuaternionOfSequence(psi, theta, phi);
    const Mat3<double> t_euler = BodyToPlanetFromEuler(psi, theta, phi);
    const Mat3<double> t_quat = BodyToPlanetFromQuaternion<double>(e);
    const Eigen::Vector3d w_planet(0, 0, weight);  // eq (49)
    const Eigen::Vector3d euler_form(-weight * std::sin(theta),
                                     weight * std::sin(phi) * std::cos(theta),
                                     weight * std::cos(phi) * std::cos(theta));  // eqs (51)-(53)
    const Eigen::Vector3d quat_form(
        2 * weight * (e[0] * e[2] - e[1] * e[3]), 2 * weight * (e[1] * e[2] + e[0] * e[3]),
        weight * (-e[0] * e[0] - e[1] * e[1] + e[2] * e[2] + e[3] * e[3]));
    for (const Mat3<double>* t_ptr : {&t_euler, &t_quat}) {
      const Mat3<double>& t = *t_ptr;
      const Eigen::Vector3d f = g.ForceBody<double>(mass, t);
      const double tol = 4e-15 * weight;  // round-off of O(1) products, times W
      EXPECT_LT((f - t.transpose() * w_planet).norm(), tol);
      EXPECT_LT((f - euler_form).norm(), tol);
      EXPECT_LT((f - quat_form).norm(), tol);
    }
  }
}

}  // namespace rotation_test
}  // namespace aerofit

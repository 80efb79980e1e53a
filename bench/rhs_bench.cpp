// Cost of one right-hand-side evaluation, dynamics::EvaluateRhs<T, 13>, on the
// default-case capsule: in double (target <= 150 ns), and under ceres::Jet<double, N>
// for N = 13 (state only, as for a state Jacobian), 19 (13 states + 6 aero
// coefficients, as in a fit) and 26; also with the US 1976 atmosphere and with a
// table-form coefficient in place of a polynomial.
//
// Run by hand: build/bench/rhs_bench  (not a unit test).
#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include <cmath>
#include <string>
#include <vector>

#include "dynamics/equations_of_motion.hpp"
#include "tests/test_models.hpp"

namespace aerofit {
namespace {

using dynamics::QuaternionState;
using dynamics::VehicleModel;

constexpr double kDeg = M_PI / 180.0;

// 1000 m/s, alpha_T = 10 deg at phi_aT = 30 deg, rolling and coning: every term of
// the model is active (no structurally zero branch is taken).
QuaternionState<double> State() {
  const double v = 1000.0, at = 10 * kDeg, phi = 30 * kDeg;
  return testing::InitialState(v * std::cos(at), v * std::sin(at) * std::sin(phi),
                               v * std::sin(at) * std::cos(phi), 30.0, 5.0, -8.0, 0.02, 0.05, 0.1);
}

enum class Variant { kCapsule, kUs1976, kTableCoefficient };

VehicleModel<double> Model(Variant variant) {
  VehicleModel<double> m = testing::CapsuleModel();
  if (variant == Variant::kUs1976) m.atmosphere = dynamics::Atmosphere::Us1976();
  if (variant == Variant::kTableCoefficient) {
    // C_m0T as a 19-node table over alpha_T in [0, 90 deg] (the polynomial sampled),
    // the form a table from a wind tunnel would take.
    std::vector<double> nodes, values;
    for (int i = 0; i <= 18; ++i) {
      const double a = 5.0 * i * kDeg;
      nodes.push_back(a);
      values.push_back(-0.40 * a + 0.50 * a * a * a);
    }
    m.aero.c_m0_t =
        dynamics::Curve<double>::Table(dynamics::CurveArgument::kAlphaTotal, nodes, values);
  }
  return m;
}

// The aero parameters seeded after the 13 states, in this order (a fit of the
// capsule would free these first): C_AT0, C_NT1, C_m0T1, C_m0T3, C_m(q+ad)0,
// C_m(q+ad)2, then the rest. For the table variant the C_m0T entries are table
// values instead.
template <typename J>
std::vector<J*> Parameters(VehicleModel<J>* m) {
  auto& a = m->aero;
  std::vector<J*> p;
  auto poly_or_table = [&](dynamics::Curve<J>& c, int k) {
    return c.form == dynamics::Curve<J>::Form::kTable ? &c.values[3 * k + 2] : &c.coefficients[k];
  };
  p = {&a.c_a_t.coefficients[0],
       &a.c_n_t.coefficients[1],
       poly_or_table(a.c_m0_t, 1),
       poly_or_table(a.c_m0_t, 3),
       &a.c_m_q_plus_alpha_dot.coefficients[0],
       &a.c_m_q_plus_alpha_dot.coefficients[2],
       &a.c_a_t.coefficients[1],
       &a.c_a_t.coefficients[2],
       &a.c_n_t.coefficients[0],
       poly_or_table(a.c_m0_t, 0),
       poly_or_table(a.c_m0_t, 2),
       &a.c_lp.coefficients[0],
       &a.c_m_q_plus_alpha_dot.coefficients[1],
       &a.c_n_r_minus_beta_dot.coefficients[0],
       &a.c_n_r_minus_beta_dot.coefficients[1],
       &a.c_n_r_minus_beta_dot.coefficients[2]};
  return p;
}

void BM_RhsDouble(benchmark::State& state, Variant variant) {
  const VehicleModel<double> model = Model(variant);
  QuaternionState<double> x = State(), xdot;
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    dynamics::EvaluateRhs<double, 13>(model, x, &xdot);
    benchmark::DoNotOptimize(xdot);
  }
}

// Latency: each evaluation's input is the state plus a small multiple of the last
// output, as a Runge-Kutta stage's is, so evaluations cannot overlap. The
// integrators run this way; the throughput figure above is a lower bound.
void BM_RhsDoubleChain(benchmark::State& state, Variant variant) {
  const VehicleModel<double> model = Model(variant);
  const QuaternionState<double> x0 = State();
  QuaternionState<double> xdot = QuaternionState<double>::Zero();
  for (auto _ : state) {
    const QuaternionState<double> x = x0 + 1e-12 * xdot;
    dynamics::EvaluateRhs<double, 13>(model, x, &xdot);
  }
  benchmark::DoNotOptimize(xdot);
}

// N derivative directions: the 13 states, then N - 13 aero parameters.
template <int N>
void BM_RhsJet(benchmark::State& state, Variant variant) {
  static_assert(N >= 13 && N <= 13 + 16);
  using J = ceres::Jet<double, N>;
  VehicleModel<J> model = Model(variant).template cast<J>();
  const std::vector<J*> params = Parameters(&model);
  for (int k = 0; k < N - 13; ++k) params[k]->v[13 + k] = 1.0;
  const QuaternionState<double> x0 = State();
  Eigen::Matrix<J, 13, 1> x, xdot;
  for (int i = 0; i < 13; ++i) x[i] = J(x0[i], i);
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    dynamics::EvaluateRhs<J, 13>(model, x, &xdot);
    benchmark::DoNotOptimize(xdot);
  }
}

}  // namespace
}  // namespace aerofit

int main(int argc, char** argv) {
  using aerofit::Variant;
  struct Named {
    const char* name;
    Variant variant;
  };
  const Named variants[] = {{"capsule", Variant::kCapsule},
                            {"us1976", Variant::kUs1976},
                            {"table_cm0t", Variant::kTableCoefficient}};
  for (const Named& v : variants) {
    const std::string tail = std::string("/") + v.name;
    benchmark::RegisterBenchmark(("Rhs/double" + tail).c_str(), aerofit::BM_RhsDouble, v.variant);
    benchmark::RegisterBenchmark(("Rhs/double_chain" + tail).c_str(), aerofit::BM_RhsDoubleChain,
                                 v.variant);
    benchmark::RegisterBenchmark(("Rhs/Jet13" + tail).c_str(), aerofit::BM_RhsJet<13>, v.variant);
    benchmark::RegisterBenchmark(("Rhs/Jet19" + tail).c_str(), aerofit::BM_RhsJet<19>, v.variant);
    benchmark::RegisterBenchmark(("Rhs/Jet26" + tail).c_str(), aerofit::BM_RhsJet<26>, v.variant);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

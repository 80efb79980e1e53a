// Dormand-Prince 8(5,3) ("DOP853", Hairer, Norsett & Wanner, Solving ODEs I, II.10)
// templated on the scalar, with its 7th-order dense output (three extra stages).
// The eighth order is what makes a many-cycle shot at 1e-8 accuracy cheap: a few
// hundred steps where the 5th-order pair needs thousands.
//
// As in runge_kutta.hpp, step-size control and event location use value parts only.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

#include "dynamics/adaptive_stepper.hpp"
#include "dynamics/rk_stages.hpp"
#include "dynamics/runge_kutta.hpp"

namespace aerofit::dynamics {

namespace dop853 {
// The published DOP853 coefficients (Hairer's dop853.f): nodes c, stage matrix a
// (rows 12 = the 8th-order weights b, rows 13-15 the extra dense-output stages),
// the 5th- and 3rd-order error estimators, and the dense-output matrix d.
inline constexpr double kC[16] = {0.0,
                                  0.526001519587677318785587544488e-01,
                                  0.789002279381515978178381316732e-01,
                                  0.118350341907227396726757197510,
                                  0.281649658092772603273242802490,
                                  0.333333333333333333333333333333,
                                  0.25,
                                  0.307692307692307692307692307692,
                                  0.651282051282051282051282051282,
                                  0.6,
                                  0.857142857142857142857142857142,
                                  1.0,
                                  1.0,
                                  0.1,
                                  0.2,
                                  0.777777777777777777777777777778};
inline constexpr double kA[16][16] = {
    {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {5.26001519587677318785587544488e-2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2, 0, 0, 0, 0, 0, 0, 0, 0,
     0, 0, 0, 0, 0, 0},
    {2.95875854768068491816892993775e-2, 0, 8.87627564304205475450678981324e-2, 0, 0, 0, 0, 0, 0, 0,
     0, 0, 0, 0, 0, 0},
    {2.41365134159266685502369798665e-1, 0, -8.84549479328286085344864962717e-1,
     9.24834003261792003115737966543e-1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {3.7037037037037037037037037037e-2, 0, 0, 1.70828608729473871279604482173e-1,
     1.25467687566822425016691814123e-1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {3.7109375e-2, 0, 0, 1.70252211019544039314978060272e-1, 6.02165389804559606850219397283e-2,
     -1.7578125e-2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {3.70920001185047927108779319836e-2, 0, 0, 1.70383925712239993810214054705e-1,
     1.07262030446373284651809199168e-1, -1.53194377486244017527936158236e-2,
     8.27378916381402288758473766002e-3, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {6.24110958716075717114429577812e-1, 0, 0, -3.36089262944694129406857109825,
     -8.68219346841726006818189891453e-1, 2.75920996994467083049415600797e1,
     2.01540675504778934086186788979e1, -4.34898841810699588477366255144e1, 0, 0, 0, 0, 0, 0, 0, 0},
    {4.77662536438264365890433908527e-1, 0, 0, -2.48811461997166764192642586468,
     -5.90290826836842996371446475743e-1, 2.12300514481811942347288949897e1,
     1.52792336328824235832596922938e1, -3.32882109689848629194453265587e1,
     -2.03312017085086261358222928593e-2, 0, 0, 0, 0, 0, 0, 0},
    {-9.3714243008598732571704021658e-1, 0, 0, 5.18637242884406370830023853209,
     1.09143734899672957818500254654, -8.14978701074692612513997267357,
     -1.85200656599969598641566180701e1, 2.27394870993505042818970056734e1,
     2.49360555267965238987089396762, -3.0467644718982195003823669022, 0, 0, 0, 0, 0, 0},
    {2.27331014751653820792359768449, 0, 0, -1.05344954667372501984066689879e1,
     -2.00087205822486249909675718444, -1.79589318631187989172765950534e1,
     2.79488845294199600508499808837e1, -2.85899827713502369474065508674,
     -8.87285693353062954433549289258, 1.23605671757943030647266201528e1,
     6.43392746015763530355970484046e-1, 0, 0, 0, 0, 0},
    {5.42937341165687622380535766363e-2, 0, 0, 0, 0, 4.45031289275240888144113950566,
     1.89151789931450038304281599044, -5.8012039600105847814672114227,
     3.1116436695781989440891606237e-1, -1.52160949662516078556178806805e-1,
     2.01365400804030348374776537501e-1, 4.47106157277725905176885569043e-2, 0, 0, 0, 0},
    {5.61675022830479523392909219681e-2, 0, 0, 0, 0, 0, 2.53500210216624811088794765333e-1,
     -2.46239037470802489917441475441e-1, -1.24191423263816360469010140626e-1,
     1.5329179827876569731206322685e-1, 8.20105229563468988491666602057e-3,
     7.56789766054569976138603589584e-3, -8.298e-3, 0, 0, 0},
    {3.18346481635021405060768473261e-2, 0, 0, 0, 0, 2.83009096723667755288322961402e-2,
     5.35419883074385676223797384372e-2, -5.49237485713909884646569340306e-2, 0, 0,
     -1.08347328697249322858509316994e-4, 3.82571090835658412954920192323e-4,
     -3.40465008687404560802977114492e-4, 1.41312443674632500278074618366e-1, 0, 0},
    {-4.28896301583791923408573538692e-1, 0, 0, 0, 0, -4.69762141536116384314449447206,
     7.68342119606259904184240953878, 4.06898981839711007970213554331,
     3.56727187455281109270669543021e-1, 0, 0, 0, -1.39902416515901462129418009734e-3,
     2.9475147891527723389556272149, -9.15095847217987001081870187138, 0},
};
// Embedded 3rd-order weights subtracted from B (E3 = B - b_hat3).
inline constexpr double kBhat3[12] = {
    0.244094488188976377952755905512,   0, 0, 0, 0, 0, 0, 0, 0.733846688281611857341361741547, 0, 0,
    0.220588235294117647058823529412e-1};
inline constexpr double kE5[12] = {0.1312004499419488073250102996e-1,
                                   0,
                                   0,
                                   0,
                                   0,
                                   -0.1225156446376204440720569753e1,
                                   -0.4957589496572501915214079952,
                                   0.1664377182454986536961530415e1,
                                   -0.3503288487499736816886487290,
                                   0.3341791187130174790297318841,
                                   0.8192320648511571246570742613e-1,
                                   -0.2235530786388629525884427845e-1};
inline constexpr double kD[4][16] = {
    {-0.84289382761090128651353491142e1, 0, 0, 0, 0, 0.56671495351937776962531783590,
     -0.30689499459498916912797304727e1, 0.23846676565120698287728149680e1,
     0.21170345824450282767155149946e1, -0.87139158377797299206789907490,
     0.22404374302607882758541771650e1, 0.63157877876946881815570249290,
     -0.88990336451333310820698117400e-1, 0.18148505520854727256656404962e2,
     -0.91946323924783554000451984436e1, -0.44360363875948939664310572000e1},
    {0.10427508642579134603413151009e2, 0, 0, 0, 0, 0.24228349177525818288430175319e3,
     0.16520045171727028198505394887e3, -0.37454675472269020279518312152e3,
     -0.22113666853125306036270938578e2, 0.77334326684722638389603898808e1,
     -0.30674084731089398182061213626e2, -0.93321305264302278729567221706e1,
     0.15697238121770843886131091075e2, -0.31139403219565177677282850411e2,
     -0.93529243588444783865713862664e1, 0.35816841486394083752465898540e2},
    {0.19985053242002433820987653617e2, 0, 0, 0, 0, -0.38703730874935176555105901742e3,
     -0.18917813819516756882830838328e3, 0.52780815920542364900561016686e3,
     -0.11573902539959630126141871134e2, 0.68812326946963000169666922661e1,
     -0.10006050966910838403183860980e1, 0.77771377980534432092869265740,
     -0.27782057523535084065932004339e1, -0.60196695231264120758267380846e2,
     0.84320405506677161018159903784e2, 0.11992291136182789328035130030e2},
    {-0.25693933462703749003312586129e2, 0, 0, 0, 0, -0.15418974869023643374053993627e3,
     -0.23152937917604549567536039109e3, 0.35763911791061412378285349910e3,
     0.93405324183624310003907691704e2, -0.37458323136451633156875139351e2,
     0.10409964950896230045147246184e3, 0.29840293426660503123344363579e2,
     -0.43533456590011143754432175058e2, 0.96324553959188282948394950600e2,
     -0.39177261675615439165231486172e2, -0.14972683625798562581422125276e3},
};
}  // namespace dop853

/// Continuous extension of one DOP853 step:
/// y(t0 + s h) = y0 + s(F0 + (1-s)(F1 + s(F2 + (1-s)(F3 + s(F4 + (1-s)(F5 + s F6)))))).
template <typename T, int N>
struct Dop853DenseStep {
  using Vec = Eigen::Matrix<T, N, 1>;
  double t0_s = 0.0, h_s = 0.0;
  Vec y0;
  Vec f[7];
  template <typename S>
  Vec At(const S& t) const {
    const S s = (t - S(t0_s)) / S(h_s);
    const S m = S(1) - s;
    Vec acc = f[6] * s;
    acc = (f[5] + acc) * m;
    acc = (f[4] + acc) * s;
    acc = (f[3] + acc) * m;
    acc = (f[2] + acc) * s;
    acc = (f[1] + acc) * m;
    acc = (f[0] + acc) * s;
    return y0 + acc;
  }
};

/// Adaptive DOP853. Rhs: bool(double t, const Vec& x, Vec* xdot). Same stepper
/// concept as DormandPrince (runge_kutta.hpp).
template <typename T, int N, typename Rhs>
class Dop853 : public AdaptiveStepper<T, N, Rhs> {
  using Base = AdaptiveStepper<T, N, Rhs>;
  using Base::Eval;
  using Base::h_, Base::s_, Base::t_, Base::y_;

 public:
  using Vec = Eigen::Matrix<T, N, 1>;

  Dop853(Rhs rhs, const RungeKuttaSettings& s) : Base(rhs, s) {}

  IntegrationStatus Start(double t0, const Vec& x0) { return this->Begin(t0, x0, &k_[0], 8); }

  IntegrationStatus Step(double t_limit) {
    using namespace dop853;
    for (;;) {
      double h = 0.0;
      bool last = false;
      if (const auto status = this->TrialStep(t_limit, &h, &last); status != IntegrationStatus::kOk)
        return status;
      if (!Stages(h)) return IntegrationStatus::kRhsFailed;
      Vec y_new;
      StageInput<12>(k_, y_, h, &y_new);  // row 12 of a: the 8th-order weights
      if (!Eval(t_ + h, y_new, &k_[12])) return IntegrationStatus::kRhsFailed;

      // Error norm as in Hairer's dop853: |h| err5^2 / sqrt(n (err5^2 + 0.01 err3^2)).
      double err5 = 0.0, err3 = 0.0;
      ErrorSums(y_new, &err5, &err3);
      double err = 0.0;
      if (err5 > 0.0 || err3 > 0.0) err = h * err5 / std::sqrt(N * (err5 + 0.01 * err3));
      if (!std::isfinite(err)) {
        if (!this->RetryAfterNonFinite(h)) return IntegrationStatus::kNonFinite;
        continue;
      }
      if (err <= 1.0) {
        // The dense output's three extra stages are computed only if this step is
        // interpolated (an output time or event inside it): most steps are not.
        PrepareDense(h, y_new);
        k_[0] = k_[12];
        const double fac = err > 0 ? 0.9 * InverseEighthRoot(err) : 6.0;
        this->Accept(h, last, t_limit, y_new, h * std::min(6.0, std::max(0.333, fac)));
        return IntegrationStatus::kOk;
      }
      this->Reject(h * std::max(0.2, 0.9 * InverseEighthRoot(err)));
    }
  }

  /// State at t within the last accepted step (computes the dense output on first
  /// use; a failure of the extra stages falls back to the 5th-order Hermite-free
  /// linear blend and is reported by dense_failed()).
  template <typename S>
  Vec Interpolate(const S& t) const {
    if (!dense_ready_) const_cast<Dop853*>(this)->FinishDense();
    return dense_.At(t);
  }
  double last_step_start() const { return dense_.t0_s; }
  bool dense_failed() const { return dense_failed_; }

 private:
  template <int S>
  static void StageInput(const Vec* k, const Vec& y0, double h, Vec* out) {
    StageSum<dop853::kA, S>(k, y0, h, out);
  }

  // Stages 1-11 of a step of size h from (t_, y_), k_[0] = f(t_, y_) given.
  bool Stages(double h) {
    return [&]<int... S>(std::integer_sequence<int, S...>) {
      Vec ys;
      return (
          (StageInput<S + 1>(k_, y_, h, &ys), Eval(t_ + dop853::kC[S + 1] * h, ys, &k_[S + 1])) &&
          ...);
    }
    (std::make_integer_sequence<int, 11>{});
  }

  // The sums of squares of the scaled 5th- and 3rd-order error estimates.
  void ErrorSums(const Vec& y_new, double* err5, double* err3) const {
    using namespace dop853;
    for (int i = 0; i < N; ++i) {
      double e5 = 0.0, e3 = 0.0;
      [&]<int... J>(std::integer_sequence<int, J...>) {
        ((e5 += kE5[J] * ScalarPart(k_[J][i]),
          e3 += (kA[12][J] - kBhat3[J]) * ScalarPart(k_[J][i])),
         ...);
      }
      (std::make_integer_sequence<int, 12>{});
      const double sc =
          s_.absolute_tolerance + s_.relative_tolerance * std::max(std::abs(ScalarPart(y_[i])),
                                                                   std::abs(ScalarPart(y_new[i])));
      *err5 += (e5 / sc) * (e5 / sc);
      *err3 += (e3 / sc) * (e3 / sc);
    }
  }

  // err^(-1/8) by three square roots (shorter latency than pow; the next step's
  // size, and with it every stage of the next step, waits on this).
  static double InverseEighthRoot(double err) { return 1.0 / std::sqrt(std::sqrt(std::sqrt(err))); }

  void PrepareDense(double h, const Vec& y_new) {
    dense_.t0_s = t_;
    dense_.h_s = h;
    dense_.y0 = y_;
    y_new_ = y_new;
    for (int j = 0; j < 13; ++j) k_step_[j] = k_[j];
    dense_ready_ = false;
  }
  void FinishDense() {
    dense_ready_ = true;
    if (!DenseOutput()) {
      dense_failed_ = true;
      const Vec dy = y_new_ - dense_.y0;
      dense_.f[0] = dy;
      for (int r = 1; r < 7; ++r) dense_.f[r].setZero();
    }
  }

  // Three extra stages, then the seven coefficient vectors of the interpolant, from
  // the stages saved by PrepareDense.
  bool DenseOutput() {
    using namespace dop853;
    const double h = dense_.h_s, t0 = dense_.t0_s;
    const double th = h;  // a double step: double x Jet is cheap
    Vec* k = k_step_;
    Vec ys;
    StageInput<13>(k, dense_.y0, h, &ys);
    if (!Eval(t0 + kC[13] * h, ys, &k[13])) return false;
    StageInput<14>(k, dense_.y0, h, &ys);
    if (!Eval(t0 + kC[14] * h, ys, &k[14])) return false;
    StageInput<15>(k, dense_.y0, h, &ys);
    if (!Eval(t0 + kC[15] * h, ys, &k[15])) return false;
    const Vec dy = y_new_ - dense_.y0;
    dense_.f[0] = dy;
    dense_.f[1] = th * k[0] - dy;
    dense_.f[2] = 2.0 * dy - th * (k[12] + k[0]);
    for (int r = 0; r < 4; ++r) {
      Vec acc = kD[r][0] * k[0];
      for (int j = 5; j < 16; ++j) acc += kD[r][j] * k[j];
      dense_.f[3 + r] = th * acc;
    }
    return true;
  }

  Dop853DenseStep<T, N> dense_;
  Vec y_new_;
  Vec k_[13];
  Vec k_step_[16];  // the last accepted step's stages, for its dense output
  bool dense_ready_ = true, dense_failed_ = false;
};

}  // namespace aerofit::dynamics

// atan(t) for |t| <= 0.66, inlined: the rational form of Cephes' atan.c (S. L. Moshier,
// "Methods and Programs for Mathematical Functions"), t + t z P(z) / Q(z), z = t^2,
// within 1 ulp of glibc's atan (tests/atan_kernel_test.cpp).
//
// Why: the right-hand side takes three wind angles per evaluation, and the total
// angle of attack is on its critical path (alpha_T -> static coefficients -> force ->
// alpha_dot -> moment). glibc's atan is a call (every live register spilled around
// it) of about 60 cycles' latency; this kernel is about 30, and inlined
// (docs/performance.md).
#pragma once

namespace aerofit::dynamics {

/// Largest |t| the kernel is accurate for (Cephes' first range, tan 33.4 deg).
inline constexpr double kAtanKernelMaxArgument = 0.66;

/// atan(t), |t| <= kAtanKernelMaxArgument. P and Q evaluated in Estrin's scheme
/// (shorter dependency chains than Horner's; the same accuracy).
[[gnu::always_inline]] inline double AtanKernel(double t) {
  const double z = t * t;
  const double z2 = z * z;
  const double p = ((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z2 +
                    (-7.500855792314704667340e1 * z - 1.228866684490136173410e2)) *
                       z -
                   6.485021904942025371773e1;
  const double q = ((z + 2.485846490142306297962e1) * z2 +
                    (1.650270098316988542046e2 * z + 4.328810604912902668951e2)) *
                       z2 +
                   (4.853903996359136964868e2 * z + 1.945506571482613964425e2);
  return t + t * (z * p / q);
}

}  // namespace aerofit::dynamics

// Step 2 of a shot's reduction: the attitude along the arc for the tricyclic fit,
// and whether the fitted arms are an epicyclic motion above the noise.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "estimation/linear/linear_steps.hpp"
#include "estimation/toolkit/angle_wrap.hpp"

namespace aerofit::estimation {

AttitudeTrace TraceAttitude(const std::vector<StationMeasurement>& st, const VelocityDecay& decay) {
  AttitudeTrace trace;
  double prev_psi = 0.0;
  bool first = true;
  for (const auto& m : st) {
    AttitudeSample a;
    a.s_m = decay.DistanceAt(m.t_s);
    a.has_theta = m.present[kRangeTheta];
    a.has_psi = m.present[kRangePsi];
    a.theta_rad = m.value[kRangeTheta];
    a.sigma_theta_rad = a.has_theta ? m.sigma[kRangeTheta] : 1.0;
    a.sigma_psi_rad = a.has_psi ? m.sigma[kRangePsi] : 1.0;
    if (a.has_psi) {
      double v = m.value[kRangePsi];
      v = first ? WrappedAngleDifference(v) : prev_psi + WrappedAngleDifference(v - prev_psi);
      a.psi_rad = prev_psi = v;
      first = false;
    }
    if (a.has_theta) trace.angle_sigma_rad = std::max(trace.angle_sigma_rad, a.sigma_theta_rad);
    trace.samples.push_back(a);
  }
  return trace;
}

void CheckEpicyclicMotion(double angle_sigma, const LinearReductionOptions& o,
                          LinearReduction* out) {
  const TricyclicResult& tri = out->tricyclic;
  const double arm_max = std::max(std::abs(tri.k_fast), std::abs(tri.k_slow));
  out->epicyclic = arm_max > o.min_arm_to_noise * angle_sigma;
  if (!out->epicyclic) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "no epicyclic motion: the arms (%.3g deg) are below %.3g times the angle noise "
                  "(%.3g deg); moment coefficients not determined",
                  arm_max * 180 / M_PI, o.min_arm_to_noise, angle_sigma * 180 / M_PI);
    out->notes.push_back(line);
  }

  // A growing arm (McCoy's dynamic instability: 1/S_g > S_d (2 - S_d)) is what the
  // data show before any coefficient says so: named where its growth is 3 sigma.
  if (out->epicyclic)
    for (const auto& [name, lambda, index] :
         {std::tuple{"fast", tri.fast.damping_per_m, kLambdaFast},
          std::tuple{"slow", tri.slow.damping_per_m, kLambdaSlow}})
      if (lambda > 3 * tri.Sigma(index)) {
        char line[200];
        std::snprintf(line, sizeof line,
                      "the %s arm grows (lambda %.3g +- %.2g per m): dynamically unstable over "
                      "this arc",
                      name, lambda, tri.Sigma(index));
        out->notes.push_back(line);
      }
}

}  // namespace aerofit::estimation

// A reconstruction's verdict per channel (docs/reconstruct.md, "Verdict per
// channel"): whether a "converged" end point is the optimum the data support or a
// wrong minimum (a misfit channel, residuals coloured enough that the white-noise
// sigmas mean little), the 1-sigma corrected for coloured residuals beside the
// white-noise one, and which nodes lie outside the flown range.
#pragma once

#include <limits>
#include <string>

namespace aerofit::estimation {

/// A fitted channel whose normalised residual RMS exceeds this is a misfit: white
/// noise of the stated sigma gives 1 (at N = 60 samples, 1 +- 0.09).
inline constexpr double kVerdictRmsLimit = 1.5;
/// A 1-sigma corrected for coloured residuals more than this multiple of the
/// white-noise one (or a channel's mean whose 1-sigma grows by more for its colour)
/// makes the white-noise sigmas meaningless.
inline constexpr double kVerdictColourLimit = 3.0;

/// One fitted channel of one flight.
struct ChannelVerdict {
  /// Of the normalised residuals in time order (not mean-removed); NaN when not fitted.
  double lag1_autocorrelation = std::numeric_limits<double>::quiet_NaN();
  /// How much the 1-sigma of the channel's mean grows for its colour:
  /// sqrt(1 + 2 sum_{k=1}^{lags} r(k)) (SeriesColour::mean_variance_factor).
  double colour_sigma_ratio = std::numeric_limits<double>::quiet_NaN();
  int lags = 0;  // autocorrelation lags summed (estimation/flight/coloured_residuals.hpp)
  /// "ok"; "misfit" (normalised RMS > kVerdictRmsLimit); "coloured" (its colour ratio,
  /// or that of a parameter it contributes most to, > kVerdictColourLimit); empty
  /// when the channel is not fitted.
  std::string verdict;
  /// Its colour ratio, or that of a parameter it contributes most to, exceeds
  /// kVerdictColourLimit (whatever the verdict: a misfit is often coloured too).
  bool coloured = false;
};

/// A reported parameter (free term, bias, density scale, wind node): its white-noise
/// 1-sigma (as in the estimates) and the one corrected for coloured residuals, NaN
/// where there is no covariance or the parameter is undetermined.
struct ColouredSigma {
  std::string name;
  double white = std::numeric_limits<double>::quiet_NaN();
  double coloured = std::numeric_limits<double>::quiet_NaN();
  /// "FLIGHT CHANNEL" of the residual series contributing most to the corrected
  /// variance ("continuity and smoothing rows" when those do).
  std::string dominant_channel;
  int dominant_flight = -1, dominant_channel_index = -1;
};

/// The range of Mach and altitude a flight's best-estimate trajectory spans.
struct FlownRange {
  double mach_min = std::numeric_limits<double>::quiet_NaN();
  double mach_max = std::numeric_limits<double>::quiet_NaN();
  double altitude_min_m = std::numeric_limits<double>::quiet_NaN();
  double altitude_max_m = std::numeric_limits<double>::quiet_NaN();
};

/// A parameter at a node outside the flown range, and why it says so.
struct OutsideFlownRange {
  std::string name;
  std::string reason;  // "Mach node 0.8 outside the flown range Mach 1.86-3.24"
};

}  // namespace aerofit::estimation

#pragma once
// What a range fit or a flight reconstruction will hold at its peak, estimated from
// its inputs before anything is built, so that a problem too large for the machine
// is refused with the figure and the setting that changes it, instead of growing
// until the system kills it (issue 14, "bounded resources"; docs/decisions.md,
// "Memory estimate before a fit"). The model is the one the solver's structure
// gives (which matrices exist at once, of which size), with per-row constants
// measured by bench/station_memory.sh; docs/performance.md has the figures.
#include <cstdint>
#include <string>
#include <vector>

#include "aerofit/estimation/flight/flight_fit.hpp"
#include "aerofit/estimation/flight/flight_measurements.hpp"
#include "aerofit/estimation/range/measurements.hpp"
#include "aerofit/estimation/range/range_fit.hpp"
#include "aerofit/estimation/toolkit/free_coefficients.hpp"

namespace aerofit::estimation {

struct MemoryEstimate {
  std::uint64_t bytes = 0;     // the estimated peak
  std::int64_t residuals = 0;  // rows of the Jacobian
  std::int64_t columns = 0;    // parameters (tangent space)
  std::int64_t jacobian_entries =
      0;              // values the solver stores: dense rows x columns, or the blocks'
  bool dense = true;  // the linear solver's Jacobian is dense (range fit: DENSE_QR)
  /// What a job without a solver holds ("1,000,000 samples of 36 columns"); when set,
  /// Describe gives it instead of the Jacobian's shape.
  std::string made_of;
  /// "600,000 residuals x 19 parameters (dense Jacobian)": what the figure is made of.
  std::string Describe() const;
};

/// A range fit (FitRange) of these shots and free terms: DENSE_QR on the full
/// Jacobian and a dense-SVD covariance, each shot's trajectory in Jets.
MemoryEstimate EstimateRangeFitMemory(const std::vector<ShotMeasurements>& shots,
                                      const std::vector<FreeCoefficient>& free,
                                      const FitOptions& options);

/// A reconstruction (Reconstruct): block-sparse Jacobian (sparse Cholesky), the
/// segments' trajectories in Jets, the normal matrix of every parameter for the
/// covariance.
MemoryEstimate EstimateReconstructMemory(const std::vector<FlightMeasurements>& flights,
                                         const std::vector<FreeCoefficient>& free,
                                         const ReconstructOptions& options);

/// The most a fit, reconstruction or disperse may take: half of this machine's
/// physical memory (the rest is the machine's: its system, its other work) unless
/// SetMemoryLimit set it (the command's --max-memory-bytes or
/// AEROFIT_MAX_MEMORY_BYTES).
std::uint64_t MemoryLimit();
void SetMemoryLimit(std::uint64_t bytes);
/// True when the limit is the default (half of physical memory), for messages.
bool MemoryLimitIsDefault();
/// The limit for a message: "12 GiB (half of this machine's 24 GiB)", or just the
/// figure when it was set.
std::string MemoryLimitText();

/// Empty when `e` is within the limit; else one line for the user: the estimate,
/// what it is made of, the limit, and the settings that change either ("the fit
/// needs about ...").
std::string MemoryRefusal(const MemoryEstimate& e, const std::string& job);

/// "1.5 GiB", "312 MiB": a byte count for messages.
std::string FormatBytes(std::uint64_t bytes);

}  // namespace aerofit::estimation

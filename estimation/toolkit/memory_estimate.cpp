#include "estimation/toolkit/memory_estimate.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <thread>

#include "estimation/flight/segment_cost.hpp"
#include "estimation/range/shot_residual.hpp"

namespace aerofit::estimation {

namespace {

// The program, Ceres, glog and the data as read: measured at 28 MiB for a 1,000-
// station fit (bench/station_memory.sh), rounded up.
// The tangent size of a shot's or a segment's 13-state (quaternion on its manifold).
constexpr std::int64_t kStateTangent = 12;

constexpr std::uint64_t kBaseBytes = 48ull << 20;

// One Jet of the residual autodiff.
constexpr std::uint64_t JetBytes(int stride) { return 8ull * (stride + 1); }

// Per station of a shot evaluated in Jets: its trajectory sample (time and 13-state
// in Jets; counted three times over, as if the sample vector regrew, although
// the shot reserves it: the allocator's arenas per thread and Ceres' own buffers
// put the measured peak of a 10,000-station fit between 166 and 194 MiB from run to
// run), the station states taken from it (13 Jets) and the six residual Jets of
// DynamicAutoDiffCostFunction.
constexpr std::uint64_t kShotJetBytesPerStation =
    (3 * 14 + 13 + kRangeChannels) * JetBytes(kResidualStride);

// Dense Jacobians alive at once at the peak, the covariance: Ceres' dense-SVD
// covariance holds the Jacobian densely, Eigen's BDCSVD its working copy and the
// thin U (each rows x columns), on top of the Jacobian in compressed rows (8-byte
// value and 4-byte column per entry); the DENSE_QR solve before it holds three
// (Jacobian, the augmented copy and its Householder factor).
constexpr std::uint64_t kDenseCopies = 4;
constexpr std::uint64_t kCrsBytesPerEntry = 12;

// Square matrices of every parameter at the analysis and the covariance: the
// normal matrix, its eigenvectors, the pseudo-inverse and the covariance (and
// Ceres' own Gram matrix in the solve).
constexpr std::uint64_t kSquareCopies = 5;

int Threads(int requested) {
  if (requested > 0) return requested;
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? static_cast<int>(n) : 1;
}

std::uint64_t PhysicalMemory() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

std::uint64_t g_limit = 0;  // 0: the default

std::string Thousands(std::int64_t n) {
  const std::string digits = std::to_string(n);
  std::string out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out.push_back(',');
    out.push_back(digits[i]);
  }
  return out;
}

}  // namespace

std::string FormatBytes(std::uint64_t bytes) {
  char text[32];
  const double gib = static_cast<double>(bytes) / (1ull << 30);
  if (gib >= 1.0)
    std::snprintf(text, sizeof text, "%.1f GiB", gib);
  else if (bytes >= (1ull << 20))
    std::snprintf(text, sizeof text, "%.0f MiB", static_cast<double>(bytes) / (1ull << 20));
  else
    std::snprintf(text, sizeof text, "%llu byte%s", static_cast<unsigned long long>(bytes),
                  bytes == 1 ? "" : "s");
  return text;
}

std::string MemoryEstimate::Describe() const {
  if (!made_of.empty()) return made_of;
  return Thousands(residuals) + " residuals x " + Thousands(columns) + " parameters (" +
         (dense ? "dense Jacobian"
                : "block-sparse Jacobian, " + Thousands(jacobian_entries) + " entries") +
         ")";
}

MemoryEstimate EstimateRangeFitMemory(const std::vector<ShotMeasurements>& shots,
                                      const std::vector<FreeCoefficient>& free,
                                      const FitOptions& options) {
  MemoryEstimate e;
  std::int64_t terms = 0;
  for (const auto& f : free) terms += static_cast<std::int64_t>(f.terms.size());
  std::int64_t crs_entries = 0, memo_entries = 0;
  std::vector<std::int64_t> stations;
  for (const auto& s : shots) {
    const std::int64_t rows = static_cast<std::int64_t>(s.stations.size()) * kRangeChannels;
    e.residuals += rows;
    crs_entries += rows * (kStateTangent + terms);
    // Each shot's JacobianMemo: its last Jacobian (13 state columns and the terms)
    // and residuals, and the residuals of its last cost, kept beside Ceres' own.
    memo_entries += rows * (dynamics::kQuaternionStateSize + terms + 2);
    stations.push_back(static_cast<std::int64_t>(s.stations.size()));
  }
  e.columns = kStateTangent * static_cast<std::int64_t>(shots.size()) + terms;
  e.jacobian_entries = e.residuals * e.columns;
  e.dense = true;
  // The shots evaluated at once: the largest, one per thread.
  std::sort(stations.rbegin(), stations.rend());
  const int concurrent = std::min<int>(Threads(options.threads), static_cast<int>(stations.size()));
  std::uint64_t jet_stations = 0;
  for (int i = 0; i < concurrent; ++i) jet_stations += static_cast<std::uint64_t>(stations[i]);
  // Jet passes: the residual autodiff evaluates kResidualStride parameters at a time.
  e.bytes = kBaseBytes + jet_stations * kShotJetBytesPerStation +
            kDenseCopies * 8ull * static_cast<std::uint64_t>(e.jacobian_entries) +
            kCrsBytesPerEntry * static_cast<std::uint64_t>(crs_entries) +
            8ull * static_cast<std::uint64_t>(memo_entries) +
            kSquareCopies * 8ull * static_cast<std::uint64_t>(e.columns * e.columns);
  return e;
}

MemoryEstimate EstimateReconstructMemory(const std::vector<FlightMeasurements>& flights,
                                         const std::vector<FreeCoefficient>& free,
                                         const ReconstructOptions& options) {
  MemoryEstimate e;
  e.dense = false;
  std::int64_t terms = 0;
  for (const auto& f : free) terms += static_cast<std::int64_t>(f.terms.size());
  const int segments = std::max(1, options.segments);
  const std::int64_t per_flight = (options.gyro_bias ? 3 : 0) + (options.accel_bias ? 3 : 0) +
                                  (options.density_scale ? 1 : 0) + ImuParameters(options.imu);
  std::int64_t largest_segment_rows = 0, largest_segment_samples = 0;
  for (const auto& fl : flights) {
    std::int64_t values = 0;
    for (const auto& s : fl.samples)
      for (bool p : s.present) values += p ? 1 : 0;
    const std::int64_t rows =
        values + static_cast<std::int64_t>(dynamics::kQuaternionStateSize) * (segments - 1);
    e.residuals += rows;
    e.columns += kStateTangent * segments + per_flight;
    // A segment's rows see its state, the next one, the flight's own terms and the
    // shared aero terms.
    e.jacobian_entries += rows * (2 * kStateTangent + per_flight + terms);
    largest_segment_rows = std::max(largest_segment_rows, rows / segments + 1);
    largest_segment_samples = std::max(largest_segment_samples,
                                       static_cast<std::int64_t>(fl.samples.size()) / segments + 1);
  }
  e.columns += terms;
  // One segment in Jets at a time (the reconstruction evaluates on one thread): its
  // readings and its trajectory samples.
  const std::uint64_t jet_bytes = (static_cast<std::uint64_t>(largest_segment_rows) +
                                   2 * 14 * static_cast<std::uint64_t>(largest_segment_samples)) *
                                  JetBytes(kSegmentStride);
  // The solver's block-sparse Jacobian and the analysis' compressed rows of it.
  e.bytes = kBaseBytes + jet_bytes +
            (8ull + kCrsBytesPerEntry) * static_cast<std::uint64_t>(e.jacobian_entries) +
            kSquareCopies * 8ull * static_cast<std::uint64_t>(e.columns * e.columns);
  return e;
}

std::uint64_t MemoryLimit() {
  if (g_limit > 0) return g_limit;
  const std::uint64_t physical = PhysicalMemory();
  return physical > 0 ? physical / 2 : ~0ull;
}

std::string MemoryLimitText() {
  const std::uint64_t physical = PhysicalMemory();
  return FormatBytes(MemoryLimit()) +
         (MemoryLimitIsDefault() && physical > 0
              ? " (half of this machine's " + FormatBytes(physical) + ")"
              : std::string());
}

void SetMemoryLimit(std::uint64_t bytes) { g_limit = bytes; }

bool MemoryLimitIsDefault() { return g_limit == 0; }

std::string MemoryRefusal(const MemoryEstimate& e, const std::string& job) {
  const std::uint64_t limit = MemoryLimit();
  if (e.bytes <= limit) return {};
  return "the " + job + " needs about " + FormatBytes(e.bytes) + " of memory (" + e.Describe() +
         "), more than the limit of " + MemoryLimitText() +
         ": give fewer stations or samples, fewer shots or free terms, or raise the limit with "
         "aerofit --max-memory-bytes N (or "
         "AEROFIT_MAX_MEMORY_BYTES) on a machine that has it";
}

}  // namespace aerofit::estimation

// Independent per-shot work on a few threads: each index runs exactly once, on some
// thread, and the results go to per-index slots, so the outcome does not depend on
// the thread count (what Ceres' own parallel residual evaluation also guarantees up
// to the order of its sums).
#pragma once

#include <algorithm>
#include <atomic>
#include <system_error>
#include <thread>
#include <vector>

namespace aerofit::estimation {

/// Threads for a setting: `requested` if positive, else every core (at least 1).
inline int ThreadCount(int requested) {
  if (requested > 0) return requested;
  return std::max(1u, std::thread::hardware_concurrency());
}

/// Calls f(i) for i in [0, n) on up to `threads` threads. f must not throw.
template <typename F>
void ParallelFor(int n, int threads, const F& f) {
  const int workers = std::min(std::max(1, threads), n);
  if (workers <= 1) {
    for (int i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<int> next{0};
  const auto work = [&] {
    for (int i = next++; i < n; i = next++) f(i);
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers));
  // As many threads as can start: a thread the system refuses (std::system_error, at
  // an address-space or process limit) caps the pool there instead of aborting the
  // run, and the calling thread works too, so the work is done even with none.
  for (int w = 1; w < workers; ++w) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error&) {
      break;
    }
  }
  work();
  for (auto& t : pool) t.join();
}

}  // namespace aerofit::estimation

#pragma once
/// @file
/// What the benchmark programs share: this thread's CPU clock and a quantile of samples.

#include <algorithm>
#include <ctime>
#include <vector>

namespace robopack::bench {

/// This thread's CPU time [s] (CLOCK_THREAD_CPUTIME_ID: independent of the machine's load).
inline double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The q-quantile of `v` (nearest rank; 0 for no samples).
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(k, v.size() - 1)];
}

}  // namespace robopack::bench

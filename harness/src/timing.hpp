#pragma once
// Wall-clock stage timing shared by the run loop, `ades detect` and the benches.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace ades::harness {

using Clock = std::chrono::steady_clock;

/// ms since t0.
inline double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// The q-quantile (0..1) of v, linear between order statistics; NaN for no values.
inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double idx = q * double(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(idx)), hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (idx - double(lo));
}

}  // namespace ades::harness

#pragma once
/// @file jitterStatistics.h
/// Wake-up latency statistics of a periodic loop, from a histogram preallocated before the run.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace rigbench::hw {

/// Latency of each wake-up past its absolute deadline [s] over one run (>= 0: a loop sleeping to
/// an absolute deadline can only wake late). Percentiles are the upper edge of their histogram
/// bin, capped at the exact maximum; a percentile beyond the histogram's range is the maximum.
struct JitterStats {
  std::uint64_t samples = 0;      ///< wake-ups measured
  double p50 = 0.0;               ///< [s] median latency
  double p99 = 0.0;               ///< [s]
  double p999 = 0.0;              ///< [s] 99.9th percentile
  double max = 0.0;               ///< [s] largest latency (exact)
  double mean = 0.0;              ///< [s]
  std::uint64_t beyondRange = 0;  ///< samples above the histogram's range
  double binWidth = 0.0;          ///< [s] resolution of the percentiles
};

/// Fixed-size latency histogram.
class JitterHistogram {
 public:
  /// @param binWidth [s] > 0; @param bins >= 1 (the range is bins * binWidth).
  /// @throws std::invalid_argument naming the value otherwise. Setup code (allocates).
  explicit JitterHistogram(double binWidth = 1e-6, std::size_t bins = 20000);

  /// Clears all counts. @note real-time safe.
  void reset() noexcept;

  /// Adds one latency [s]; negative or NaN values count as 0.
  /// @note real-time safe: no allocation, no locks, no I/O.
  void record(double latency) noexcept;

  /// The statistics so far (O(bins); call after the run).
  JitterStats stats() const noexcept;

 private:
  double quantile(double q) const noexcept;

  double binWidth_;
  std::vector<std::uint64_t> counts_;
  std::uint64_t samples_ = 0;
  std::uint64_t beyond_ = 0;
  double max_ = 0.0;
  double sum_ = 0.0;
};

}  // namespace rigbench::hw

#include "hw/jitterStatistics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rigbench::hw {

JitterHistogram::JitterHistogram(double binWidth, std::size_t bins) : binWidth_(binWidth) {
  if (!(binWidth > 0.0) || !std::isfinite(binWidth)) {
    throw std::invalid_argument("JitterHistogram.binWidth = " + std::to_string(binWidth) +
                                ": must be finite and > 0");
  }
  if (bins == 0) throw std::invalid_argument("JitterHistogram.bins = 0: must be >= 1");
  counts_.assign(bins, 0);
}

void JitterHistogram::reset() noexcept {
  std::fill(counts_.begin(), counts_.end(), 0);
  samples_ = 0;
  beyond_ = 0;
  max_ = 0.0;
  sum_ = 0.0;
}

void JitterHistogram::record(double latency) noexcept {
  if (!(latency > 0.0)) latency = 0.0;
  ++samples_;
  sum_ += latency;
  max_ = std::max(max_, latency);
  const double bin = std::floor(latency / binWidth_);
  if (bin >= static_cast<double>(counts_.size())) {
    ++beyond_;
  } else {
    ++counts_[static_cast<std::size_t>(bin)];
  }
}

double JitterHistogram::quantile(double q) const noexcept {
  if (samples_ == 0) return 0.0;
  // The smallest latency with at least ceil(q n) samples at or below it.
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(samples_)));
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    cumulative += counts_[i];
    if (cumulative >= rank) return std::min(static_cast<double>(i + 1) * binWidth_, max_);
  }
  return max_;
}

JitterStats JitterHistogram::stats() const noexcept {
  JitterStats s;
  s.samples = samples_;
  s.p50 = quantile(0.5);
  s.p99 = quantile(0.99);
  s.p999 = quantile(0.999);
  s.max = max_;
  s.mean = samples_ > 0 ? sum_ / static_cast<double>(samples_) : 0.0;
  s.beyondRange = beyond_;
  s.binWidth = binWidth_;
  return s;
}

}  // namespace rigbench::hw

#include "core/diagnosis/fitMetrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rigbench::diagnosis {
namespace {

// Median of v (reordered in place); v must not be empty.
double medianInPlace(std::vector<double>& v) {
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

}  // namespace

double normalisedRmsError(const std::vector<double>& measured,
                          const std::vector<double>& simulated) {
  if (measured.size() != simulated.size()) {
    std::ostringstream out;
    out << "normalisedRmsError: measured has " << measured.size() << " samples, simulated "
        << simulated.size() << ": they must be the same length";
    throw std::invalid_argument(out.str());
  }
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    if (std::isfinite(measured[i]) && std::isfinite(simulated[i])) {
      sum += measured[i];
      ++count;
    }
  }
  if (count < 2) {
    std::ostringstream out;
    out << "normalisedRmsError: " << count
        << " sample pairs where both signals are finite: needs at least 2";
    throw std::invalid_argument(out.str());
  }
  const double mean = sum / static_cast<double>(count);
  double error = 0.0;
  double spread = 0.0;
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    if (std::isfinite(measured[i]) && std::isfinite(simulated[i])) {
      error += (measured[i] - simulated[i]) * (measured[i] - simulated[i]);
      spread += (measured[i] - mean) * (measured[i] - mean);
      low = std::min(low, measured[i]);
      high = std::max(high, measured[i]);
    }
  }
  if (!(spread > 0.0) || low == high) {  // exactly constant, whatever the mean's rounding
    std::ostringstream out;
    out << "normalisedRmsError: the measured signal is constant (" << mean << ") over its " << count
        << " finite samples: NRMSE is undefined";
    throw std::invalid_argument(out.str());
  }
  return std::sqrt(error / spread);
}

double fitPercent(const std::vector<double>& measured, const std::vector<double>& simulated) {
  return 100.0 * (1.0 - normalisedRmsError(measured, simulated));
}

double noiseFloorSigma(const std::vector<double>& signal) {
  constexpr int k = kNoiseFloorDifferenceOrder;
  // Binomial taps (-1)^j C(k, j) and the white-noise variance gain sum C(k, j)^2 = C(2k, k).
  constexpr std::array<double, k + 1> taps = {1.0, -3.0, 3.0, -1.0};
  constexpr double varianceGain = 20.0;
  constexpr double gaussianMad = 0.6744897501960817;  // Phi^-1(3/4)
  static_assert(k == 3, "taps and varianceGain are those of the 3rd difference");

  std::vector<double> d;
  d.reserve(signal.size());
  std::size_t finiteRun = 0;  // consecutive finite samples ending at i
  for (std::size_t i = 0; i < signal.size(); ++i) {
    finiteRun = std::isfinite(signal[i]) ? finiteRun + 1 : 0;
    if (finiteRun < static_cast<std::size_t>(k) + 1) continue;
    double value = 0.0;
    for (std::size_t j = 0; j <= static_cast<std::size_t>(k); ++j) value += taps[j] * signal[i - j];
    d.push_back(value);
  }
  if (d.size() < 8) {
    std::ostringstream out;
    out << "noiseFloorSigma: " << d.size() << " differences of order " << k << " from "
        << signal.size() << " samples: needs at least 8 (runs of " << k + 1
        << " consecutive finite samples)";
    throw std::invalid_argument(out.str());
  }
  const double centre = medianInPlace(d);
  for (double& value : d) value = std::abs(value - centre);
  const double mad = medianInPlace(d);
  return mad / (gaussianMad * std::sqrt(varianceGain));
}

}  // namespace rigbench::diagnosis

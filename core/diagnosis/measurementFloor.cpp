#include "core/diagnosis/measurementFloor.h"

#include <algorithm>
#include <cmath>

#include "core/diagnosis/fitMetrics.h"

namespace rigbench::diagnosis {

double quantisationStep(const std::vector<double>& signal) {
  std::vector<double> steps;
  double scale = 0.0;
  for (std::size_t i = 1; i < signal.size(); ++i) {
    if (!std::isfinite(signal[i]) || !std::isfinite(signal[i - 1])) continue;
    scale = std::max({scale, std::abs(signal[i]), std::abs(signal[i - 1])});
    const double step = std::abs(signal[i] - signal[i - 1]);
    if (step > 0.0) steps.push_back(step);
  }
  // Steps at the rounding level of the values themselves are not a lattice.
  const double negligible = 1e-12 * scale;
  steps.erase(std::remove_if(steps.begin(), steps.end(), [&](double s) { return s <= negligible; }),
              steps.end());
  if (steps.size() < 10) return 0.0;
  const double q = *std::min_element(steps.begin(), steps.end());
  std::size_t onLattice = 0;
  for (double s : steps) {
    const double multiple = s / q;
    // 1 % of a step: a log printed with 6 digits moves a multiple of q by up to 1e-3 q, while the
    // steps of a continuous (noisy) signal land that close to a multiple of the smallest step
    // only 2 % of the time.
    if (std::abs(multiple - std::round(multiple)) * q <= 0.01 * q + 4.0 * negligible) {
      ++onLattice;
    }
  }
  return static_cast<double>(onLattice) >= 0.9 * static_cast<double>(steps.size()) ? q : 0.0;
}

double measurementFloorSigma(const std::vector<double>& signal) {
  return std::max(noiseFloorSigma(signal), quantisationStep(signal) / std::sqrt(12.0));
}

}  // namespace rigbench::diagnosis

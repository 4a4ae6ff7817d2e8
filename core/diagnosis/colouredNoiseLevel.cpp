#include "core/diagnosis/colouredNoiseLevel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/diagnosis/fitMetrics.h"
#include "core/diagnosis/measurementFloor.h"

namespace rigbench::diagnosis {

namespace {

constexpr std::array<double, 4> kTaps = {1.0, -3.0, 3.0, -1.0};  // third difference

/// Autocovariance at lag k of the third difference of a unit-variance AR(1) sequence of pole a:
/// sum_ij c_i c_j a^|i - j + k|.
double thirdDifferenceAutocovariance(double a, int k) {
  double s = 0.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const int lag = std::abs(i - j + k);
      s += kTaps[static_cast<std::size_t>(i)] * kTaps[static_cast<std::size_t>(j)] *
           (lag == 0 ? 1.0 : std::pow(a, lag));
    }
  }
  return s;
}

double median(std::vector<double> x) {
  const auto mid = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
  std::nth_element(x.begin(), mid, x.end());
  return *mid;
}

}  // namespace

ColouredNoiseLevel colouredNoiseLevel(const std::vector<double>& signal, double maxPole) {
  if (!(maxPole >= 0.0 && maxPole <= 0.95)) {
    std::ostringstream out;
    out << "colouredNoiseLevel: maxPole " << maxPole << " is outside [0, 0.95]";
    throw std::invalid_argument(out.str());
  }
  ColouredNoiseLevel r;
  r.white = noiseFloorSigma(signal);  // throws for too few differences
  r.sigma = r.white;
  const double q = quantisationStep(signal);
  if (q > 0.0 && r.white <= q) return r;

  // Third differences; NaN where the four samples are not all finite (breaks the lags too).
  std::vector<double> u(signal.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<double> finite;
  finite.reserve(signal.size());
  for (std::size_t i = 3; i < signal.size(); ++i) {
    double v = 0.0;
    for (std::size_t j = 0; j < 4; ++j) v += kTaps[j] * signal[i - j];
    if (std::isfinite(v)) {
      u[i] = v;
      finite.push_back(v);
    }
  }
  const double centre = median(finite);
  for (double& v : finite) v = std::abs(v - centre);
  const double robustSigma = 1.482602218505602 * median(finite);
  if (!(robustSigma > 0.0)) return r;
  const double clip = 5.0 * robustSigma;
  for (double& v : u) {
    if (std::isfinite(v)) v = std::clamp(v - centre, -clip, clip);
  }
  std::array<double, 3> sum{0.0, 0.0, 0.0};
  std::array<double, 3> count{0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < u.size(); ++i) {
    for (std::size_t k = 0; k < 3 && i + k < u.size(); ++k) {
      if (std::isfinite(u[i]) && std::isfinite(u[i + k])) {
        sum[k] += u[i] * u[i + k];
        count[k] += 1.0;
      }
    }
  }
  if (count[2] < 8.0 || !(sum[0] > 0.0)) return r;
  const double gamma0 = sum[0] / count[0];
  const double rho1 = (sum[1] / count[1]) / gamma0;
  const double rho2 = (sum[2] / count[2]) / gamma0;
  double bestPole = 0.0, bestError = std::numeric_limits<double>::infinity();
  const int steps = static_cast<int>(std::lround(maxPole / 0.005));
  for (int s = 0; s <= steps; ++s) {
    const double a = std::min(maxPole, 0.005 * s);
    const double g0 = thirdDifferenceAutocovariance(a, 0);
    const double e1 = rho1 - thirdDifferenceAutocovariance(a, 1) / g0;
    const double e2 = rho2 - thirdDifferenceAutocovariance(a, 2) / g0;
    const double error = e1 * e1 + e2 * e2;
    if (error < bestError) {
      bestError = error;
      bestPole = a;
    }
  }
  r.pole = bestPole;
  r.sigma = std::sqrt(gamma0 / thirdDifferenceAutocovariance(bestPole, 0));
  r.coloured = true;
  return r;
}

}  // namespace rigbench::diagnosis

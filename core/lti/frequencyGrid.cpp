#include "core/lti/frequencyGrid.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rigbench::lti::detail {
namespace {
constexpr double kPi = 3.14159265358979323846;

// Frequency scale of a root: |r| for s-plane roots, |ln r|/T for z-plane roots (0 if none).
double rootFrequency(const TransferFunction& tf, std::complex<double> r) {
  if (!tf.isDiscrete()) return std::abs(r);
  if (std::abs(r) == 0.0) return 0.0;
  return std::abs(std::log(r)) / tf.sampleTime();
}
}  // namespace

std::vector<double> searchGrid(const TransferFunction& loop, const FrequencyGrid& grid) {
  if (!(grid.minRadPerS > 0.0 && grid.maxRadPerS > grid.minRadPerS &&
        std::isfinite(grid.maxRadPerS) && grid.pointsPerDecade >= 10)) {
    std::ostringstream msg;
    msg << "FrequencyGrid: need 0 < minRadPerS (" << grid.minRadPerS << ") < maxRadPerS ("
        << grid.maxRadPerS << ") and pointsPerDecade (" << grid.pointsPerDecade << ") >= 10";
    throw std::invalid_argument(msg.str());
  }
  double lo = grid.minRadPerS;
  double hi = grid.maxRadPerS;
  std::vector<std::complex<double>> roots = loop.poles();
  const auto z = loop.zeros();
  roots.insert(roots.end(), z.begin(), z.end());
  for (const auto& r : roots) {
    const double w = rootFrequency(loop, r);
    if (w > 0.0 && std::isfinite(w)) {
      lo = std::min(lo, 1e-3 * w);
      hi = std::max(hi, 1e3 * w);
    }
  }
  if (loop.isDiscrete()) {
    hi = kPi / loop.sampleTime();
    lo = std::min(lo, 1e-3 * hi);
  }
  const double decades = std::log10(hi / lo);
  const int n = std::max(2, static_cast<int>(std::ceil(decades * grid.pointsPerDecade)) + 1);
  std::vector<double> w(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    w[static_cast<std::size_t>(i)] = lo * std::pow(10.0, decades * i / (n - 1));
  }
  w.back() = hi;
  return w;
}

std::complex<double> pointOnBoundary(const TransferFunction& tf, double omegaRadPerS) {
  if (tf.isDiscrete()) return std::polar(1.0, omegaRadPerS * tf.sampleTime());
  return {0.0, omegaRadPerS};
}

double bisectLog(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200 && (b - a) > 1e-15 * b; ++i) {
    const double m = std::sqrt(a * b);
    if (!(m > a && m < b)) break;
    const double fm = f(m);
    if (fm == 0.0) return m;
    if ((fm > 0.0) == (fa > 0.0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return std::sqrt(a * b);
}

double maximiseLog(const std::function<double(double)>& f, double a, double b) {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double la = std::log(a);
  double lb = std::log(b);
  double l1 = lb - g * (lb - la);
  double l2 = la + g * (lb - la);
  double f1 = f(std::exp(l1));
  double f2 = f(std::exp(l2));
  for (int i = 0; i < 200 && (lb - la) > 1e-13; ++i) {
    if (f1 < f2) {
      la = l1;
      l1 = l2;
      f1 = f2;
      l2 = la + g * (lb - la);
      f2 = f(std::exp(l2));
    } else {
      lb = l2;
      l2 = l1;
      f2 = f1;
      l1 = lb - g * (lb - la);
      f1 = f(std::exp(l1));
    }
  }
  return std::exp((la + lb) / 2.0);
}

}  // namespace rigbench::lti::detail

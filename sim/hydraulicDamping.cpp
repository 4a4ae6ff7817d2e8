#include "sim/hydraulicDamping.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/common/validation.h"

namespace rigbench::sim {

MonotoneCubic::MonotoneCubic(const std::array<double, kMaxDampingKnots>& x,
                             const std::array<double, kMaxDampingKnots>& y, std::size_t n)
    : n_(n), x_(x), y_(y) {
  std::array<double, kMaxDampingKnots> delta{};
  for (std::size_t i = 0; i + 1 < n; ++i) delta[i] = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
  slope_[0] = delta[0];
  slope_[n - 1] = delta[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    // Fritsch-Carlson: zero slope at local extrema, weighted harmonic mean otherwise.
    if (delta[i - 1] * delta[i] <= 0.0) {
      slope_[i] = 0.0;
    } else {
      const double h0 = x[i] - x[i - 1];
      const double h1 = x[i + 1] - x[i];
      const double w0 = 2.0 * h1 + h0;
      const double w1 = h1 + 2.0 * h0;
      slope_[i] = (w0 + w1) / (w0 / delta[i - 1] + w1 / delta[i]);
    }
  }
}

MonotoneCubic::Basis MonotoneCubic::locate(double t) const {
  Basis b;
  if (t <= x_[0]) {
    b.clamp = -1;
    return b;
  }
  if (t >= x_[n_ - 1]) {
    b.clamp = 1;
    return b;
  }
  std::size_t i = 0;
  while (i + 2 < n_ && t > x_[i + 1]) ++i;
  const double h = x_[i + 1] - x_[i];
  const double s = (t - x_[i]) / h;
  const double s2 = s * s;
  const double s3 = s2 * s;
  b.segment = i;
  b.h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
  b.h10 = (s3 - 2.0 * s2 + s) * h;
  b.h01 = -2.0 * s3 + 3.0 * s2;
  b.h11 = (s3 - s2) * h;
  return b;
}

double MonotoneCubic::operator()(const Basis& b) const {
  if (b.clamp < 0) return y_[0];
  if (b.clamp > 0) return y_[n_ - 1];
  const std::size_t i = b.segment;
  return b.h00 * y_[i] + b.h10 * slope_[i] + b.h01 * y_[i + 1] + b.h11 * slope_[i + 1];
}

double MonotoneCubic::operator()(double t) const { return (*this)(locate(t)); }

void DampingCurve::prepare() { base = tanhByExp(sharpness * offset); }

HydraulicDamping::HydraulicDamping(const DampingConfig& config, double supplyPressure) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument(error);
  Validator("HydraulicDamping").positive("supplyPressure", supplyPressure).throwIfInvalid();
  supplyPressure_ = supplyPressure;
  referencePressure_ = config.referencePressure;
  linear_ = config.linear;
  amplitude_ = MonotoneCubic(config.openings, config.amplitudes, config.knotCount);
  sharpness_ = MonotoneCubic(config.openings, config.sharpness, config.knotCount);
  offset_ = MonotoneCubic(config.openings, config.offsets, config.knotCount);
}

DampingCurve HydraulicDamping::curve(double opening) const {
  return curve(opening, supplyPressure_);
}

DampingCurve HydraulicDamping::curve(double opening, double supplyPressure) const {
  const double o = std::abs(opening);
  // The three interpolants share the knots (config.openings): one search, one basis.
  const MonotoneCubic::Basis b = amplitude_.locate(o);
  DampingCurve c{(supplyPressure / referencePressure_) * amplitude_(b), sharpness_(b), offset_(b),
                 linear_, 0.0};
  c.prepare();
  return c;
}

}  // namespace rigbench::sim

#include "core/lti/frequencyAnalysis.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/lti/frequencyGrid.h"

namespace rigbench::lti {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using detail::bisectLog;
using detail::maximiseLog;
using detail::pointOnBoundary;
using detail::searchGrid;

// Sign changes of f on the grid, refined; grid points where f is exactly 0 count too.
std::vector<double> signChanges(const std::function<double(double)>& f,
                                const std::vector<double>& w) {
  std::vector<double> out;
  double prev = f(w[0]);
  if (prev == 0.0) out.push_back(w[0]);
  for (std::size_t i = 1; i < w.size(); ++i) {
    const double cur = f(w[i]);
    if (cur == 0.0) {
      out.push_back(w[i]);
    } else if (prev != 0.0 && (cur > 0.0) != (prev > 0.0)) {
      out.push_back(bisectLog(f, w[i - 1], w[i]));
    }
    prev = cur;
  }
  return out;
}

// Angle of the factor (x - r) along the boundary, continuous in w except at a root on it.
double factorAngle(const TransferFunction& tf, std::complex<double> x, std::complex<double> r,
                   double omega) {
  if (!tf.isDiscrete()) {
    // Re(jw - r) keeps the sign of -Re r: left-half-plane roots give a continuous principal
    // angle; right-half-plane roots are written as -(r - jw).
    if (r.real() > 0.0) return kPi + std::arg(r - x);
    return std::arg(x - r);
  }
  const double theta = omega * tf.sampleTime();
  const double m = std::abs(r);
  if (m < 1.0) return theta + std::arg(1.0 - r * std::conj(x));  // x - r = x (1 - r/x)
  if (m > 1.0) return std::arg(-r) + std::arg(1.0 - x / r);      // x - r = -r (1 - x/r)
  return std::arg(x - r);
}

// |H| with H = a/(den + num) evaluated from polynomials, so that poles of L are harmless.
double sensitivityMagnitude(const TransferFunction& loop, double w) {
  return std::abs(sensitivity(loop, w));
}
double complementaryMagnitude(const TransferFunction& loop, double w) {
  return std::abs(complementary(loop, w));
}

// Value of |S| (or |T|) as w -> inf for continuous loops; the value at pi/T for discrete ones.
double limitAtInfinity(const TransferFunction& loop, bool complementaryFunction) {
  const Polynomial& n = loop.numerator();
  const Polynomial& d = loop.denominator();
  const int deg = d.degree();
  const double ln = n.coefficient(deg);
  const double ld = d.coefficient(deg);
  return std::abs((complementaryFunction ? ln : ld) / (ld + ln));
}

Peak peakOf(const TransferFunction& loop, const FrequencyGrid& grid, bool complementaryFunction) {
  const auto mag = [&](double w) {
    return complementaryFunction ? complementaryMagnitude(loop, w) : sensitivityMagnitude(loop, w);
  };
  const std::vector<double> w = searchGrid(loop, grid);
  std::size_t best = 0;
  std::vector<double> m(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    m[i] = mag(w[i]);
    if (m[i] > m[best]) best = i;
  }
  Peak peak{m[best], w[best]};
  if (best > 0 && best + 1 < w.size()) {
    const double wm = maximiseLog(mag, w[best - 1], w[best + 1]);
    peak = {mag(wm), wm};
  }
  // The ends of the axis: w = 0 and (continuous) w -> inf.
  const double atZero = mag(0.0);
  if (atZero >= peak.value) peak = {atZero, 0.0};
  if (!loop.isDiscrete()) {
    const double atInf = limitAtInfinity(loop, complementaryFunction);
    if (atInf >= peak.value * (1.0 - 1e-12)) peak = {atInf, kInf};
  }
  return peak;
}

}  // namespace

std::complex<double> sensitivity(const TransferFunction& loop, double omegaRadPerS) {
  const std::complex<double> x = pointOnBoundary(loop, omegaRadPerS);
  const std::complex<double> d = loop.denominator().evaluate(x);
  return d / (d + loop.numerator().evaluate(x));
}

std::complex<double> complementary(const TransferFunction& loop, double omegaRadPerS) {
  const std::complex<double> x = pointOnBoundary(loop, omegaRadPerS);
  const std::complex<double> n = loop.numerator().evaluate(x);
  return n / (loop.denominator().evaluate(x) + n);
}

double unwrappedPhaseDeg(const TransferFunction& loop, double omegaRadPerS) {
  const std::complex<double> x = pointOnBoundary(loop, omegaRadPerS);
  const double k = loop.numerator().leadingCoefficient() / loop.denominator().leadingCoefficient();
  double phase = k < 0.0 ? -kPi : 0.0;
  for (const auto& z : loop.zeros()) phase += factorAngle(loop, x, z, omegaRadPerS);
  for (const auto& p : loop.poles()) phase -= factorAngle(loop, x, p, omegaRadPerS);
  return phase * 180.0 / kPi;
}

Margins margins(const TransferFunction& loop, const FrequencyGrid& grid) {
  const std::vector<double> w = searchGrid(loop, grid);
  const auto value = [&](double omega) { return loop.frequencyResponse(omega); };

  Margins out{};
  out.gainMargin = kInf;
  out.gainMarginDb = kInf;
  out.phaseCrossoverRadPerS = kNaN;
  out.gainMarginIsLower = false;
  out.phaseMarginDeg = kInf;
  out.gainCrossoverRadPerS = kNaN;

  // Phase crossings of -180 deg (mod 360) are exactly the points where L is real and negative,
  // so no unwrapping is needed: find the sign changes of Im L with Re L < 0.
  std::vector<double> phaseCrossings =
      signChanges([&](double omega) { return value(omega).imag(); }, w);
  if (loop.isDiscrete()) phaseCrossings.push_back(w.back());  // L is real at Nyquist
  for (double wc : phaseCrossings) {
    const std::complex<double> l = value(wc);
    // Reject sign changes through infinity (undamped poles) and positive-real crossings.
    if (!(l.real() < 0.0) || !std::isfinite(std::abs(l)) ||
        std::abs(l.imag()) > 1e-6 * std::abs(l)) {
      continue;
    }
    if (!out.allGainMargins.empty() &&
        std::abs(out.allGainMargins.back().frequencyRadPerS - wc) <= 1e-9 * wc) {
      continue;
    }
    const double g = 1.0 / std::abs(l);
    out.allGainMargins.push_back({g, 20.0 * std::log10(g), wc, g < 1.0});
  }
  for (const auto& p : out.allGainMargins) {
    if (std::abs(p.gainDb) < std::abs(out.gainMarginDb)) {
      out.gainMargin = p.gain;
      out.gainMarginDb = p.gainDb;
      out.phaseCrossoverRadPerS = p.frequencyRadPerS;
      out.gainMarginIsLower = p.lower;
    }
  }

  const std::vector<double> gainCrossings =
      signChanges([&](double omega) { return std::log(std::abs(value(omega))); }, w);
  for (double wc : gainCrossings) {
    double pm = 180.0 + std::arg(value(wc)) * 180.0 / kPi;  // in (0, 360]
    if (pm > 180.0) pm -= 360.0;
    if (std::abs(pm) < std::abs(out.phaseMarginDeg)) {
      out.phaseMarginDeg = pm;
      out.gainCrossoverRadPerS = wc;
    }
  }
  return out;
}

double closedLoopBandwidth(const TransferFunction& loop, const FrequencyGrid& grid) {
  const double t0 = std::abs(complementary(loop, 0.0));
  if (t0 == 0.0 || !std::isfinite(t0)) return kNaN;
  const double level = t0 / std::sqrt(2.0);
  const auto f = [&](double w) { return complementaryMagnitude(loop, w) - level; };
  const std::vector<double> w = searchGrid(loop, grid);
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (f(w[i]) < 0.0) return i == 0 ? w[0] : bisectLog(f, w[i - 1], w[i]);
  }
  return kInf;
}

double sensitivityBandwidth(const TransferFunction& loop, const FrequencyGrid& grid) {
  const double level = 1.0 / std::sqrt(2.0);
  if (sensitivityMagnitude(loop, 0.0) >= level) return 0.0;
  const auto f = [&](double w) { return sensitivityMagnitude(loop, w) - level; };
  const std::vector<double> w = searchGrid(loop, grid);
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (f(w[i]) >= 0.0) return i == 0 ? w[0] : bisectLog(f, w[i - 1], w[i]);
  }
  return kInf;
}

Peak sensitivityPeak(const TransferFunction& loop, const FrequencyGrid& grid) {
  return peakOf(loop, grid, false);
}

Peak complementaryPeak(const TransferFunction& loop, const FrequencyGrid& grid) {
  return peakOf(loop, grid, true);
}

}  // namespace rigbench::lti

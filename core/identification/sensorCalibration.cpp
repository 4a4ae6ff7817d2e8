#include "core/identification/sensorCalibration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rigbench::identification {

namespace {
void checkFinite(const std::vector<double>& v, const std::string& what) {
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) {
      throw std::invalid_argument(what + ": sample " + std::to_string(k) + " is not finite");
    }
  }
}
}  // namespace

Estimate averageReading(const std::vector<double>& samples, double resolution,
                        const std::string& what) {
  if (samples.size() < 2) {
    throw std::invalid_argument(what + ": " + std::to_string(samples.size()) +
                                " readings; need at least 2 to average");
  }
  if (!(resolution >= 0.0)) {
    throw std::invalid_argument(what + ": resolution = " + std::to_string(resolution) +
                                ": must be >= 0");
  }
  checkFinite(samples, what);
  const auto n = static_cast<double>(samples.size());
  double mean = 0.0;
  for (double v : samples) mean += v;
  mean /= n;
  double ss = 0.0;
  for (double v : samples) ss += (v - mean) * (v - mean);
  const double variance = ss / (n - 1.0);
  return {mean, std::sqrt(variance / n + resolution * resolution / 12.0)};
}

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y,
                const std::string& what) {
  if (x.size() != y.size()) {
    throw std::invalid_argument(what + ": " + std::to_string(x.size()) + " abscissae but " +
                                std::to_string(y.size()) + " ordinates");
  }
  if (x.size() < 3) {
    throw std::invalid_argument(what + ": " + std::to_string(x.size()) +
                                " points; a line with uncertainties needs at least 3");
  }
  checkFinite(x, what);
  checkFinite(y, what);
  const auto n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    mx += x[k];
    my += y[k];
  }
  mx /= n;
  my /= n;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  if (!(sxx > 0.0)) {
    throw std::invalid_argument(what + ": every point has the same abscissa " + std::to_string(mx) +
                                "; the test must vary it");
  }
  LineFit f;
  f.samples = x.size();
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double ss = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double r = y[k] - f.slope * x[k] - f.intercept;
    ss += r * r;
  }
  const double s2 = ss / (n - 2.0);
  f.residualSigma = std::sqrt(s2);
  f.slopeUncertainty = std::sqrt(s2 / sxx);
  f.interceptUncertainty = std::sqrt(s2 * (1.0 / n + mx * mx / sxx));
  f.covariance = -mx * s2 / sxx;
  return f;
}

LvdtCalibration lvdtFromStrokeEnds(const Estimate& retractedReading,
                                   const Estimate& extendedReading, double retractedLength,
                                   double extendedLength) {
  if (!(extendedLength > retractedLength)) {
    throw std::invalid_argument("LVDT calibration: extended length " +
                                std::to_string(extendedLength) + " m must exceed the retracted " +
                                std::to_string(retractedLength) + " m");
  }
  if (!(retractedReading.uncertainty >= 0.0) || !(extendedReading.uncertainty >= 0.0)) {
    throw std::invalid_argument("LVDT calibration: a reading's uncertainty is negative");
  }
  const double span = extendedLength - retractedLength;
  LvdtCalibration c;
  c.retractedReading = retractedReading;
  c.extendedReading = extendedReading;
  c.gain.value = (extendedReading.value - retractedReading.value) / span;
  const double u1 = retractedReading.uncertainty;
  const double u2 = extendedReading.uncertainty;
  c.gain.uncertainty = std::sqrt(u1 * u1 + u2 * u2) / span;
  c.offset.value = retractedReading.value - c.gain.value * retractedLength;
  // offset = r1 - (r2 - r1) L1 / span = r1 (1 + L1 / span) - r2 L1 / span.
  const double w1 = 1.0 + retractedLength / span;
  const double w2 = retractedLength / span;
  c.offset.uncertainty = std::sqrt(w1 * w1 * u1 * u1 + w2 * w2 * u2 * u2);
  return c;
}

StiffnessEstimate stiffnessFromLockedPiston(const std::vector<double>& forceN,
                                            const std::vector<double>& lengthM) {
  StiffnessEstimate e;
  e.line = fitLine(forceN, lengthM, "load-cell stiffness (LVDT length against force)");
  if (!(e.line.slope > 0.0)) {
    throw std::invalid_argument(
        "load-cell stiffness: the LVDT length does not grow with the force (slope " +
        std::to_string(e.line.slope) +
        " m/N); check that the piston is locked and the sensors' signs");
  }
  e.stiffness.value = 1.0 / e.line.slope;
  e.stiffness.uncertainty = e.line.slopeUncertainty / (e.line.slope * e.line.slope);
  return e;
}

ValveTrim valveTrimFromForces(const std::vector<double>& currentA,
                              const std::vector<double>& forceN, double currentResolutionA) {
  if (!(currentResolutionA >= 0.0)) {
    throw std::invalid_argument("valve trim: current resolution = " +
                                std::to_string(currentResolutionA) + " A: must be >= 0");
  }
  ValveTrim t;
  t.line = fitLine(currentA, forceN, "valve trim (force against current)");
  if (t.line.slope == 0.0) {
    throw std::invalid_argument("valve trim: the force does not change with the current");
  }
  const double m = t.line.slope;
  const double x0 = -t.line.intercept / m;
  t.currentOffset.value = x0;
  const double var = t.line.interceptUncertainty * t.line.interceptUncertainty +
                     x0 * x0 * t.line.slopeUncertainty * t.line.slopeUncertainty +
                     2.0 * x0 * t.line.covariance;
  t.currentOffset.uncertainty =
      std::sqrt(std::max(var, 0.0) / (m * m) + currentResolutionA * currentResolutionA / 12.0);
  return t;
}

}  // namespace rigbench::identification

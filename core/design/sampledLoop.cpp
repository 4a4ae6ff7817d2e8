#include "core/design/sampledLoop.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/common/validation.h"
#include "core/design/pdDesign.h"
#include "core/lti/discretisation.h"

namespace rigbench {

bool SampledLoopRules::isValid(std::string* error) const {
  Validator v("SampledLoopRules");
  v.require(maxCrossoverFraction > 0.0 && maxCrossoverFraction <= 1.0, "maxCrossoverFraction",
            maxCrossoverFraction, "must lie in (0, 1]");
  return v.report(error);
}

namespace {

std::string number(double x, int precision = 3) {
  std::ostringstream out;
  if (std::fabs(x) >= 100.0 && std::fabs(x) < 1e9) {
    out.setf(std::ios::fixed);  // "10000 rad/s", not "1e+04 rad/s"
    out.precision(0);
  } else {
    out.precision(precision);
  }
  out << x;
  return out.str();
}

std::string radAndHz(double w) {
  return number(w) + " rad/s (" + number(w / (2.0 * 3.14159265358979323846)) + " Hz)";
}

}  // namespace

SampledLoopCheck checkSampledLoop(const lti::TransferFunction& controllerZ,
                                  const lti::TransferFunction& designLoop, double inertia,
                                  const SampledLoopRules& rules) {
  std::string error;
  if (!rules.isValid(&error)) throw std::invalid_argument(error);
  if (!controllerZ.isDiscrete()) {
    throw std::invalid_argument("checkSampledLoop: the controller must be discrete (C(z))");
  }
  if (designLoop.isDiscrete()) {
    throw std::invalid_argument("checkSampledLoop: the design loop must be continuous (C(s) G(s))");
  }
  const double T = controllerZ.sampleTime();
  const lti::TransferFunction plant = lti::zeroOrderHold(jointPlant(inertia), T);
  const lti::TransferFunction loop = controllerZ * plant;

  SampledLoopCheck c;
  // Closed-loop poles: roots of den_C den_G + num_C num_G (no cancellation, so a hidden unstable
  // mode is not lost).
  const lti::Polynomial characteristic =
      loop.denominator() + loop.numerator();  // 1 + N/D = (D + N) / D
  c.closedLoopPoles = characteristic.roots();
  c.largestPoleMagnitude = 0.0;
  for (const auto& p : c.closedLoopPoles) {
    c.largestPoleMagnitude = std::max(c.largestPoleMagnitude, std::abs(p));
  }
  c.stable = c.largestPoleMagnitude < 1.0;
  c.sampledMargins = lti::margins(loop);

  c.nyquistRadPerS = 3.14159265358979323846 / T;
  c.crossoverLimitRadPerS = rules.maxCrossoverFraction * c.nyquistRadPerS;
  c.designCrossoverRadPerS = lti::margins(designLoop).gainCrossoverRadPerS;
  c.crossoverOk =
      std::isnan(c.designCrossoverRadPerS) || c.designCrossoverRadPerS < c.crossoverLimitRadPerS;

  const std::string rate = number(1.0 / T, 4) + " Hz";
  std::string reason;
  if (!c.stable) {
    reason = "the sampled loop at " + rate +
             " is unstable: a closed-loop pole lies at |z| = " + number(c.largestPoleMagnitude, 6) +
             ", outside the unit circle";
  }
  if (!c.crossoverOk) {
    if (!reason.empty()) reason += "; ";
    reason += "the design's crossover " + radAndHz(c.designCrossoverRadPerS) + " is " +
              number(c.designCrossoverRadPerS / c.nyquistRadPerS, 3) + " x pi/T, beyond the " +
              number(rules.maxCrossoverFraction, 3) +
              " x pi/T = " + radAndHz(c.crossoverLimitRadPerS) + " that " + rate +
              " supports (the sample rate must be at least " +
              number(2.0 / rules.maxCrossoverFraction, 3) + " x the crossover frequency)";
  }
  if (!reason.empty()) {
    reason += ".";
  } else {
    const lti::Margins& m = c.sampledMargins;
    reason = "the sampled loop at " + rate +
             " is stable (largest closed-loop pole |z| = " + number(c.largestPoleMagnitude, 4) +
             ")";
    if (!std::isnan(c.designCrossoverRadPerS)) {
      reason += ", crossover " + radAndHz(c.designCrossoverRadPerS) + " below " +
                number(rules.maxCrossoverFraction, 3) +
                " x pi/T = " + radAndHz(c.crossoverLimitRadPerS);
    }
    reason += "; sampled phase margin " +
              (std::isinf(m.phaseMarginDeg) ? std::string("inf") : number(m.phaseMarginDeg, 3)) +
              " deg, gain margin " +
              (std::isinf(m.gainMargin) ? std::string("inf") : number(m.gainMargin, 3)) +
              (m.gainMarginIsLower ? " (lower)" : "") + ".";
  }
  c.reason = reason;
  return c;
}

}  // namespace rigbench

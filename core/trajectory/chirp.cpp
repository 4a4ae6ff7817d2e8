#include "core/trajectory/chirp.h"

#include <cmath>

#include "core/common/validation.h"

namespace rigbench {

namespace {
constexpr double kTwoPi = 6.28318530717958647692;
}  // namespace

Chirp::Chirp(double offset, double amplitude, double f0Hz, double f1Hz, double duration,
             Sweep sweep)
    : offset_(offset),
      amplitude_(amplitude),
      f0_(f0Hz),
      f1_(f1Hz),
      duration_(duration),
      sweep_(sweep) {
  Validator v("Chirp");
  v.finite("offset", offset).finite("amplitude", amplitude).positive("duration", duration);
  if (sweep == Sweep::Logarithmic) {
    v.positive("f0Hz", f0Hz).positive("f1Hz", f1Hz);
  } else {
    v.nonNegative("f0Hz", f0Hz).nonNegative("f1Hz", f1Hz);
  }
  v.throwIfInvalid();
}

double Chirp::frequencyHz(double t) const noexcept {
  const double x = t / duration_;
  if (sweep_ == Sweep::Linear) return f0_ + (f1_ - f0_) * x;
  return f0_ * std::pow(f1_ / f0_, x);
}

TrajectorySample Chirp::sample(double t) const noexcept {
  if (t < 0.0 || t > duration_) return {offset_, 0.0, 0.0};
  const double f = frequencyHz(t);
  double phase = 0.0;        // phi(t) = 2 pi integral_0^t f
  double fDerivative = 0.0;  // f'(t), Hz/s
  if (sweep_ == Sweep::Linear) {
    fDerivative = (f1_ - f0_) / duration_;
    phase = kTwoPi * (f0_ * t + 0.5 * fDerivative * t * t);
  } else {
    const double logRatio = std::log(f1_ / f0_);
    fDerivative = f * logRatio / duration_;
    // integral of f0 k^(t/T) is f0 T (k^(t/T) - 1) / ln k; the limit k -> 1 is f0 t.
    phase = logRatio == 0.0 ? kTwoPi * f0_ * t : kTwoPi * (f - f0_) * duration_ / logRatio;
  }
  const double omega = kTwoPi * f;
  const double omegaDot = kTwoPi * fDerivative;
  const double s = std::sin(phase);
  const double c = std::cos(phase);
  return {offset_ + amplitude_ * s, amplitude_ * omega * c,
          amplitude_ * (omegaDot * c - omega * omega * s)};
}

}  // namespace rigbench

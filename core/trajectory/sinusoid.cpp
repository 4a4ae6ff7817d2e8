#include "core/trajectory/sinusoid.h"

#include <cmath>

#include "core/common/validation.h"

namespace rigbench {

namespace {
constexpr double kTwoPi = 6.28318530717958647692;
}  // namespace

Sinusoid::Sinusoid(double offset, double amplitude, double frequencyHz, double phase,
                   double duration)
    : offset_(offset),
      amplitude_(amplitude),
      omega_(kTwoPi * frequencyHz),
      phase_(phase),
      duration_(duration) {
  Validator v("Sinusoid");
  v.finite("offset", offset).finite("amplitude", amplitude).nonNegative("frequencyHz", frequencyHz);
  v.finite("phase", phase).positive("duration", duration);
  v.throwIfInvalid();
}

TrajectorySample Sinusoid::sample(double t) const noexcept {
  const double angle = omega_ * t + phase_;
  const double s = std::sin(angle);
  const double c = std::cos(angle);
  return {offset_ + amplitude_ * s, amplitude_ * omega_ * c, -amplitude_ * omega_ * omega_ * s};
}

}  // namespace rigbench

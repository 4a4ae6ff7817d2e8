#include "hw/startRamp.h"

#include <cmath>
#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench::hw {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

StartRamp::StartRamp(const Trajectory& inner, double maxVelocity)
    : inner_(inner), maxVelocity_(maxVelocity) {
  Validator("StartRamp").positive("maxVelocity", maxVelocity).throwIfInvalid();
}

void StartRamp::begin(double from) noexcept {
  to_ = inner_.sample(0.0).position;
  from_ = from;
  ramp_ = kPi * std::fabs(to_ - from_) / (2.0 * maxVelocity_);
}

TrajectorySample StartRamp::sample(double t) const noexcept {
  if (!(t < ramp_)) return inner_.sample(t - ramp_);
  TrajectorySample s;
  const double w = kPi / ramp_, half = 0.5 * (from_ - to_);
  if (t <= 0.0) {
    s.position = from_;
    return s;
  }
  s.position = to_ + half * (1.0 + std::cos(w * t));
  s.velocity = -half * w * std::sin(w * t);
  s.acceleration = -half * w * w * std::cos(w * t);
  return s;
}

}  // namespace rigbench::hw

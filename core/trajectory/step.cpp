#include "core/trajectory/step.h"

#include <cmath>

#include "core/common/validation.h"

namespace rigbench {

Step::Step(double stepTime, double from, double to, double duration)
    : stepTime_(stepTime), from_(from), to_(to), duration_(duration) {
  Validator v("Step");
  v.finite("stepTime", stepTime).finite("from", from).finite("to", to);
  v.require(std::isfinite(duration) && duration >= stepTime, "duration", duration,
            "must be finite and >= stepTime");
  v.throwIfInvalid();
}

TrajectorySample Step::sample(double t) const noexcept {
  return {t < stepTime_ ? from_ : to_, 0.0, 0.0};
}

}  // namespace rigbench

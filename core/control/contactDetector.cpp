#include "core/control/contactDetector.h"

#include <cmath>
#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench {

bool ContactDetectorConfig::isValid(std::string* error) const {
  return Validator("ContactDetectorConfig")
      .positive("forceStepThreshold", forceStepThreshold)
      .require(actuator == 1 || actuator == 2, "actuator", actuator, "must be 1 or 2")
      .report(error);
}

ContactDetector::ContactDetector(const ContactDetectorConfig& config) : config_(config) {
  std::string error;
  if (!config_.isValid(&error)) throw std::invalid_argument(error);
}

bool ContactDetector::update(double force, double t) noexcept {
  if (detected_ || !std::isfinite(force)) return detected_;
  if (havePrevious_ && std::abs(force - previous_) > config_.forceStepThreshold) {
    detected_ = true;
    detectionTime_ = t;
  }
  previous_ = force;
  havePrevious_ = true;
  return detected_;
}

void ContactDetector::reset() noexcept {
  havePrevious_ = false;
  detected_ = false;
  detectionTime_ = 0.0;
}

}  // namespace rigbench

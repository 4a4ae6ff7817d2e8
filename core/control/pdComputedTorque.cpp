#include "core/control/pdComputedTorque.h"

#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench {

bool PdComputedTorqueConfig::isValid(std::string* error) const {
  std::string gain_error;
  Validator v("PdComputedTorqueConfig");
  if (!gains.isValid(&gain_error)) v.require(false, "gains.kp", gains.kp, gain_error);
  v.positive("inertiaEstimate", inertiaEstimate);
  return v.report(error);
}

PdComputedTorque::PdComputedTorque(const PdComputedTorqueConfig& config) : config_(config) {
  std::string error;
  if (!config_.isValid(&error)) throw std::invalid_argument(error);
}

Status PdComputedTorque::doUpdate(const PositionControllerInput& in, double* torque) noexcept {
  const double ff = config_.feedforward ? in.desiredAcceleration : 0.0;
  *torque = config_.inertiaEstimate * (ff + config_.gains.kp * (in.desiredAngle - in.angle) +
                                       config_.gains.kd * (in.desiredVelocity - in.velocity));
  return Status::Ok;
}

}  // namespace rigbench

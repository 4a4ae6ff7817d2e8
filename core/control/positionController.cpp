#include "core/control/positionController.h"

#include <cmath>

namespace rigbench {

Status PositionController::update(const PositionControllerInput& in, double* torque) noexcept {
  if (torque == nullptr) return Status::InvalidInput;
  const bool finite = std::isfinite(in.desiredAngle) && std::isfinite(in.desiredVelocity) &&
                      std::isfinite(in.desiredAcceleration) && std::isfinite(in.angle) &&
                      std::isfinite(in.velocity);
  if (!finite) return Status::InvalidInput;
  return doUpdate(in, torque);
}

}  // namespace rigbench

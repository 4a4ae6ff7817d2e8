#pragma once
/// @file positionController.h
/// Common interface of the joint position controllers run by the 1 kHz control thread.

#include "core/common/status.h"

namespace rigbench {

/// What a position controller sees at one tick. Angles in rad, rates in rad/s, rad/s^2.
struct PositionControllerInput {
  double desiredAngle = 0.0;
  double desiredVelocity = 0.0;
  double desiredAcceleration = 0.0;
  double angle = 0.0;     ///< measured gamma
  double velocity = 0.0;  ///< estimated gamma'
};

/// A joint position controller: angle error in, joint torque [N m] out.
///
/// Configuration is validated at construction (which may throw); update() only checks that its
/// inputs are finite and then calls the implementation.
class PositionController {
 public:
  virtual ~PositionController() = default;
  PositionController(const PositionController&) = delete;
  PositionController& operator=(const PositionController&) = delete;

  /// One control step.
  /// @param input the reference and the measurement of this tick.
  /// @param torque receives the joint torque command [N m]; untouched unless Status::Ok.
  /// @return Status::InvalidInput for a non-finite input or a null output, else the
  ///         implementation's status.
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  Status update(const PositionControllerInput& input, double* torque) noexcept;

  /// Clears the running state (integrators, filter memory).
  /// @note real-time safe.
  virtual void reset() noexcept = 0;

 protected:
  PositionController() = default;
  /// Called with finite inputs and a valid output pointer. @note real-time safe.
  virtual Status doUpdate(const PositionControllerInput& input, double* torque) noexcept = 0;
};

}  // namespace rigbench

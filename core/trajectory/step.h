#pragma once
/// @file step.h
/// A step from one value to another.

#include "core/trajectory/trajectory.h"

namespace rigbench {

/// position = from for t < stepTime, to for t >= stepTime. The velocity and acceleration are
/// reported as 0 everywhere (the true derivative is an impulse at the step; a controller that
/// feeds forward derivatives sees only the position jump).
class Step final : public Trajectory {
 public:
  /// @param stepTime s; @param from, to positions (rad); @param duration s, >= stepTime.
  /// @throws std::invalid_argument naming the value when not finite or duration < stepTime.
  Step(double stepTime, double from, double to, double duration);

  TrajectorySample sample(double t) const noexcept override;
  double duration() const override { return duration_; }

 private:
  double stepTime_, from_, to_, duration_;
};

}  // namespace rigbench

#pragma once
/// @file startRamp.h
/// A slow move to a trajectory's start, prepended when the arm rests elsewhere
/// (ControlLoopConfig::moveToStart): from the measured angle to the trajectory's start along a
/// half cosine whose peak velocity is the given limit, then the trajectory itself, shifted by the
/// ramp's duration.

#include "core/trajectory/trajectory.h"

namespace rigbench::hw {

class StartRamp final : public Trajectory {
 public:
  /// @param inner must outlive the ramp. @param maxVelocity [rad/s] > 0, peak ramp velocity.
  /// @throws std::invalid_argument for maxVelocity not finite and > 0.
  StartRamp(const Trajectory& inner, double maxVelocity);

  /// Prepends a ramp from `from` [rad] to the inner trajectory's start: duration
  /// T = pi |delta| / (2 maxVelocity), peak velocity maxVelocity at T / 2, peak acceleration
  /// pi maxVelocity / T. Without begin() (or with from at the start) the ramp is empty.
  /// @note real-time safe.
  void begin(double from) noexcept;
  /// Removes the ramp: the inner trajectory as it is. @note real-time safe.
  void clear() noexcept { ramp_ = 0.0; }
  /// [s] duration of the ramp (0 without one).
  double rampDuration() const noexcept { return ramp_; }
  double from() const noexcept { return from_; }
  double to() const noexcept { return to_; }

  /// @note real-time safe.
  TrajectorySample sample(double t) const noexcept override;
  double duration() const override { return inner_.duration() + ramp_; }

 private:
  const Trajectory& inner_;
  double maxVelocity_;
  double from_ = 0.0;
  double to_ = 0.0;
  double ramp_ = 0.0;
};

}  // namespace rigbench::hw

#pragma once
/// @file sinusoid.h
/// A sine wave with analytic derivatives.

#include "core/trajectory/trajectory.h"

namespace rigbench {

/// position = offset + amplitude sin(2 pi frequencyHz t + phase) for every t (the wave is not
/// switched off outside [0, duration]; duration only tells how long an experiment runs).
class Sinusoid final : public Trajectory {
 public:
  /// @param offset, amplitude rad; @param frequencyHz Hz (>= 0); @param phase rad;
  /// @param duration s (> 0).
  /// @throws std::invalid_argument naming the value when not finite or out of range.
  Sinusoid(double offset, double amplitude, double frequencyHz, double phase, double duration);

  TrajectorySample sample(double t) const noexcept override;
  double duration() const override { return duration_; }

 private:
  double offset_, amplitude_, omega_, phase_, duration_;
};

}  // namespace rigbench

#pragma once
/// @file chirp.h
/// A swept sine (chirp) with analytic derivatives.

#include "core/trajectory/trajectory.h"

namespace rigbench {

/// position = offset + amplitude sin(phi(t)) on [0, duration], with instantaneous frequency
/// f(t) = f0 + (f1 - f0) t / T (linear sweep) or f(t) = f0 (f1 / f0)^(t / T) (logarithmic sweep),
/// phi(t) = 2 pi integral_0^t f. Velocity and acceleration are the exact derivatives
/// (phi' = 2 pi f, phi'' = 2 pi f'). Outside [0, duration] the chirp is off: position = offset,
/// velocity = acceleration = 0.
class Chirp final : public Trajectory {
 public:
  enum class Sweep { Linear, Logarithmic };

  /// @param f0Hz, f1Hz start and end frequencies, Hz (>= 0; > 0 for a logarithmic sweep).
  /// @param duration T, s (> 0).
  /// @throws std::invalid_argument naming the value when not finite or out of range.
  Chirp(double offset, double amplitude, double f0Hz, double f1Hz, double duration,
        Sweep sweep = Sweep::Linear);

  TrajectorySample sample(double t) const noexcept override;
  double duration() const override { return duration_; }

  /// Instantaneous frequency at t in [0, duration], Hz.
  double frequencyHz(double t) const noexcept;

 private:
  double offset_, amplitude_, f0_, f1_, duration_;
  Sweep sweep_;
};

}  // namespace rigbench

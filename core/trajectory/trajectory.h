#pragma once
/// @file trajectory.h
/// A desired joint angle as a function of time, with its first two derivatives.

namespace rigbench {

/// One point of a trajectory: position (rad for joint angles), velocity and acceleration.
struct TrajectorySample {
  double position = 0.0;      ///< rad (or the unit of the trajectory)
  double velocity = 0.0;      ///< per s
  double acceleration = 0.0;  ///< per s^2
};

/// A trajectory defined for every t (s). Before 0 and after duration() each implementation says
/// what it returns (normally it holds its first / last value at rest). Implementations are
/// immutable after construction; construction (setup) may throw std::invalid_argument.
class Trajectory {
 public:
  virtual ~Trajectory() = default;

  /// The trajectory at time t, s (any finite value).
  /// @note real-time safe: no allocation, no locks, no I/O.
  virtual TrajectorySample sample(double t) const noexcept = 0;

  /// Time after which the trajectory holds still (or the excitation ends), s.
  virtual double duration() const = 0;

 protected:
  Trajectory() = default;
  Trajectory(const Trajectory&) = default;
  Trajectory& operator=(const Trajectory&) = default;
  Trajectory(Trajectory&&) = default;
  Trajectory& operator=(Trajectory&&) = default;
};

}  // namespace rigbench

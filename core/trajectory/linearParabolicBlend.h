#pragma once
/// @file linearParabolicBlend.h
/// Linear segments with parabolic blends through via points (Craig, "Introduction to Robotics",
/// section 7.3, "linear function with parabolic blends" for a path with via points).

#include <vector>

#include "core/trajectory/trajectory.h"

namespace rigbench {

/// Piecewise: a parabolic blend of constant acceleration +-a at every via point, straight lines
/// between them. Starts and ends at rest. The first and last via points are hit exactly; an
/// interior blend is centred on its via time, so the path rounds the corner and passes an
/// interior via point at distance a t_k^2 / 8 (t_k the blend length), as in Craig. Position and
/// velocity are continuous; the acceleration jumps between 0 and +-a at the junctions.
/// Before the first time the trajectory holds the first position, after the last the last one.
/// Samples are right-continuous: at the first via time the acceleration is already the first
/// blend's, at the last via time it is 0.
class LinearParabolicBlend final : public Trajectory {
 public:
  /// Through via points at given times, with blend acceleration magnitude `acceleration`
  /// (rad/s^2) at every via point (Craig eq. 7.24-7.31).
  /// @param times strictly increasing, s (at least two); @param positions one per time, finite.
  /// @throws std::invalid_argument naming the point/segment and the numbers when the sizes differ,
  ///   times do not increase, a value is not finite, acceleration <= 0, or the acceleration is
  ///   too low for a segment (blends that would overlap: the message gives the least acceleration
  ///   or the segment duration involved).
  LinearParabolicBlend(std::vector<double> times, std::vector<double> positions,
                       double acceleration);

  /// Via points with velocity and acceleration limits; the times are computed. Segment j gets
  /// duration |d_j| / maxVelocity + 2 maxVelocity / maxAcceleration (d_j its displacement), which
  /// keeps every line's speed <= maxVelocity and leaves room for the blends at both ends (each
  /// blend at most 2 maxVelocity / maxAcceleration long). Not time-optimal; simple and always
  /// feasible. Blends use exactly maxAcceleration.
  /// @param startTime time of the first via point, s.
  /// @throws std::invalid_argument for fewer than two points, non-finite values or limits <= 0.
  static LinearParabolicBlend withLimits(const std::vector<double>& positions, double maxVelocity,
                                         double maxAcceleration, double startTime = 0.0);

  TrajectorySample sample(double t) const noexcept override;
  /// Last via time (the trajectory starts at the first via time, normally 0), s.
  double duration() const override;

  const std::vector<double>& viaTimes() const { return times_; }
  const std::vector<double>& viaPositions() const { return positions_; }
  /// Blend acceleration magnitude, rad/s^2.
  double acceleration() const { return acceleration_; }
  /// Largest line speed, rad/s.
  double peakVelocity() const;

 private:
  // One polynomial piece: position(t) = p0 + v0 (t - t0) + a (t - t0)^2 / 2 for t >= t0.
  struct Piece {
    double t0, p0, v0, a;
  };

  std::vector<double> times_;
  std::vector<double> positions_;
  double acceleration_;
  std::vector<Piece> pieces_;  // in time order: blend, line, blend, ..., blend
};

}  // namespace rigbench

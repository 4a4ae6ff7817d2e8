#pragma once
/// @file feasibility.h
/// Checks that a joint trajectory stays within the actuators' capabilities before it is run
/// (thesis section 2.1.4: reject any trajectory that would exceed the velocity limits).

#include <string>

#include <Eigen/Core>

#include "core/kinematics/jointGeometry.h"
#include "core/trajectory/trajectory.h"

namespace rigbench {

/// What the two actuators can do. Lengths in m, velocities in m/s, forces in N (positive pushing).
struct ActuatorLimits {
  double maxVelocity = 0.0;   ///< m/s, largest |rho_i'| (> 0)
  double maxPushForce = 0.0;  ///< N, largest force, > 0 (about 900 N, Fig. 2.6)
  double maxPullForce = 0.0;  ///< N, most negative force, < 0 (about -700 N)
  Eigen::Vector2d minLength = Eigen::Vector2d::Zero();  ///< m, shortest actuator lengths (> 0)
  Eigen::Vector2d maxLength = Eigen::Vector2d::Zero();  ///< m, longest lengths (> minLength)

  /// Rules as listed above; messages name the field ("ActuatorLimits.maxPullForce = 5: ...").
  bool isValid(std::string* error) const;
};

/// Outcome of checkFeasibility().
struct FeasibilityReport {
  bool feasible = true;
  double time = 0.0;   ///< s, time of the first violation (0 when feasible)
  std::string reason;  ///< empty when feasible; else which actuator, which limit, value and limit
};

/// Least Jacobian norm (m/rad) accepted by default: below it the torque needs huge forces.
inline constexpr double kFeasibilityMinJacobianNorm = 1e-3;

/// Maps the trajectory through the joint and checks every sample from 0 to duration (step
/// sampleTime, the end point included): lengths rho = inverseKinematics(gamma) within
/// [minLength, maxLength]; velocities rho' = J gamma' within +-maxVelocity; forces of the minimum
/// 2-norm allocation of tau = inertia gamma'' within [maxPullForce, maxPushForce]; and |J| >=
/// minJacobianNorm (near-singular configurations). Stops at the first violation, e.g.
/// "t = 0.512 s: actuator 2 velocity -0.061 m/s exceeds the limit 0.035 m/s".
/// Setup code (allocates the reason string); not real-time safe.
/// @param inertia joint inertia about the axis, kg m^2 (> 0).
/// @param sampleTime s (> 0).
/// @throws std::invalid_argument for an invalid geometry or limits, inertia <= 0, sampleTime <= 0.
FeasibilityReport checkFeasibility(const Trajectory& trajectory, const JointGeometry& geometry,
                                   const ActuatorLimits& limits, double inertia, double sampleTime,
                                   double minJacobianNorm = kFeasibilityMinJacobianNorm);

}  // namespace rigbench

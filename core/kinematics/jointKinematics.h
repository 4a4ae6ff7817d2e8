#pragma once
/// @file jointKinematics.h
/// Inverse and direct kinematics, Jacobian and statics of the joint (thesis chapter 3).
///
/// Conventions (docs/kinematics.md): gamma in rad, lengths in m; an actuator force f_i > 0 pushes
/// (tends to lengthen the actuator); J = d rho / d gamma (m/rad), so rho' = J gamma' and
/// tau = J^T f. Actuator 1 is singular (J_1 = 0) at gamma = 0, actuator 2 at gamma = psi.
/// Every function here is real-time safe: fixed-size Eigen types, no allocation, no throw.

#include <Eigen/Core>

#include "core/common/status.h"
#include "core/kinematics/jointGeometry.h"

namespace rigbench {

/// Actuator lengths for a joint angle (eq. 3.1-3.2):
/// rho1 = sqrt(l1^2 + r^2 - 2 l1 r cos(gamma)), rho2 = sqrt(l2^2 + r^2 - 2 l2 r cos(psi - gamma)).
/// @param gamma joint angle, rad (any value; the lengths are 2 pi periodic).
/// @return [rho1, rho2], m.
/// @note real-time safe: no allocation, no locks, no I/O.
Eigen::Vector2d inverseKinematics(const JointGeometry& geometry, double gamma) noexcept;

/// Result of directKinematics().
struct DirectKinematicsResult {
  double gamma = 0.0;  ///< joint angle, rad, in (psi - pi, pi]
  int sensorUsed = 0;  ///< 1: gamma from rho1 (eq. 3.3), 2: from rho2 (eq. 3.4)
};

/// Tolerance on the arccos argument of eq. 3.3-3.4: an argument within [-1 - tol, 1 + tol] is
/// clamped to [-1, 1] (rounding and sensor noise at the stroke ends), beyond it the length is
/// unreachable.
inline constexpr double kDirectKinematicsCosineTolerance = 1e-9;

/// Joint angle from the two actuator lengths (eq. 3.3-3.4).
///
/// The better-conditioned sensor gives the angle: eq. 3.3, gamma = +-arccos((l1^2 + r^2 - rho1^2)
/// / (2 l1 r)), when rho1 > rho2, else eq. 3.4, gamma = psi -+ arccos((l2^2 + r^2 - rho2^2) /
/// (2 l2 r)). The other (redundant) length resolves the sign of the arccos: both branches are
/// mapped through inverseKinematics and the one whose other length is nearer the measured one is
/// kept. The pair of lengths determines gamma uniquely on the whole circle; the result is reported
/// in (psi - pi, pi] (the union of the two arccos ranges), which contains the workspace
/// (about -0.2 .. 0.8 rad). Only the length of the sensor used must be reachable; the redundant one
/// only needs to be finite and > 0 (so noise near its own singularity does no harm). Exact
/// lengths round-trip to about 1e-15 rad in the workspace; only near the ends of the reported range
/// (both arccos arguments near -1) does the precision fall to about 1e-8 rad.
/// @param rho measured actuator lengths [rho1, rho2], m (see measuredLengths()).
/// @param out receives the angle and the sensor used; untouched unless Ok.
/// @return Ok; InvalidInput if out is null, a length is NaN, infinite or <= 0, or the used length
///   is unreachable (arccos argument outside [-1, 1] by more than
///   kDirectKinematicsCosineTolerance).
/// @note real-time safe: no allocation, no locks, no I/O.
Status directKinematics(const JointGeometry& geometry, const Eigen::Vector2d& rho,
                        DirectKinematicsResult* out) noexcept;

/// Jacobian d rho / d gamma (eq. 3.8): [l1 r sin(gamma) / rho1; -l2 r sin(psi - gamma) / rho2],
/// m/rad. J_1 vanishes at gamma = 0 (actuator 1 singular), J_2 at gamma = psi (actuator 2
/// singular).
/// @note real-time safe: no allocation, no locks, no I/O.
Eigen::Vector2d jacobian(const JointGeometry& geometry, double gamma) noexcept;

/// Joint torque of a pair of actuator forces (eq. 3.9): tau = J^T f, N m.
/// @param J Jacobian, m/rad; @param f actuator forces, N, positive pushing.
/// @note real-time safe: no allocation, no locks, no I/O.
double jointTorque(const Eigen::Vector2d& J, const Eigen::Vector2d& f) noexcept;

/// Least-squares joint velocity from actuator velocities: gamma' = J^T rho' / (J^T J), rad/s.
/// Exact when rho' = J gamma'; averages the two sensors otherwise, weighting each by its
/// sensitivity. Returns 0 when J^T J is 0 (impossible for a valid geometry: the two actuators are
/// singular at different angles).
/// @note real-time safe: no allocation, no locks, no I/O.
double jointVelocity(const Eigen::Vector2d& J, const Eigen::Vector2d& rhoDot) noexcept;

/// Actuator lengths from the sensors (section 5.5.1): rho_i = rho_i0 + LVDT_i - F_s,i / k_s,i.
///
/// Sign convention: the LVDT measures the piston; the load cell sits in series with it. A pushing
/// (positive) force compresses the load cell by F_s / k_s, so the actuator is shorter than the
/// LVDT alone says; a pulling force stretches it and the actuator is longer.
/// @param lvdt LVDT readings, m (0 at rho_i0).
/// @param sensedForce load-cell forces F_s, N, positive pushing.
/// @param loadCellStiffness k_s of both load cells, N/m (> 0; the caller guarantees it).
/// @return [rho1, rho2], m.
/// @note real-time safe: no allocation, no locks, no I/O.
Eigen::Vector2d measuredLengths(const JointGeometry& geometry, const Eigen::Vector2d& lvdt,
                                const Eigen::Vector2d& sensedForce,
                                double loadCellStiffness) noexcept;

/// As above with one stiffness per load cell, N/m.
/// @note real-time safe: no allocation, no locks, no I/O.
Eigen::Vector2d measuredLengths(const JointGeometry& geometry, const Eigen::Vector2d& lvdt,
                                const Eigen::Vector2d& sensedForce,
                                const Eigen::Vector2d& loadCellStiffness) noexcept;

}  // namespace rigbench

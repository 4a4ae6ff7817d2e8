#pragma once
/// @file forceAllocation.h
/// Distribution of a joint torque over the two redundant actuators (thesis chapter 4, section 5.3).
///
/// J is the Jacobian d rho / d gamma of jointKinematics.h (m/rad); forces are in N, positive
/// pushing; torques in N m. Every solution satisfies J^T f = tau. All functions are real-time
/// safe: no allocation, no locks, no I/O, no throw.

#include <limits>

#include <Eigen/Core>

#include "core/common/status.h"

namespace rigbench {

/// Below this Jacobian norm (m/rad) the allocation is singular: no force pair produces a torque.
inline constexpr double kSingularJacobianNorm = 1e-9;

/// Minimum 2-norm forces (eq. 4.6): f = tau J / (J^T J). f is parallel to J; it minimises the
/// internal force, and an actuator near its own singularity carries almost nothing.
/// @param f receives the forces; untouched unless Ok.
/// @return Ok; InvalidInput on NaN/inf or null f; Singular if |J| < kSingularJacobianNorm.
/// @note real-time safe: no allocation, no locks, no I/O.
Status minimumTwoNorm(const Eigen::Vector2d& J, double tau, Eigen::Vector2d* f) noexcept;

/// Minimum infinity-norm forces (eq. 4.30): f = tau / (|j1| + |j2|) [sgn j1; sgn j2], with
/// sgn(0) = +1. Both forces have the same magnitude, the smallest peak force that gives tau.
/// @param f receives the forces; untouched unless Ok.
/// @return Ok; InvalidInput on NaN/inf or null f; Singular if |j1| + |j2| < kSingularJacobianNorm.
/// @note real-time safe: no allocation, no locks, no I/O.
Status minimumInfinityNorm(const Eigen::Vector2d& J, double tau, Eigen::Vector2d* f) noexcept;

/// Unit vector of the null space of J^T (eq. 4.31): n = [-j2; j1] / |J|, so J^T n = 0.
///
/// Sign convention: inside the workspace 0 < gamma < psi, j1 > 0 and j2 < 0, so both components of
/// n are positive: a positive pre-load F n makes both actuators push on the arm tip. Their
/// resultant lies along the arm (no torque) and points from the tip towards the joint axis,
/// i.e. it compresses the arm (the 50 N "pushing along the moment arm towards the joint axis" of
/// the Fig. 5.22 experiment); the reaction the arm passes to the joint axis points outward along
/// the arm, which is how eq. 4.31's "outward from the joint axis" is read here. The formula is
/// the same (and continuous) for every gamma; the resultant stays compressive whenever
/// r (l2 sin(psi - gamma) + l1 sin(gamma)) < l1 l2 sin(psi), which holds for all gamma with the
/// thesis geometry. docs/kinematics.md derives it.
/// @return n; the zero vector if |J| < kSingularJacobianNorm or J is not finite.
/// @note real-time safe: no allocation, no locks, no I/O.
Eigen::Vector2d nullSpaceDirection(const Eigen::Vector2d& J) noexcept;

/// Adds a pre-load along the null space (section 4.2.3): f += preloadN * nullSpaceDirection(J).
/// The torque J^T f is unchanged. Meant for the minimum 2-norm solution (the infinity-norm one
/// loses its equal-magnitude property).
/// @param preloadN pre-load, N; positive pushes both actuators (see nullSpaceDirection()).
/// @param f forces to modify in place; untouched unless Ok.
/// @return Ok; InvalidInput on NaN/inf or null f; Singular if |J| < kSingularJacobianNorm.
/// @note real-time safe: no allocation, no locks, no I/O.
Status addPreload(const Eigen::Vector2d& J, double preloadN, Eigen::Vector2d* f) noexcept;

/// Result of variableBandwidth().
struct VariableBandwidthResult {
  Eigen::Vector2d force = Eigen::Vector2d::Zero();  ///< f = fc + nullForce n, N
  double nullForce = 0.0;   ///< F_n, N, the null-space force added (positive: more pushing)
  int bindingActuator = 0;  ///< 1 or 2: the actuator with |f_i| = Fa; 0 if F_n = 0 was enough
};

/// Variable-bandwidth add-on (section 5.3, eq. 5.65-5.68): f = fc + F_n n with n =
/// nullSpaceDirection(J), choosing the F_n of least magnitude such that min_i |f_i| >= Fa (with
/// equality, to rounding, for the binding actuator when F_n != 0). The torque J^T f = J^T fc is
/// unchanged. Keeping both forces away from zero keeps both valves open.
///
/// For each actuator with n_i != 0 the admissible F_n form the complement of the open interval
/// between (-Fa - fc_i) / n_i and (Fa - fc_i) / n_i; the answer is 0 if 0 is admissible for both,
/// else the admissible interval end nearest 0 (the positive one on a tie). When n_i = 0 (the other
/// actuator at its singularity) F_n cannot change f_i.
/// @param fc forces of the controller's allocation, N.
/// @param Fa least force magnitude wanted, N (>= 0).
/// @param maxNullForce largest |F_n| allowed, N (> 0); default unbounded.
/// @param out receives the forces; untouched unless the status is Ok or Saturated.
/// @return Ok; Saturated when the constraint cannot be met (an actuator with n_i = 0 and
///   |fc_i| < Fa, or the F_n needed exceeds maxNullForce): out then holds the best usable answer
///   (the other actuator satisfied, F_n clipped to +-maxNullForce); Singular if
///   |J| < kSingularJacobianNorm; InvalidInput on NaN/inf, Fa < 0, maxNullForce <= 0 or null out.
/// @note real-time safe: no allocation, no locks, no I/O.
Status variableBandwidth(const Eigen::Vector2d& J, const Eigen::Vector2d& fc, double Fa,
                         VariableBandwidthResult* out,
                         double maxNullForce = std::numeric_limits<double>::infinity()) noexcept;

}  // namespace rigbench

#pragma once
/// @file jointGeometry.h
/// Kinematic parameters of the redundantly actuated revolute joint (thesis Fig. 3.3, Table 3.1).
///
/// The joint axis is the origin. The arm of radius r points at angle gamma. Actuator i runs from a
/// base pivot at distance lambda_i = k_i + r from the axis to the arm tip; pivot 1 lies at angle 0,
/// pivot 2 at angle psi. See docs/kinematics.md.

#include <string>

namespace rigbench {

/// Geometry of the joint. All lengths in m, psi in rad.
struct JointGeometry {
  double k1 = 0.0;     ///< m, base pivot 1 offset: lambda1 = k1 + r (> 0)
  double k2 = 0.0;     ///< m, base pivot 2 offset: lambda2 = k2 + r (> 0)
  double r = 0.0;      ///< m, arm radius, axis to actuator attachment (> 0)
  double rho10 = 0.0;  ///< m, actuator 1 length at LVDT zero (> 0)
  double rho20 = 0.0;  ///< m, actuator 2 length at LVDT zero (> 0)
  double psi = 0.0;    ///< rad, angle between the two base pivots seen from the axis, in (0, pi)

  /// Distance from the joint axis to base pivot 1, m.
  double lambda1() const { return k1 + r; }
  /// Distance from the joint axis to base pivot 2, m.
  double lambda2() const { return k2 + r; }

  /// Checks every length is finite and > 0, psi lies in (0, pi) and each pivot lies outside the
  /// arm's circle (lambda_i > r). Messages name the field, its value and the rule, e.g.
  /// "JointGeometry.r = -0.01: must be finite and > 0".
  /// @param error if not null, receives the messages ("; "-separated), empty when valid.
  bool isValid(std::string* error) const;

  /// The calibrated geometry of Table 3.1 (k1 22.30 cm, k2 22.29 cm, r 6.374 cm, rho10 22.09 cm,
  /// rho20 22.04 cm, psi 0.633 rad), in SI. The rig's values live in resources/rig.toml; this is
  /// the published reference for tests and defaults.
  static JointGeometry thesisTable31();
};

}  // namespace rigbench

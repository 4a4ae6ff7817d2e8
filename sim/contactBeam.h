#pragma once
/// @file contactBeam.h
/// The contact environment of the joint experiments (section 5.5): a rigid aluminium beam that
/// bends noticeably, touched by the end of a rod at about 0.49 m from the joint axis. One-sided
/// spring-damper: it pushes, never pulls (see ContactConfig).

#include "sim/jointConfig.h"

namespace rigbench::sim {

/// Force of the beam on the rod and the resulting joint torque.
struct ContactForce {
  double force = 0.0;   ///< N, F_b >= 0, pushing the rod out of the beam
  double torque = 0.0;  ///< N m, torque of F_b about the joint axis (-side radius F_b)
  bool touching = false;
};

/// @param gamma arm angle (rad); @param gammaDot its rate (rad/s).
/// @return zero force when disabled or not touching. @note real-time safe.
ContactForce contactForce(const ContactConfig& config, double gamma, double gammaDot) noexcept;

}  // namespace rigbench::sim

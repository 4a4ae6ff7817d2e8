#pragma once
/// @file contactBeam.h
/// The contact environment of the joint experiments (section 5.5): a rigid aluminium beam that
/// bends noticeably, touched by the end of a rod at about 0.49 m from the joint axis. One-sided:
/// it pushes, never pulls (see ContactConfig). Two forms: a massless spring-damper beam (the
/// published model), or a beam with a modal mass that the rod hits through a stiff local contact,
/// so that the impact has an impulsive part (the rig as built, docs/model.md 7.1).

#include "sim/jointConfig.h"

namespace rigbench::sim {

/// Force of the beam on the rod and the resulting joint torque.
struct ContactForce {
  double force = 0.0;   ///< N, F_b >= 0, pushing the rod out of the beam
  double torque = 0.0;  ///< N m, torque of F_b about the joint axis (-side radius F_b)
  bool touching = false;
};

/// Massless beam: F_b from the rod's travel alone (modalMass is not read).
/// @param gamma arm angle (rad); @param gammaDot its rate (rad/s).
/// @return zero force when disabled or not touching. @note real-time safe.
ContactForce contactForce(const ContactConfig& config, double gamma, double gammaDot) noexcept;

/// Contact and the beam's modal-mass motion: with modalMass = 0, contactForce(config, gamma,
/// gammaDot) and a zero acceleration (the deflection is not read); with modalMass > 0, F_b from
/// the gap g between the rod's travel and the modal mass's deflection (Hunt-Crossley,
/// F_b = max(0, g (contactStiffness + contactDissipation g'))), and the mass's acceleration
/// y'' = (F_b - stiffness y - damping y') / modalMass (m/s^2; the beam rings freely, y'' from its
/// own spring-damper, while the rod is off it).
/// @param deflection y (m), the modal mass's deflection along the rod's travel into the beam;
/// @param deflectionRate y' (m/s). @note real-time safe.
struct BeamContact {
  ContactForce contact;
  double beamAcceleration = 0.0;  ///< m/s^2, y''
};
BeamContact beamContact(const ContactConfig& config, double gamma, double gammaDot,
                        double deflection, double deflectionRate) noexcept;

}  // namespace rigbench::sim

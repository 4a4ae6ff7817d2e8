#include "sim/contactBeam.h"

#include <algorithm>

namespace rigbench::sim {

ContactForce contactForce(const ContactConfig& config, double gamma, double gammaDot) noexcept {
  ContactForce out;
  if (!config.enabled) return out;
  const double side = static_cast<double>(config.side);
  const double penetration = config.radius * side * (gamma - config.angle);
  if (penetration <= 0.0) return out;
  const double rate = config.radius * side * gammaDot;
  out.touching = true;
  // The beam only pushes: a fast retreat lets the damping term go negative, which a contact
  // cannot transmit.
  out.force = std::max(0.0, config.stiffness * penetration + config.damping * rate);
  out.torque = -side * config.radius * out.force;
  return out;
}

BeamContact beamContact(const ContactConfig& config, double gamma, double gammaDot,
                        double deflection, double deflectionRate) noexcept {
  BeamContact out;
  if (!config.enabled) return out;
  if (config.modalMass <= 0.0) {
    out.contact = contactForce(config, gamma, gammaDot);
    return out;
  }
  const double side = static_cast<double>(config.side);
  const double gap = config.radius * side * (gamma - config.angle) - deflection;
  if (gap > 0.0) {
    const double gapRate = config.radius * side * gammaDot - deflectionRate;
    out.contact.touching = true;
    // Hunt-Crossley: the dissipation grows with the indentation, so the force is continuous at
    // the touch (a damper term alone would jump by c v there); it pushes and never pulls.
    out.contact.force =
        std::max(0.0, gap * (config.contactStiffness + config.contactDissipation * gapRate));
    out.contact.torque = -side * config.radius * out.contact.force;
  }
  out.beamAcceleration = (out.contact.force - config.stiffness * deflection -
                          config.damping * deflectionRate) /
                         config.modalMass;
  return out;
}

}  // namespace rigbench::sim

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

}  // namespace rigbench::sim

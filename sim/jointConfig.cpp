#include "sim/jointConfig.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <toml++/toml.h>

#include "core/common/validation.h"
#include "core/params/parameterFile.h"
#include "sim/rigFileToml.h"

namespace rigbench::sim {

int JointSimulatorConfig::plantStepsPerControl() const {
  if (!(actuator.samplePeriod > 0.0)) return 0;
  return static_cast<int>(std::lround(controlPeriod / actuator.samplePeriod));
}

bool JointSimulatorConfig::isValid(std::string* error) const {
  Validator v("joint model");
  std::string inner;
  if (!geometry.isValid(&inner)) v.require(false, "geometry", 0.0, inner);
  if (!actuator.isValid(&inner)) v.require(false, "actuator", 0.0, inner);
  v.positive("inertia", inertia).positive("controlPeriod", controlPeriod);
  const int n = plantStepsPerControl();
  v.require(n >= 1 && n <= 100 &&
                std::abs(n * actuator.samplePeriod - controlPeriod) < 1e-9 * controlPeriod,
            "controlPeriod", controlPeriod,
            "must be a whole multiple (1..100) of actuator.samplePeriod");
  v.inRange("jointSubsteps", jointSubsteps, 1, 64);
  v.nonNegative("friction.viscous", friction.viscous)
      .nonNegative("friction.coulomb", friction.coulomb)
      .positive("friction.coulombVelocity", friction.coulombVelocity);
  v.finite("contact.angle", contact.angle)
      .require(contact.side == 1 || contact.side == -1, "contact.side", contact.side,
               "must be -1 or +1")
      .positive("contact.radius", contact.radius)
      .positive("contact.stiffness", contact.stiffness)
      .nonNegative("contact.damping", contact.damping)
      .nonNegative("contact.modalMass", contact.modalMass);
  if (contact.modalMass > 0.0) {
    v.positive("contact.contactStiffness", contact.contactStiffness)
        .nonNegative("contact.contactDissipation", contact.contactDissipation);
  }
  v.nonNegative("sensors.lvdtNoise", sensors.lvdtNoise);

  const UnmodelledEffectsConfig& e = effects;
  v.positive("effects.backlash.width", e.backlash.width)
      .positive("effects.backlash.hubInertia", e.backlash.hubInertia)
      .require(e.backlash.hubInertia < inertia, "effects.backlash.hubInertia",
               e.backlash.hubInertia, "must be below the arm inertia")
      .positive("effects.backlash.stiffness", e.backlash.stiffness)
      .nonNegative("effects.backlash.damping", e.backlash.damping);
  v.positive("effects.supply_pressure_drop.resistance", e.supplyPressureDrop.resistance)
      .require(e.supplyPressureDrop.minimumRatio > 0.0 && e.supplyPressureDrop.minimumRatio <= 1.0,
               "effects.supply_pressure_drop.minimumRatio", e.supplyPressureDrop.minimumRatio,
               "must lie in (0, 1]");
  v.positive("effects.mount_compliance.pushStiffness", e.mountCompliance.pushStiffness)
      .positive("effects.mount_compliance.pullStiffness", e.mountCompliance.pullStiffness)
      .positive("effects.mount_compliance.hardeningForce", e.mountCompliance.hardeningForce);
  v.nonNegative("effects.piston_friction.stictionPush", e.pistonFriction.stictionPush)
      .require(e.pistonFriction.stictionPull <= 0.0 && std::isfinite(e.pistonFriction.stictionPull),
               "effects.piston_friction.stictionPull", e.pistonFriction.stictionPull,
               "must be finite and <= 0 (a pulling force)")
      .nonNegative("effects.piston_friction.kinetic", e.pistonFriction.kinetic)
      .nonNegative("effects.piston_friction.pressureExponent", e.pistonFriction.pressureExponent)
      .positive("effects.piston_friction.stribeckVelocity", e.pistonFriction.stribeckVelocity)
      .positive("effects.piston_friction.smoothingVelocity", e.pistonFriction.smoothingVelocity);
  for (std::size_t i = 0; i < 2; ++i) {
    v.finite("effects.sensor_errors.lvdtOffset", e.sensorErrors.lvdtOffset[i])
        .positive("effects.sensor_errors.lvdtGain", e.sensorErrors.lvdtGain[i])
        .finite("effects.sensor_errors.forceOffset", e.sensorErrors.forceOffset[i])
        .positive("effects.sensor_errors.forceGain", e.sensorErrors.forceGain[i]);
  }
  v.inRange("effects.transport_delay.delay", e.transportDelay.delay, 0.0,
            kMaxDelaySteps * actuator.samplePeriod);
  v.positive("effects.resonance.frequencyHz", e.resonance.frequencyHz)
      .inRange("effects.resonance.dampingRatio", e.resonance.dampingRatio, 0.0, 2.0)
      .positive("effects.resonance.hubInertia", e.resonance.hubInertia)
      .require(e.resonance.hubInertia < inertia, "effects.resonance.hubInertia",
               e.resonance.hubInertia, "must be below the arm inertia");
  v.nonNegative("effects.lvdt_noise.noise", e.lvdtNoise.noise);
  return v.report(error);
}

namespace {

/// Reads optional keys of one table; a present key of the wrong type or out of range throws
/// naming the file, the key, the value and the rule.
class OptionalTable {
 public:
  OptionalTable(const toml::table& root, std::string name, std::string path)
      : name_(std::move(name)), path_(std::move(path)) {
    const toml::node* node = root.at_path(name_).node();
    if (node != nullptr && !node->is_table()) fail(nullptr, *node, "must be a table");
    table_ = node == nullptr ? nullptr : node->as_table();
  }

  void number(const char* key, double* value) const {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    if (!node->is_number()) fail(key, *node, "must be a number");
    *value = *node->value<double>();
  }
  /// A TOML integer (2.0 and 2.5 are refused, not truncated) within the range of int.
  void integer(const char* key, int* value) const {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    if (!node->is_integer()) fail(key, *node, "must be an integer");
    const std::int64_t x = *node->value_exact<std::int64_t>();
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) {
      fail(key, *node, "is out of range");
    }
    *value = static_cast<int>(x);
  }
  void flag(const char* key, bool* value) const {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    if (!node->is_boolean()) fail(key, *node, "must be true or false");
    *value = *node->value_exact<bool>();
  }
  void text(const char* key, std::string* value) const {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    if (!node->is_string()) fail(key, *node, "must be a string");
    *value = *node->value_exact<std::string>();
  }
  void pair(const char* key, std::array<double, 2>* value) const {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    const toml::array* a = node->as_array();
    if (a == nullptr || a->size() != 2) fail(key, *node, "must be an array of two numbers");
    for (std::size_t i = 0; i < 2; ++i) {
      const toml::node& element = (*a)[i];
      if (!element.is_number()) fail(key, *node, "must be an array of two numbers");
      (*value)[i] = *element.value<double>();
    }
  }

 private:
  const toml::node* find(const char* key) const {
    return table_ == nullptr ? nullptr : table_->get(key);
  }
  [[noreturn]] void fail(const char* key, const toml::node& node, const char* rule) const {
    const std::string full = key == nullptr ? name_ : name_ + "." + key;
    throw std::invalid_argument("rig file " + path_ + ": key '" + full +
                                "' = " + describeTomlValue(node) + ": " + rule);
  }
  std::string name_;
  std::string path_;
  const toml::table* table_ = nullptr;
};

ForceLoop parseForceLoop(const std::string& name, const std::string& path) {
  if (name == "lead_lag") return ForceLoop::LeadLag;
  if (name == "proportional") return ForceLoop::Proportional;
  if (name == "open_loop") return ForceLoop::OpenLoop;
  throw std::invalid_argument("rig file " + path + ": key 'joint_model.forceLoop' is '" + name +
                              "', must be lead_lag, proportional or open_loop");
}

}  // namespace

JointSimulatorConfig loadJointSimulatorConfig(const std::string& path) {
  return parseJointSimulatorConfig(readParameterFileText(path), path);
}

JointSimulatorConfig parseJointSimulatorConfig(const std::string& text, const std::string& path) {
  JointSimulatorConfig c;
  // The schema first, so that any other TOML file is refused as such, not for a missing key.
  const toml::table root = parseRigToml(text, path);
  const ParameterFile file = ParameterFile::parse(text, path);
  c.geometry = loadGeometry(file);
  c.inertia = file.number("joint.inertia");
  c.actuator = parseActuatorConfig(root, path);

  const OptionalTable model(root, "joint_model", path);
  model.number("controlPeriod", &c.controlPeriod);
  model.integer("jointSubsteps", &c.jointSubsteps);
  if (root.at_path("joint_model.forceLoop")) {
    std::string name;
    model.text("forceLoop", &name);  // a number or a flag is refused by name
    c.forceLoop = parseForceLoop(name, path);
  }
  model.number("frictionViscous", &c.friction.viscous);
  model.number("frictionCoulomb", &c.friction.coulomb);
  model.number("frictionCoulombVelocity", &c.friction.coulombVelocity);

  const OptionalTable contact(root, "contact", path);
  contact.flag("enabled", &c.contact.enabled);
  contact.number("angle", &c.contact.angle);
  contact.integer("side", &c.contact.side);
  contact.number("radius", &c.contact.radius);
  contact.number("stiffness", &c.contact.stiffness);
  contact.number("damping", &c.contact.damping);
  contact.number("modalMass", &c.contact.modalMass);
  contact.number("contactStiffness", &c.contact.contactStiffness);
  contact.number("contactDissipation", &c.contact.contactDissipation);

  const OptionalTable sensors(root, "sensors", path);
  sensors.number("lvdtNoise", &c.sensors.lvdtNoise);
  int seed = static_cast<int>(c.sensors.seed);
  sensors.integer("seed", &seed);
  if (seed < 0) {
    throw std::invalid_argument(
        "rig file " + path + ": key 'sensors.seed' = " + std::to_string(seed) + ": must be >= 0");
  }
  c.sensors.seed = static_cast<std::uint64_t>(seed);

  UnmodelledEffectsConfig& e = c.effects;
  const OptionalTable backlash(root, "effects.backlash", path);
  backlash.flag("enabled", &e.backlash.enabled);
  backlash.number("width", &e.backlash.width);
  backlash.number("hubInertia", &e.backlash.hubInertia);
  backlash.number("stiffness", &e.backlash.stiffness);
  backlash.number("damping", &e.backlash.damping);
  const OptionalTable drop(root, "effects.supply_pressure_drop", path);
  drop.flag("enabled", &e.supplyPressureDrop.enabled);
  drop.number("resistance", &e.supplyPressureDrop.resistance);
  drop.number("minimumRatio", &e.supplyPressureDrop.minimumRatio);
  const OptionalTable mount(root, "effects.mount_compliance", path);
  mount.flag("enabled", &e.mountCompliance.enabled);
  mount.number("pushStiffness", &e.mountCompliance.pushStiffness);
  mount.number("pullStiffness", &e.mountCompliance.pullStiffness);
  mount.number("hardeningForce", &e.mountCompliance.hardeningForce);
  const OptionalTable friction(root, "effects.piston_friction", path);
  friction.flag("enabled", &e.pistonFriction.enabled);
  friction.number("stictionPush", &e.pistonFriction.stictionPush);
  friction.number("stictionPull", &e.pistonFriction.stictionPull);
  friction.number("kinetic", &e.pistonFriction.kinetic);
  friction.number("pressureExponent", &e.pistonFriction.pressureExponent);
  friction.number("stribeckVelocity", &e.pistonFriction.stribeckVelocity);
  friction.number("smoothingVelocity", &e.pistonFriction.smoothingVelocity);
  const OptionalTable errors(root, "effects.sensor_errors", path);
  errors.flag("enabled", &e.sensorErrors.enabled);
  errors.pair("lvdtOffset", &e.sensorErrors.lvdtOffset);
  errors.pair("lvdtGain", &e.sensorErrors.lvdtGain);
  errors.pair("forceOffset", &e.sensorErrors.forceOffset);
  errors.pair("forceGain", &e.sensorErrors.forceGain);
  const OptionalTable delay(root, "effects.transport_delay", path);
  delay.flag("enabled", &e.transportDelay.enabled);
  delay.number("delay", &e.transportDelay.delay);
  const OptionalTable resonance(root, "effects.resonance", path);
  resonance.flag("enabled", &e.resonance.enabled);
  resonance.number("frequencyHz", &e.resonance.frequencyHz);
  resonance.number("dampingRatio", &e.resonance.dampingRatio);
  resonance.number("hubInertia", &e.resonance.hubInertia);
  const OptionalTable noise(root, "effects.lvdt_noise", path);
  noise.flag("enabled", &e.lvdtNoise.enabled);
  noise.number("noise", &e.lvdtNoise.noise);

  std::string error;
  if (!c.isValid(&error)) throw std::invalid_argument("rig file " + path + ": " + error);
  return c;
}

}  // namespace rigbench::sim

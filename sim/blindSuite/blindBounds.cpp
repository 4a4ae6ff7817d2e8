#include "sim/blindSuite/blindBounds.h"

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <toml++/toml.h>

namespace rigbench::diagnosis {

const std::vector<std::string>& catalogueEffectNames() {
  static const std::vector<std::string> names{
      "backlash",      "supply_pressure_drop", "mount_compliance", "piston_friction",
      "sensor_errors", "transport_delay",      "resonance",        "lvdt_noise"};
  return names;
}

const std::vector<std::string>& outOfCatalogueEffectNames() {
  static const std::vector<std::string> names{"valve_dead_band", "force_sensor_drift",
                                              "force_gain_ripple", "gravity_torque"};
  return names;
}

BlindBounds BlindBounds::builtIn() {
  // The one table of the blind suite's bounds (to be reconciled with the catalogue). Ranges are
  // what a worn or mis-built rig of this kind plausibly shows; units as in rig.toml.
  BlindBounds b;
  b.source_ = "built-in table";
  b.bounds_ = {
      {"backlash", "width", 5e-4, 1e-2},                  // rad
      {"backlash", "hubInertia", 0.005, 0.1},             // kg m^2
      {"backlash", "stiffness", 5e3, 1e5},                // N m/rad
      {"backlash", "damping", 2.0, 100.0},                // N m s/rad
      {"supply_pressure_drop", "resistance", 5e9, 3e11},  // Pa s/m^3
      // Below about 0.6 the simulator's actuators diverge (non-finite) on PRBS, chirp and the
      // standard trajectory once the pressure drop saturates (rig.toml's 0.3 included).
      {"supply_pressure_drop", "minimumRatio", 0.7, 0.9},
      {"mount_compliance", "pushStiffness", 2e5, 2e7},       // N/m
      {"mount_compliance", "pullStiffness", 2e5, 2e7},       // N/m
      {"mount_compliance", "hardeningForce", 50.0, 1000.0},  // N
      {"piston_friction", "stictionPush", 0.0, 100.0},       // N
      {"piston_friction", "stictionPull", -100.0, 0.0},      // N
      {"piston_friction", "kinetic", 0.0, 40.0},             // N
      {"piston_friction", "pressureExponent", 0.0, 2.0},     //
      {"piston_friction", "stribeckVelocity", 2e-4, 5e-3},   // m/s
      {"piston_friction", "smoothingVelocity", 5e-5, 5e-4},  // m/s
      {"sensor_errors", "lvdtOffset", -5e-4, 5e-4},          // m, each actuator
      {"sensor_errors", "lvdtGain", 0.95, 1.05},             //
      {"sensor_errors", "forceOffset", -20.0, 20.0},         // N
      {"sensor_errors", "forceGain", 0.9, 1.1},              //
      {"transport_delay", "delay", 2e-4, 1e-2},              // s
      {"resonance", "frequencyHz", 15.0, 200.0},             // Hz
      {"resonance", "dampingRatio", 0.01, 0.5},              //
      {"resonance", "hubInertia", 0.005, 0.2},               // kg m^2
      {"lvdt_noise", "noise", 5e-6, 1e-4},                   // m
      // Outside the catalogue (the blind suite's own mechanisms, blindRig.h).
      {"valve_dead_band", "width", 5.0, 30.0},         // N, dead band of the force commands
      {"force_sensor_drift", "rate", -10.0, 10.0},     // N/s, drift of each load cell's offset
      {"force_sensor_drift", "walk", 0.0, 3.0},        // N/sqrt(s), random-walk part
      {"force_gain_ripple", "amplitude", 0.1, 0.3},    // relative force-loop gain ripple
      {"force_gain_ripple", "frequencyHz", 0.3, 2.0},  // Hz
      {"force_gain_ripple", "phase", -3.141592653589793, 3.141592653589793},  // rad
      {"gravity_torque", "amplitude", 2.0, 8.0},                              // N m, unbalanced arm
      {"gravity_torque", "phase", -3.141592653589793, 3.141592653589793},     // rad
  };
  return b;
}

namespace {

bool rangeOf(const toml::node& node, double* lower, double* upper) {
  auto pair = [&](const toml::array& a) {
    if (a.size() != 2) return false;
    const auto lo = a[0].value<double>();
    const auto hi = a[1].value<double>();
    if (!lo || !hi) return false;
    *lower = *lo;
    *upper = *hi;
    return true;
  };
  if (const toml::array* a = node.as_array()) return pair(*a);
  const toml::table* t = node.as_table();
  if (t == nullptr) return false;
  for (const auto& [lo, hi] :
       {std::pair{"low", "high"}, std::pair{"lower", "upper"}, std::pair{"min", "max"}}) {
    const auto l = (*t)[lo].value<double>();
    const auto h = (*t)[hi].value<double>();
    if (l && h) {
      *lower = *l;
      *upper = *h;
      return true;
    }
  }
  if (const toml::array* a = (*t)["bounds"].as_array()) return pair(*a);
  return false;
}

}  // namespace

BlindBounds BlindBounds::fromCatalogueFile(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(
        path + ": cannot read the effects catalogue: " + std::string(e.description()));
  }
  BlindBounds b = builtIn();
  b.source_ = path;
  for (const std::string& effect : catalogueEffectNames()) {
    const toml::table* table = root["effects"][effect].as_table();
    if (table == nullptr) table = root[effect].as_table();
    if (table == nullptr) continue;
    if (const toml::table* held = (*table)["held"].as_table()) {
      for (const auto& [key, node] : *held) {
        if (const auto v = node.value<double>()) {
          std::string k(key.str());
          if (const auto bracket = k.find('['); bracket != std::string::npos) {
            if (k.compare(bracket, 3, "[0]") != 0) continue;
            k = k.substr(0, bracket);
          }
          std::string name = effect;
          name.append(".").append(k);
          b.held_.emplace_back(std::move(name), *v);
        }
      }
    }
    const toml::table* ranges = table;
    if (const toml::table* f = (*table)["fitted"].as_table()) {
      ranges = f;
    } else if (const toml::table* p = (*table)["parameters"].as_table()) {
      ranges = p;
    }
    std::vector<BlindParameterBounds> found;
    for (const auto& [key, node] : *ranges) {
      double lo = 0.0;
      double hi = 0.0;
      if (!rangeOf(node, &lo, &hi)) continue;
      std::string k(key.str());
      if (!(lo <= hi)) {
        std::string message = path;
        message.append(": ").append(effect).append(".").append(k).append(": lower bound ");
        message.append(std::to_string(lo)).append(" is above the upper bound ");
        message.append(std::to_string(hi));
        throw std::invalid_argument(message);
      }
      // "key[i]": one range for the whole array, the union of its elements'.
      if (const auto bracket = k.find('['); bracket != std::string::npos) k = k.substr(0, bracket);
      auto same = std::find_if(found.begin(), found.end(),
                               [&](const BlindParameterBounds& x) { return x.key == k; });
      if (same == found.end()) {
        found.push_back({effect, k, lo, hi});
      } else {
        same->lower = std::min(same->lower, lo);
        same->upper = std::max(same->upper, hi);
      }
    }
    if (found.empty()) continue;
    std::vector<BlindParameterBounds> kept;
    for (const BlindParameterBounds& x : b.bounds_) {
      if (x.effect != effect) kept.push_back(x);
    }
    kept.insert(kept.end(), found.begin(), found.end());
    b.bounds_ = std::move(kept);
  }
  return b;
}

BlindBounds BlindBounds::load(const std::string& path) {
  if (std::ifstream(path).good()) return fromCatalogueFile(path);
  return builtIn();
}

const BlindParameterBounds* BlindBounds::find(const std::string& effect,
                                              const std::string& key) const {
  for (const BlindParameterBounds& b : bounds_) {
    if (b.effect == effect && b.key == key) return &b;
  }
  return nullptr;
}

const BlindParameterBounds& BlindBounds::at(const std::string& effect,
                                            const std::string& key) const {
  const BlindParameterBounds* b = find(effect, key);
  if (b == nullptr) {
    throw std::invalid_argument("blind bounds: no bounds for " + effect + "." + key + " (" +
                                source_ + ")");
  }
  return *b;
}

const double* BlindBounds::held(const std::string& effect, const std::string& key) const {
  const std::string name = effect + "." + key;
  for (const auto& [k, v] : held_) {
    if (k == name) return &v;
  }
  return nullptr;
}

bool BlindBounds::contains(const std::string& effect, const std::string& key, double value) const {
  const BlindParameterBounds* b = find(effect, key);
  return b != nullptr && value >= b->lower && value <= b->upper;
}

std::string defaultCatalogueFile() {
  return std::string(RIGBENCH_RESOURCE_DIR) + "/effects-catalogue.toml";
}

}  // namespace rigbench::diagnosis

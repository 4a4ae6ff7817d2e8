#include "sim/diagnosis/effectsCatalogue.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <toml++/toml.h>

namespace rigbench::diagnosis {

namespace {

/// The double an (effect, key) names inside a configuration, or nullptr.
double* parameterSlot(const std::string& effect, const std::string& key,
                      sim::UnmodelledEffectsConfig& e) {
  auto pair = [&](const char* base, std::array<double, 2>& values) -> double* {
    const std::string b(base);
    if (key == b + "[0]") return &values[0];
    if (key == b + "[1]") return &values[1];
    return nullptr;
  };
  if (effect == "backlash") {
    if (key == "width") return &e.backlash.width;
    if (key == "hubInertia") return &e.backlash.hubInertia;
    if (key == "stiffness") return &e.backlash.stiffness;
    if (key == "damping") return &e.backlash.damping;
  } else if (effect == "supply_pressure_drop") {
    if (key == "resistance") return &e.supplyPressureDrop.resistance;
    if (key == "minimumRatio") return &e.supplyPressureDrop.minimumRatio;
  } else if (effect == "mount_compliance") {
    if (key == "pushStiffness") return &e.mountCompliance.pushStiffness;
    if (key == "pullStiffness") return &e.mountCompliance.pullStiffness;
    if (key == "hardeningForce") return &e.mountCompliance.hardeningForce;
  } else if (effect == "piston_friction") {
    auto& f = e.pistonFriction;
    if (key == "stictionPush") return &f.stictionPush;
    if (key == "stictionPull") return &f.stictionPull;
    if (key == "kinetic") return &f.kinetic;
    if (key == "pressureExponent") return &f.pressureExponent;
    if (key == "stribeckVelocity") return &f.stribeckVelocity;
    if (key == "smoothingVelocity") return &f.smoothingVelocity;
  } else if (effect == "sensor_errors") {
    auto& s = e.sensorErrors;
    for (auto [name, values] :
         {std::pair<const char*, std::array<double, 2>*>{"lvdtOffset", &s.lvdtOffset},
          {"lvdtGain", &s.lvdtGain},
          {"forceOffset", &s.forceOffset},
          {"forceGain", &s.forceGain}}) {
      if (double* p = pair(name, *values)) return p;
    }
  } else if (effect == "transport_delay") {
    if (key == "delay") return &e.transportDelay.delay;
  } else if (effect == "resonance") {
    if (key == "frequencyHz") return &e.resonance.frequencyHz;
    if (key == "dampingRatio") return &e.resonance.dampingRatio;
    if (key == "hubInertia") return &e.resonance.hubInertia;
  } else if (effect == "lvdt_noise") {
    if (key == "noise") return &e.lvdtNoise.noise;
  }
  return nullptr;
}

bool* enabledSlot(const std::string& effect, sim::UnmodelledEffectsConfig& e) {
  if (effect == "backlash") return &e.backlash.enabled;
  if (effect == "supply_pressure_drop") return &e.supplyPressureDrop.enabled;
  if (effect == "mount_compliance") return &e.mountCompliance.enabled;
  if (effect == "piston_friction") return &e.pistonFriction.enabled;
  if (effect == "sensor_errors") return &e.sensorErrors.enabled;
  if (effect == "transport_delay") return &e.transportDelay.enabled;
  if (effect == "resonance") return &e.resonance.enabled;
  if (effect == "lvdt_noise") return &e.lvdtNoise.enabled;
  return nullptr;
}

[[noreturn]] void bad(const std::string& path, const std::string& key, const std::string& what) {
  throw std::invalid_argument(path + ": " + key + ": " + what);
}

double numberAt(const toml::node* node, const std::string& path, const std::string& key) {
  if (node == nullptr) bad(path, key, "is missing");
  if (const auto v = node->value<double>()) return *v;
  bad(path, key, "must be a number");
}

std::vector<FittedParameter> fittedOf(const toml::table* table, const std::string& path,
                                      const std::string& prefix) {
  std::vector<FittedParameter> out;
  if (table == nullptr) return out;
  for (const auto& [k, node] : *table) {
    const std::string key(k.str());
    std::string where = prefix;
    where.append(".").append(key);
    const toml::table* box = node.as_table();
    if (box == nullptr) bad(path, where, "must be a table { low, high, scale }");
    FittedParameter p;
    p.key = key;
    p.low = numberAt(box->get("low"), path, where + ".low");
    p.high = numberAt(box->get("high"), path, where + ".high");
    const std::string scale = box->get("scale") != nullptr
                                  ? box->get("scale")->value_or(std::string("?"))
                                  : std::string("linear");
    if (scale != "linear" && scale != "log") {
      bad(path, where + ".scale", "'" + scale + "' must be \"linear\" or \"log\"");
    }
    p.logScale = scale == "log";
    if (!(std::isfinite(p.low) && std::isfinite(p.high) && p.low < p.high)) {
      bad(path, where,
          "low " + std::to_string(p.low) + " must be finite and below high " +
              std::to_string(p.high));
    }
    if (p.logScale && !(p.low > 0.0)) bad(path, where, "a log scale needs low > 0");
    out.push_back(p);
  }
  return out;
}

}  // namespace

const CandidateSpec* EffectsCatalogue::find(const std::string& name) const {
  if (name == "nominal") return &nominal;
  for (const auto& e : effects) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

const std::vector<std::string>& simulatorEffectNames() {
  static const std::vector<std::string> names = {
      "backlash",      "supply_pressure_drop", "mount_compliance", "piston_friction",
      "sensor_errors", "transport_delay",      "resonance",        "lvdt_noise"};
  return names;
}

const std::vector<std::string>& nominalParameterNames() {
  static const std::vector<std::string> names = {"inertia", "dampingScale", "valveGain",
                                                 "forceLoopGain"};
  return names;
}

void setEffectParameter(const std::string& effect, const std::string& key, double value,
                        sim::JointSimulatorConfig* config) {
  double* slot = parameterSlot(effect, key, config->effects);
  if (slot == nullptr) {
    throw std::invalid_argument("effect '" + effect + "' has no parameter '" + key + "'");
  }
  *slot = value;
}

double effectParameter(const std::string& effect, const std::string& key,
                       const sim::JointSimulatorConfig& config) {
  sim::UnmodelledEffectsConfig copy = config.effects;
  const double* slot = parameterSlot(effect, key, copy);
  if (slot == nullptr) {
    throw std::invalid_argument("effect '" + effect + "' has no parameter '" + key + "'");
  }
  return *slot;
}

bool effectEnabled(const std::string& effect, const sim::JointSimulatorConfig& config) {
  sim::UnmodelledEffectsConfig copy = config.effects;
  const bool* slot = enabledSlot(effect, copy);
  return slot != nullptr && *slot;
}

void applyEffect(const CandidateSpec& spec, const std::vector<double>& values,
                 sim::JointSimulatorConfig* config) {
  bool* on = enabledSlot(spec.name, config->effects);
  if (on == nullptr) throw std::invalid_argument("unknown effect '" + spec.name + "'");
  *on = true;
  for (const auto& [key, value] : spec.held) setEffectParameter(spec.name, key, value, config);
  for (std::size_t i = 0; i < spec.fitted.size() && i < values.size(); ++i) {
    setEffectParameter(spec.name, spec.fitted[i].key, values[i], config);
  }
}

double nominalBaseValue(const std::string& key, const sim::JointSimulatorConfig& base) {
  if (key == "inertia") return base.inertia;
  if (key == "dampingScale") return 1.0;
  if (key == "valveGain") return base.actuator.valve.gain;
  if (key == "forceLoopGain") {
    return base.forceLoop == sim::ForceLoop::LeadLag ? base.actuator.controller.leadLagGain
                                                     : base.actuator.controller.kf;
  }
  throw std::invalid_argument("unknown nominal parameter '" + key + "'");
}

void applyNominal(const CandidateSpec& spec, const std::vector<double>& factors,
                  const sim::JointSimulatorConfig& base, sim::JointSimulatorConfig* config) {
  for (std::size_t i = 0; i < spec.fitted.size() && i < factors.size(); ++i) {
    const std::string& key = spec.fitted[i].key;
    const double f = factors[i];
    if (key == "inertia") {
      config->inertia = base.inertia * f;
    } else if (key == "dampingScale") {
      for (std::size_t k = 0; k < base.actuator.damping.knotCount; ++k) {
        config->actuator.damping.amplitudes[k] = base.actuator.damping.amplitudes[k] * f;
      }
    } else if (key == "valveGain") {
      config->actuator.valve.gain = base.actuator.valve.gain * f;
    } else if (key == "forceLoopGain") {
      if (base.forceLoop == sim::ForceLoop::LeadLag) {
        config->actuator.controller.leadLagGain = base.actuator.controller.leadLagGain * f;
      } else {
        config->actuator.controller.kf = base.actuator.controller.kf * f;
      }
    } else {
      throw std::invalid_argument("unknown nominal parameter '" + key + "'");
    }
  }
}

std::string defaultEffectsCataloguePath() {
  const char* dir = std::getenv("RIGBENCH_RESOURCE_DIR");
  const std::string base = dir != nullptr && *dir != '\0' ? dir : RIGBENCH_RESOURCE_DIR;
  return base + "/effects-catalogue.toml";
}

EffectsCatalogue loadEffectsCatalogue(const std::string& path,
                                      const sim::JointSimulatorConfig& nominal) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream where;
    where << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
          << e.description();
    throw std::invalid_argument(where.str());
  }
  EffectsCatalogue c;
  c.path = path;
  const std::string schema = root["schema"].value_or(std::string());
  if (schema != "rigbench-effects-catalogue/1") {
    bad(path, "schema", "'" + schema + "' must be \"rigbench-effects-catalogue/1\"");
  }
  // Nominal refit: factors 1 +- tolerance.
  c.nominal.name = "nominal";
  c.nominal.description = root["nominal"]["description"].value_or(std::string("nominal refit"));
  const toml::table* np = root["nominal"]["parameters"].as_table();
  if (np == nullptr || np->empty()) bad(path, "nominal.parameters", "must list at least one");
  for (const auto& [k, node] : *np) {
    const std::string key(k.str());
    const std::string where = "nominal.parameters." + key;
    bool known = false;
    for (const auto& n : nominalParameterNames()) known = known || n == key;
    if (!known) bad(path, where, "unknown (inertia, dampingScale, valveGain, forceLoopGain)");
    const toml::table* t = node.as_table();
    if (t == nullptr) bad(path, where, "must be a table with 'tolerance'");
    const double tol = numberAt(t->get("tolerance"), path, where + ".tolerance");
    if (!(tol > 0.0 && tol < 1.0)) bad(path, where + ".tolerance", "must be in (0, 1)");
    c.nominal.fitted.push_back({key, 1.0 - tol, 1.0 + tol, false});
  }
  const toml::table* effects = root["effects"].as_table();
  if (effects == nullptr) bad(path, "effects", "is missing");
  for (const auto& [k, node] : *effects) {
    CandidateSpec spec;
    spec.name = std::string(k.str());
    const std::string where = "effects." + spec.name;
    bool known = false;
    for (const auto& n : simulatorEffectNames()) known = known || n == spec.name;
    if (!known) bad(path, where, "is not an effect of the simulator");
    const toml::table* t = node.as_table();
    if (t == nullptr) bad(path, where, "must be a table");
    spec.description = (*t)["description"].value_or(std::string());
    const std::string fit = (*t)["fit"].value_or(std::string("output_error"));
    if (fit == "output_error") {
      spec.method = FitMethod::OutputError;
    } else if (fit == "noise_level") {
      spec.method = FitMethod::NoiseLevel;
    } else {
      bad(path, where + ".fit", "'" + fit + "' must be output_error or noise_level");
    }
    spec.fitted = fittedOf((*t)["fitted"].as_table(), path, where + ".fitted");
    if (spec.fitted.empty()) bad(path, where + ".fitted", "must name at least one parameter");
    if (spec.method == FitMethod::NoiseLevel &&
        (spec.name != "lvdt_noise" || spec.fitted.size() != 1)) {
      bad(path, where + ".fit", "noise_level applies to lvdt_noise with one fitted 'noise'");
    }
    if (const toml::table* held = (*t)["held"].as_table()) {
      for (const auto& [hk, hv] : *held) {
        spec.held[std::string(hk.str())] =
            numberAt(&hv, path, where + ".held." + std::string(hk.str()));
      }
    }
    sim::JointSimulatorConfig probe = nominal;
    for (const auto& p : spec.fitted) {
      try {
        (void)effectParameter(spec.name, p.key, probe);
      } catch (const std::exception&) {
        bad(path, std::string(where).append(".fitted.").append(p.key),
            "is not a parameter of " + spec.name);
      }
    }
    for (const auto& [hk, hv] : spec.held) {
      try {
        (void)effectParameter(spec.name, hk, probe);
      } catch (const std::exception&) {
        bad(path, std::string(where).append(".held.").append(hk),
            "is not a parameter of " + spec.name);
      }
    }
    for (int corner = 0; corner < 2; ++corner) {
      std::vector<double> values;
      for (const auto& p : spec.fitted) values.push_back(corner == 0 ? p.low : p.high);
      sim::JointSimulatorConfig cfg = nominal;
      applyEffect(spec, values, &cfg);
      std::string error;
      if (!cfg.isValid(&error)) {
        bad(path, where,
            std::string("the simulator refuses the ") + (corner == 0 ? "lower" : "upper") +
                " corner of the bounds: " + error);
      }
    }
    c.effects.push_back(spec);
  }
  return c;
}

}  // namespace rigbench::diagnosis

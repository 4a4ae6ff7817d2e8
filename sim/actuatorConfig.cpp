#include "sim/actuatorConfig.h"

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

namespace {

void checkHysteresis(Validator& v, const HysteresisConfig& h) {
  const std::size_t n = h.pointCount;
  v.require(n >= 2 && n <= kMaxHysteresisPoints, "hysteresis.pointCount", static_cast<double>(n),
            "must lie in [2, 16]");
  if (n >= 2 && n <= kMaxHysteresisPoints) {
    v.require(std::abs(h.currents[0] + h.currents[n - 1]) < 1e-12, "hysteresis.currents[0]",
              h.currents[0],
              "the loop must be symmetric in current: currents[0] = -currents[last]");
    v.require(h.currents[n - 1] > 0.0, "hysteresis.currents[last]", h.currents[n - 1],
              "must be > 0");
    double previousSlope = 0.0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double di = h.currents[i + 1] - h.currents[i];
      v.require(di > 0.0 && std::isfinite(di), "hysteresis.currents", h.currents[i + 1],
                "must be finite and strictly increasing");
      if (!(di > 0.0)) break;
      const double slope = (h.positions[i + 1] - h.positions[i]) / di;
      v.require(std::isfinite(slope) && slope >= previousSlope && slope > 0.0,
                "hysteresis.positions", h.positions[i + 1],
                "ascending-branch slopes must be positive and non-decreasing");
      previousSlope = slope;
    }
  }
}

void checkDamping(Validator& v, const DampingConfig& d) {
  v.require(d.knotCount >= 2 && d.knotCount <= kMaxDampingKnots, "damping.knotCount",
            static_cast<double>(d.knotCount), "must lie in [2, 16]");
  if (d.knotCount >= 2 && d.knotCount <= kMaxDampingKnots) {
    v.require(d.openings[0] == 0.0, "damping.openings[0]", d.openings[0], "must be 0");
    for (std::size_t i = 0; i < d.knotCount; ++i) {
      if (i > 0) {
        v.require(d.openings[i] > d.openings[i - 1], "damping.openings", d.openings[i],
                  "must be strictly increasing");
      }
      v.nonNegative("damping.amplitudes", d.amplitudes[i])
          .positive("damping.sharpness", d.sharpness[i])
          .finite("damping.offsets", d.offsets[i]);
    }
  }
  v.nonNegative("damping.linear", d.linear)
      .positive("damping.velocityFilterHz", d.velocityFilterHz)
      .positive("damping.referencePressure", d.referencePressure);
}

}  // namespace

bool HysteresisConfig::isValid(std::string* error) const {
  Validator v("HysteresisConfig");
  checkHysteresis(v, *this);
  return v.report(error);
}

bool DampingConfig::isValid(std::string* error) const {
  Validator v("DampingConfig");
  checkDamping(v, *this);
  return v.report(error);
}

bool ActuatorConfig::isValid(std::string* error) const {
  Validator v("ActuatorConfig");
  v.positive("samplePeriod", samplePeriod)
      .require(substeps >= 1 && substeps <= 64, "substeps", substeps, "must lie in [1, 64]")
      .positive("supplyPressure", supplyPressure);

  const ControllerConfig& c = controller;
  v.positive("controller.ka", c.ka)
      .positive("controller.kf", c.kf)
      .positive("controller.leadLagGain", c.leadLagGain)
      .positive("controller.leadLagZeroTimeConstants[0]", c.leadLagZeroTimeConstants[0])
      .positive("controller.leadLagZeroTimeConstants[1]", c.leadLagZeroTimeConstants[1])
      .positive("controller.leadLagPoleTimeConstants[0]", c.leadLagPoleTimeConstants[0])
      .positive("controller.leadLagPoleTimeConstants[1]", c.leadLagPoleTimeConstants[1])
      .positive("controller.currentLimit", c.currentLimit)
      .nonNegative("controller.currentResolution", c.currentResolution)
      .finite("controller.currentOffset", c.currentOffset)
      .require(std::abs(c.currentOffset) < c.currentLimit, "controller.currentOffset",
               c.currentOffset, "must satisfy |currentOffset| < currentLimit");

  checkHysteresis(v, hysteresis);

  v.require(std::abs(valve.poles[0]) < 1.0, "valve.poles[0]", valve.poles[0], "must lie in (-1, 1)")
      .require(std::abs(valve.poles[1]) < 1.0, "valve.poles[1]", valve.poles[1],
               "must lie in (-1, 1)")
      .positive("valve.gain", valve.gain);

  v.positive("force.pushArea", force.pushArea)
      .positive("force.pullArea", force.pullArea)
      .require(force.stallPressureRatio > 0.0 && force.stallPressureRatio <= 1.0,
               "force.stallPressureRatio", force.stallPressureRatio, "must lie in (0, 1]")
      .positive("force.underlap", force.underlap)
      .finite("force.centre", force.centre);

  v.require(asBuilt.driverBandwidthHz == 0.0 ||
                (asBuilt.driverBandwidthHz >= 20.0 && asBuilt.driverBandwidthHz <= 5000.0),
            "asBuilt.driverBandwidthHz", asBuilt.driverBandwidthHz,
            "must be 0 (off) or lie in [20, 5000] Hz")
      .require(asBuilt.driverSlewRate == 0.0 ||
                   (asBuilt.driverSlewRate >= 1.0 && asBuilt.driverSlewRate <= 1e6),
               "asBuilt.driverSlewRate", asBuilt.driverSlewRate,
               "must be 0 (off) or lie in [1, 1e6] A/s")
      .require(asBuilt.loopDelay >= 0.0 &&
                   asBuilt.loopDelay <= kMaxLoopDelaySteps * samplePeriod + 1e-12,
               "asBuilt.loopDelay", asBuilt.loopDelay, "must lie in [0, 32 plant periods] s")
      .require(asBuilt.forceRateLimit == 0.0 || asBuilt.forceRateLimit >= 1e3,
               "asBuilt.forceRateLimit", asBuilt.forceRateLimit,
               "must be 0 (off) or at least 1e3 N/s");
  const bool fixtureOff =
      asBuilt.fixtureStiffnessPush == 0.0 && asBuilt.fixtureStiffnessPull == 0.0;
  const auto stiffnessOk = [fixtureOff](double k) { return fixtureOff || (k >= 1e4 && k <= 1e9); };
  v.require(stiffnessOk(asBuilt.fixtureStiffnessPush), "asBuilt.fixtureStiffnessPush",
            asBuilt.fixtureStiffnessPush,
            "must be 0 (rigid, together with fixtureStiffnessPull) or lie in [1e4, 1e9] N/m")
      .require(stiffnessOk(asBuilt.fixtureStiffnessPull), "asBuilt.fixtureStiffnessPull",
               asBuilt.fixtureStiffnessPull,
               "must be 0 (rigid, together with fixtureStiffnessPush) or lie in [1e4, 1e9] N/m")
      .require(asBuilt.fixtureNonlinearity >= -0.45 && asBuilt.fixtureNonlinearity <= 10.0,
               "asBuilt.fixtureNonlinearity", asBuilt.fixtureNonlinearity,
               "must lie in [-0.45, 10]");
  const bool lowFrequencyGainOff = asBuilt.lowFrequencyGainRatio == 1.0;
  v.require(lowFrequencyGainOff ||
                (asBuilt.lowFrequencyGainRatio > 1.0 && asBuilt.lowFrequencyGainRatio <= 10.0),
            "asBuilt.lowFrequencyGainRatio", asBuilt.lowFrequencyGainRatio,
            "must be 1 (off) or lie in (1, 10]")
      .require(lowFrequencyGainOff || (asBuilt.lowFrequencyGainCornerHz >= 0.01 &&
                                       asBuilt.lowFrequencyGainCornerHz <= 100.0),
               "asBuilt.lowFrequencyGainCornerHz", asBuilt.lowFrequencyGainCornerHz,
               "must lie in [0.01, 100] Hz when lowFrequencyGainRatio is not 1")
      .require(asBuilt.lowFrequencyGainSpan == 0.0 ||
                   (asBuilt.lowFrequencyGainSpan >= 1e-8 && asBuilt.lowFrequencyGainSpan <= 1e-3),
               "asBuilt.lowFrequencyGainSpan", asBuilt.lowFrequencyGainSpan,
               "must be 0 (unlimited) or lie in [1e-8, 1e-3] m");

  v.finite("fluid.gain", fluid.gain)
      .finite("fluid.realZero", fluid.realZero)
      .require(fluid.delayPoles >= 0 && fluid.delayPoles <= 4, "fluid.delayPoles", fluid.delayPoles,
               "must lie in [0, 4]");
  for (const auto& q : fluid.denominatorQuadratics) {
    // z^2 + a1 z + a0 has both roots inside the unit circle iff |a0| < 1 and |a1| < 1 + a0.
    v.require(std::abs(q[1]) < 1.0 && std::abs(q[0]) < 1.0 + q[1], "fluid.denominatorQuadratics",
              q[0], "every pole pair must lie inside the unit circle");
  }
  for (const auto& q : fluid.numeratorQuadratics) {
    v.finite("fluid.numeratorQuadratics", q[0]).finite("fluid.numeratorQuadratics", q[1]);
  }

  checkDamping(v, damping);

  v.nonNegative("friction.sigma", friction.sigma).nonNegative("friction.coulomb", friction.coulomb);
  v.positive("mechanics.mass", mechanics.mass)
      .positive("mechanics.sensorStiffness", mechanics.sensorStiffness)
      .nonNegative("mechanics.sensorDamping", mechanics.sensorDamping);
  v.nonNegative("sensors.lvdtResolution", sensors.lvdtResolution)
      .nonNegative("sensors.forceResolution", sensors.forceResolution)
      .nonNegative("sensors.lvdtNoise", sensors.lvdtNoise)
      .nonNegative("sensors.forceNoise", sensors.forceNoise);
  return v.report(error);
}

namespace {

/// Reads required values from one table, naming the file and the full key in every error.
class TableReader {
 public:
  TableReader(const toml::table& root, std::string path, std::string file)
      : path_(std::move(path)), file_(std::move(file)) {
    const toml::node* node = root.at_path(path_).node();
    if (node == nullptr || !node->is_table()) {
      throw std::invalid_argument("rig file " + file_ + ": missing table [" + path_ + "]");
    }
    table_ = node->as_table();
  }

  double number(const char* key) const {
    const toml::node& node = require(key);
    if (node.is_number()) return *node.value<double>();
    fail(key, node, "must be a number");
  }

  double number(const char* key, double fallback) const {
    return table_->get(key) == nullptr ? fallback : number(key);
  }

  /// A TOML integer within [low, high] (a float such as 2.5 or 2.0 is refused, not truncated).
  std::int64_t integer(const char* key, std::int64_t low, std::int64_t high) const {
    const toml::node& node = require(key);
    if (!node.is_integer()) fail(key, node, "must be an integer");
    const std::int64_t value = *node.value_exact<std::int64_t>();
    if (value < low || value > high) {
      fail(key, node, "must lie in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
    }
    return value;
  }

  template <std::size_t N>
  std::size_t numbers(const char* key, std::array<double, N>* out) const {
    const toml::node& node = require(key);
    const toml::array* array = node.as_array();
    if (array == nullptr) fail(key, node, "must be an array of numbers");
    if (array->size() > N) {
      std::ostringstream message;
      message << "rig file " << file_ << ": " << name(key) << " has " << array->size()
              << " entries, at most " << N;
      throw std::invalid_argument(message.str());
    }
    out->fill(0.0);
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::node& element = (*array)[i];
      if (!element.is_number()) {
        fail((std::string(key) + "[" + std::to_string(i) + "]").c_str(), element,
             "must be a number");
      }
      (*out)[i] = *element.value<double>();
    }
    return array->size();
  }

  template <std::size_t N>
  void exactly(const char* key, std::array<double, N>* out) const {
    if (numbers(key, out) != N) {
      throw std::invalid_argument("rig file " + file_ + ": " + name(key) + " must have exactly " +
                                  std::to_string(N) + " entries");
    }
  }

  bool has(const char* key) const { return table_->get(key) != nullptr; }

 private:
  std::string name(const char* key) const { return "key '" + path_ + "." + key + "'"; }
  const toml::node& require(const char* key) const {
    const toml::node* node = table_->get(key);
    if (node == nullptr)
      throw std::invalid_argument("rig file " + file_ + ": missing " + name(key));
    return *node;
  }
  [[noreturn]] void fail(const char* key, const toml::node& node, const std::string& rule) const {
    throw std::invalid_argument("rig file " + file_ + ": " + name(key) + " = " +
                                describeTomlValue(node) + ": " + rule);
  }

  std::string path_;
  std::string file_;
  const toml::table* table_ = nullptr;
};

}  // namespace

std::string describeTomlValue(const toml::node& node) {
  std::ostringstream out;
  node.visit([&out](const auto& v) { out << v; });
  std::string text = out.str();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text + " (" + [&] {
    std::ostringstream type;
    type << node.type();
    return type.str();
  }() + ")";
}

toml::table parseRigToml(const std::string& text, const std::string& sourceName) {
  toml::table root;
  try {
    root = toml::parse(text, sourceName);
  } catch (const toml::parse_error& e) {
    std::ostringstream message;
    message << "rig file " << sourceName << ": " << e.description() << " at line "
            << e.source().begin.line;
    throw std::invalid_argument(message.str());
  }
  const toml::node* schema = root.get("schema");
  if (schema == nullptr) {
    throw std::invalid_argument("rig file " + sourceName +
                                ": key 'schema' is missing (a rig parameter file declares "
                                "schema = \"" +
                                std::string(kRigFileSchema) + "\")");
  }
  if (schema->value_exact<std::string>() != std::string(kRigFileSchema)) {
    throw std::invalid_argument("rig file " + sourceName + ": key 'schema' = " +
                                describeTomlValue(*schema) + ": must be \"" + kRigFileSchema +
                                "\" (the version of the rig parameter file this program reads)");
  }
  return root;
}

ActuatorConfig loadActuatorConfig(const std::string& path) {
  return parseActuatorConfig(parseRigToml(readParameterFileText(path), path), path);
}

ActuatorConfig parseActuatorConfig(const toml::table& root, const std::string& path) {
  ActuatorConfig c;
  const TableReader top(root, "actuator", path);
  c.samplePeriod = top.number("samplePeriod");
  c.substeps = static_cast<int>(top.integer("substeps", 1, 64));
  if (top.has("integrator")) {
    const toml::node& node = *root.at_path("actuator.integrator").node();
    const auto name = node.value_exact<std::string>();
    if (!name || (*name != "rk4" && *name != "exponential")) {
      throw std::invalid_argument("rig file " + path + ": key 'actuator.integrator' = " +
                                  describeTomlValue(node) + ": must be \"rk4\" or \"exponential\"");
    }
    c.integrator =
        *name == "rk4" ? ActuatorIntegrator::RungeKutta4 : ActuatorIntegrator::Exponential;
  }
  c.supplyPressure = top.number("supplyPressure");

  const TableReader ctl(root, "actuator.controller", path);
  c.controller.ka = ctl.number("ka");
  c.controller.kf = ctl.number("kf");
  c.controller.leadLagGain = ctl.number("leadLagGain");
  ctl.exactly("leadLagZeroTimeConstants", &c.controller.leadLagZeroTimeConstants);
  ctl.exactly("leadLagPoleTimeConstants", &c.controller.leadLagPoleTimeConstants);
  c.controller.currentOffset = ctl.number("currentOffset");
  c.controller.currentLimit = ctl.number("currentLimit");
  c.controller.currentResolution = ctl.number("currentResolution");

  const TableReader hys(root, "actuator.hysteresis", path);
  c.hysteresis.pointCount = hys.numbers("currents", &c.hysteresis.currents);
  if (hys.numbers("positions", &c.hysteresis.positions) != c.hysteresis.pointCount) {
    throw std::invalid_argument(
        "rig file " + path +
        ": actuator.hysteresis.positions must have as many entries as currents");
  }

  const TableReader valve(root, "actuator.valve", path);
  c.valve.gain = valve.number("gain");
  valve.exactly("poles", &c.valve.poles);

  const TableReader force(root, "actuator.force", path);
  c.force.pushArea = force.number("pushArea");
  c.force.pullArea = force.number("pullArea");
  c.force.stallPressureRatio = force.number("stallPressureRatio");
  c.force.underlap = force.number("underlap");
  c.force.centre = force.number("centre");

  const TableReader fluid(root, "actuator.fluid", path);
  c.fluid.gain = fluid.number("gain");
  c.fluid.realZero = fluid.number("realZero");
  std::array<double, 6> coefficients{};
  fluid.exactly("numeratorQuadratics", &coefficients);
  for (std::size_t i = 0; i < 3; ++i) {
    c.fluid.numeratorQuadratics[i] = {coefficients[2 * i], coefficients[2 * i + 1]};
  }
  fluid.exactly("denominatorQuadratics", &coefficients);
  for (std::size_t i = 0; i < 3; ++i) {
    c.fluid.denominatorQuadratics[i] = {coefficients[2 * i], coefficients[2 * i + 1]};
  }
  c.fluid.delayPoles = static_cast<int>(fluid.integer("delayPoles", 0, 4));

  const TableReader damp(root, "actuator.damping", path);
  c.damping.knotCount = damp.numbers("openings", &c.damping.openings);
  if (damp.numbers("amplitudes", &c.damping.amplitudes) != c.damping.knotCount ||
      damp.numbers("sharpness", &c.damping.sharpness) != c.damping.knotCount ||
      damp.numbers("offsets", &c.damping.offsets) != c.damping.knotCount) {
    throw std::invalid_argument(
        "rig file " + path +
        ": actuator.damping amplitudes, sharpness and offsets must have as many entries "
        "as openings");
  }
  c.damping.linear = damp.number("linear");
  c.damping.velocityFilterHz = damp.number("velocityFilterHz");
  c.damping.referencePressure = damp.number("referencePressure");

  const TableReader fr(root, "actuator.friction", path);
  c.friction.sigma = fr.number("sigma");
  c.friction.coulomb = fr.number("coulomb");

  const TableReader mech(root, "actuator.mechanics", path);
  c.mechanics.mass = mech.number("mass");
  c.mechanics.sensorStiffness = mech.number("sensorStiffness");
  c.mechanics.sensorDamping = mech.number("sensorDamping");

  const TableReader sens(root, "actuator.sensors", path);
  c.sensors.lvdtResolution = sens.number("lvdtResolution");
  c.sensors.forceResolution = sens.number("forceResolution");
  c.sensors.lvdtNoise = sens.number("lvdtNoise");
  c.sensors.forceNoise = sens.number("forceNoise");
  c.sensors.seed =
      static_cast<std::uint64_t>(sens.integer("seed", 0, std::numeric_limits<std::int64_t>::max()));

  if (root.at_path("actuator.asBuilt").node() != nullptr) {
    const TableReader as(root, "actuator.asBuilt", path);
    if (as.has("linearPart")) {
      const auto part = root.at_path("actuator.asBuilt.linearPart").value<std::string>();
      if (!part || (*part != "published" && *part != "arx")) {
        throw std::invalid_argument("rig file " + path +
                                    ": key 'actuator.asBuilt.linearPart' must be \"published\" or "
                                    "\"arx\"");
      }
      c.asBuilt.arxLinearPart = *part == "arx";
    }
    c.asBuilt.driverBandwidthHz = as.number("driverBandwidthHz", 0.0);
    c.asBuilt.driverSlewRate = as.number("driverSlewRate", 0.0);
    c.asBuilt.loopDelay = as.number("loopDelay", 0.0);
    c.asBuilt.forceRateLimit = as.number("forceRateLimit", 0.0);
    c.asBuilt.fixtureStiffnessPush = as.number("fixtureStiffnessPush", 0.0);
    c.asBuilt.fixtureStiffnessPull = as.number("fixtureStiffnessPull", 0.0);
    c.asBuilt.fixtureNonlinearity = as.number("fixtureNonlinearity", 0.0);
    c.asBuilt.lowFrequencyGainRatio = as.number("lowFrequencyGainRatio", 1.0);
    c.asBuilt.lowFrequencyGainCornerHz = as.number("lowFrequencyGainCornerHz", 0.0);
    c.asBuilt.lowFrequencyGainSpan = as.number("lowFrequencyGainSpan", 0.0);
  }

  std::string error;
  if (!c.isValid(&error)) throw std::invalid_argument("rig file " + path + ": " + error);
  return c;
}

double fixtureDeflection(const AsBuiltEffectsConfig& effects, double force) {
  const double k = force >= 0.0 ? effects.fixtureStiffnessPush : effects.fixtureStiffnessPull;
  if (k <= 0.0) return 0.0;
  return force / k * (1.0 + effects.fixtureNonlinearity * std::abs(force) / kFixtureReferenceForce);
}

double fixtureCompliance(const AsBuiltEffectsConfig& effects, double force) {
  const double k = force >= 0.0 ? effects.fixtureStiffnessPush : effects.fixtureStiffnessPull;
  if (k <= 0.0) return 0.0;
  return (1.0 + 2.0 * effects.fixtureNonlinearity * std::abs(force) / kFixtureReferenceForce) / k;
}

// One default-path rule for everyone (core's): RIGBENCH_PARAMETERS, then RIGBENCH_RESOURCE_DIR,
// then the build's resources/rig.toml.
std::string defaultRigFile() { return defaultParameterFilePath(); }

}  // namespace rigbench::sim

#include "sim/blindSuite/blindScenario.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/trajectory/linearParabolicBlend.h"
#include "sim/blindSuite/blindRandom.h"
#include "sim/jointExperiments.h"

namespace rigbench::diagnosis {

namespace {
using nlohmann::json;
constexpr double kPi = 3.141592653589793;

bool isCatalogue(const std::string& name) {
  const auto& c = catalogueEffectNames();
  return std::find(c.begin(), c.end(), name) != c.end();
}
bool isOutOfCatalogue(const std::string& name) {
  const auto& c = outOfCatalogueEffectNames();
  return std::find(c.begin(), c.end(), name) != c.end();
}

/// Draws a parameter's value for one magnitude class: the class is a third of the range (of its
/// logarithm when `logScale`), counted from the end where the effect is weakest.
class Drawer {
 public:
  Drawer(BlindRandom& random, const BlindBounds& bounds, BlindScenario& scenario)
      : random_(random), bounds_(bounds), s_(scenario) {}

  /// Value of a magnitude parameter; `stronger` true when a larger value is a larger effect.
  double magnitude(const std::string& key, bool logScale, bool stronger, double floor = 0.0) {
    const BlindParameterBounds& b = bounds_.at(s_.effect, key);
    const double lo = std::max(b.lower, floor);
    const double hi = b.upper;
    const int c = static_cast<int>(s_.magnitude);
    double u = random_.uniform(c / 3.0, (c + 1) / 3.0);
    if (!stronger) u = 1.0 - u;
    const double v =
        logScale ? std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo))) : lo + u * (hi - lo);
    return std::clamp(v, b.lower, b.upper);
  }
  /// A free parameter: uniform (log-uniform when `logScale`) in [lo, hi] intersected with the
  /// bounds; `fallback` (rig.toml's value) when the parameter has no bounds.
  double free(const std::string& key, double lo, double hi, bool logScale, double fallback) {
    const BlindParameterBounds* b = bounds_.find(s_.effect, key);
    if (b == nullptr) return heldOr(key, fallback);
    const double l = std::max(lo, b->lower);
    const double h = std::max(l, std::min(hi, b->upper));
    return logScale ? random_.logUniform(l, h) : random_.uniform(l, h);
  }
  /// Clamped into the bounds (rig.toml's value `fallback` when there are none).
  double clamp(const std::string& key, double value, double fallback) {
    const BlindParameterBounds* b = bounds_.find(s_.effect, key);
    if (b == nullptr) return heldOr(key, fallback);
    return std::clamp(value, b->lower, b->upper);
  }
  /// The catalogue's held value of a parameter it does not fit, else `fallback`.
  double heldOr(const std::string& key, double fallback) const {
    const double* h = bounds_.held(s_.effect, key);
    return h != nullptr ? *h : fallback;
  }
  const BlindParameterBounds* bounds(const std::string& key) const {
    return bounds_.find(s_.effect, key);
  }
  void record(const std::string& key, double value, bool scored) {
    s_.parameters[s_.effect + "." + key] = value;
    if (scored) s_.scoredParameters.push_back(s_.effect + "." + key);
  }
  void record(const std::string& key, const std::array<double, 2>& value, bool scored) {
    s_.parameters[s_.effect + "." + key] = json::array({value[0], value[1]});
    if (scored) s_.scoredParameters.push_back(s_.effect + "." + key);
  }

 private:
  BlindRandom& random_;
  const BlindBounds& bounds_;
  BlindScenario& s_;
};

void drawCatalogueEffect(BlindScenario& s, BlindRandom& r, Drawer& d, bool alternative) {
  sim::UnmodelledEffectsConfig& e = s.plant.effects;
  const double inertia = s.plant.inertia;
  if (s.effect == "backlash") {
    auto& c = e.backlash;
    c.enabled = true;
    c.width = d.magnitude("width", true, true);
    c.hubInertia = d.free("hubInertia", 0.005, 0.25 * inertia, true, c.hubInertia);
    c.stiffness = d.free("stiffness", 5e3, 1e5, true, c.stiffness);
    c.damping = d.free("damping", 2.0, 100.0, true, c.damping);
    d.record("width", c.width, true);
    d.record("hubInertia", c.hubInertia, false);
    d.record("stiffness", c.stiffness, false);
    d.record("damping", c.damping, false);
  } else if (s.effect == "supply_pressure_drop") {
    auto& c = e.supplyPressureDrop;
    c.enabled = true;
    c.resistance = d.magnitude("resistance", true, true);
    c.minimumRatio = d.free("minimumRatio", 0.7, 0.9, false, c.minimumRatio);
    d.record("resistance", c.resistance, true);
    d.record("minimumRatio", c.minimumRatio, false);
  } else if (s.effect == "mount_compliance") {
    auto& c = e.mountCompliance;
    c.enabled = true;
    c.pushStiffness = d.magnitude("pushStiffness", true, false);
    c.pullStiffness =
        d.clamp("pullStiffness", c.pushStiffness * r.logUniform(1.0, 3.0), c.pullStiffness);
    c.hardeningForce = d.free("hardeningForce", 50.0, 1000.0, true, c.hardeningForce);
    d.record("pushStiffness", c.pushStiffness, true);
    d.record("pullStiffness", c.pullStiffness, true);
    d.record("hardeningForce", c.hardeningForce, false);
  } else if (s.effect == "piston_friction") {
    auto& c = e.pistonFriction;
    c.enabled = true;
    c.stictionPush = d.magnitude("stictionPush", false, true, 2.0);
    c.stictionPull = d.clamp("stictionPull", -c.stictionPush * r.uniform(0.4, 0.8), c.stictionPull);
    c.kinetic = d.clamp("kinetic", c.stictionPush * r.uniform(0.2, 0.4), c.kinetic);
    c.pressureExponent = d.free("pressureExponent", 0.0, 2.0, false, c.pressureExponent);
    c.stribeckVelocity = d.free("stribeckVelocity", 5e-4, 5e-3, true, c.stribeckVelocity);
    c.smoothingVelocity =
        d.free("smoothingVelocity", 5e-5, 0.5 * c.stribeckVelocity, true, c.smoothingVelocity);
    d.record("stictionPush", c.stictionPush, true);
    d.record("stictionPull", c.stictionPull, true);
    d.record("kinetic", c.kinetic, true);
    d.record("pressureExponent", c.pressureExponent, false);
    d.record("stribeckVelocity", c.stribeckVelocity, false);
    d.record("smoothingVelocity", c.smoothingVelocity, false);
  } else if (s.effect == "sensor_errors") {
    // Each group on with probability 1/2 (at least one); each element a fraction of the half
    // range by class, of random sign, about the ideal value (offset 0, gain 1).
    const char* keys[] = {"lvdtOffset", "lvdtGain", "forceOffset", "forceGain"};
    const double ideal[] = {0.0, 1.0, 0.0, 1.0};
    // Only the groups the bounds let a diagnosis fit (the catalogue may hold the gains at 1).
    bool on[4];
    std::vector<int> fittable;
    int count = 0;
    for (int g = 0; g < 4; ++g) {
      on[g] = d.bounds(keys[g]) != nullptr && r.uniform() < 0.5;
      count += on[g] ? 1 : 0;
      if (d.bounds(keys[g]) != nullptr) fittable.push_back(g);
    }
    if (fittable.empty()) {
      throw std::invalid_argument("blind scenario: sensor_errors has no parameter with bounds");
    }
    if (count == 0) on[fittable[r.below(fittable.size())]] = true;
    const int cls = static_cast<int>(s.magnitude);
    const double lo[] = {0.1, 0.3, 0.6};
    const double hi[] = {0.3, 0.6, 1.0};
    std::array<std::array<double, 2>, 4> value{};
    for (int g = 0; g < 4; ++g) {
      value[g] = {ideal[g], ideal[g]};
      const BlindParameterBounds* b = d.bounds(keys[g]);
      if (!on[g] || b == nullptr) continue;
      const double half = std::min(b->upper - ideal[g], ideal[g] - b->lower);
      for (double& v : value[g]) {
        v = std::clamp(ideal[g] + r.sign() * half * r.uniform(lo[cls], hi[cls]), b->lower,
                       b->upper);
      }
    }
    for (int g = 0; g < 4; ++g) d.record(keys[g], value[g], on[g]);
    if (alternative) {
      s.chain.lvdtOffset = value[0];
      s.chain.lvdtGain = value[1];
      s.chain.forceOffset = value[2];
      s.chain.forceGain = value[3];
    } else {
      auto& c = e.sensorErrors;
      c.enabled = true;
      c.lvdtOffset = value[0];
      c.lvdtGain = value[1];
      c.forceOffset = value[2];
      c.forceGain = value[3];
    }
  } else if (s.effect == "transport_delay") {
    const double delay = d.magnitude("delay", true, true);
    d.record("delay", delay, true);
    if (alternative) {
      s.chain.commandDelay = delay;
    } else {
      e.transportDelay.enabled = true;
      e.transportDelay.delay = delay;
    }
  } else if (s.effect == "resonance") {
    auto& c = e.resonance;
    c.enabled = true;
    c.frequencyHz = d.magnitude("frequencyHz", true, false);
    c.dampingRatio = d.free("dampingRatio", 0.01, 0.2, true, c.dampingRatio);
    c.hubInertia = d.free("hubInertia", 0.01, 0.25 * inertia, true, c.hubInertia);
    d.record("frequencyHz", c.frequencyHz, true);
    d.record("dampingRatio", c.dampingRatio, false);
    d.record("hubInertia", c.hubInertia, false);
  } else if (s.effect == "lvdt_noise") {
    const double noise = d.magnitude("noise", true, true);
    d.record("noise", noise, true);
    if (alternative) {
      // Coloured: an AR(1) sequence of this marginal standard deviation.
      s.chain.lvdtNoise = noise;
      s.chain.lvdtNoisePole = r.uniform(0.3, 0.6);
    } else {
      e.lvdtNoise.enabled = true;
      e.lvdtNoise.noise = noise;
      s.chain.lvdtNoise = 0.0;  // the simulator's noise replaces the rig's
      s.chain.lvdtNoisePole = 0.0;
    }
  } else {
    throw std::invalid_argument("blind scenario: '" + s.effect + "' is not a catalogue effect");
  }
}

void drawOutOfCatalogueEffect(BlindScenario& s, BlindRandom& r, Drawer& d) {
  BlindRigChain& c = s.chain;
  if (s.effect == "valve_dead_band") {
    c.deadBand = d.magnitude("width", true, true);
    d.record("width", c.deadBand, true);
  } else if (s.effect == "force_sensor_drift") {
    // |rate| by class from 2 N/s up, of random sign.
    c.forceDriftRate = {r.sign() * d.magnitude("rate", true, true, 2.0),
                        r.sign() * d.magnitude("rate", true, true, 2.0)};
    c.forceDriftWalk = d.free("walk", 0.0, 3.0, false, 0.0);
    d.record("rate", c.forceDriftRate, true);
    d.record("walk", c.forceDriftWalk, false);
  } else if (s.effect == "force_gain_ripple") {
    c.gainRippleAmplitude = d.magnitude("amplitude", false, true);
    c.gainRippleHz = d.free("frequencyHz", 0.3, 2.0, true, 1.0);
    c.gainRipplePhase = r.uniform(-kPi, kPi);
    d.record("amplitude", c.gainRippleAmplitude, true);
    d.record("frequencyHz", c.gainRippleHz, false);
    d.record("phase", c.gainRipplePhase, false);
  } else if (s.effect == "gravity_torque") {
    c.gravityTorque = d.magnitude("amplitude", false, true);
    c.gravityPhase = d.free("phase", -kPi, kPi, false, 0.0);
    d.record("amplitude", c.gravityTorque, true);
    d.record("phase", c.gravityPhase, false);
  } else {
    throw std::invalid_argument("blind scenario: '" + s.effect +
                                "' is not an out-of-catalogue effect of the blind suite");
  }
}

/// Slightly-off nominal parameters: one or two of inertia, damping amplitude, valve gain and
/// force-loop gain, each by a factor in [0.95, 0.98] or [1.02, 1.05].
void drawNominalOffsets(BlindScenario& s, BlindRandom& r) {
  const char* names[] = {"inertia", "dampingAmplitude", "valveGain", "forceLoopGain"};
  const int count = 1 + static_cast<int>(r.below(2));
  bool chosen[4] = {false, false, false, false};
  for (int n = 0; n < count; ++n) chosen[r.below(4)] = true;
  for (int i = 0; i < 4; ++i) {
    if (!chosen[i]) continue;
    const double factor = 1.0 + r.sign() * r.uniform(0.02, 0.05);
    double nominal = 0.0;
    double actual = 0.0;
    sim::ActuatorConfig& a = s.plant.actuator;
    switch (i) {
      case 0:
        nominal = s.plant.inertia;
        s.plant.inertia *= factor;
        actual = s.plant.inertia;
        break;
      case 1:
        nominal = a.damping.amplitudes[0];
        for (std::size_t k = 0; k < a.damping.knotCount; ++k) a.damping.amplitudes[k] *= factor;
        actual = a.damping.amplitudes[0];
        break;
      case 2:
        nominal = a.valve.gain;
        a.valve.gain *= factor;
        actual = a.valve.gain;
        break;
      default:
        nominal = s.plant.forceLoop == sim::ForceLoop::Proportional ? a.controller.kf
                                                                    : a.controller.leadLagGain;
        a.controller.kf *= factor;
        a.controller.leadLagGain *= factor;
        actual = nominal * factor;
        break;
    }
    s.nominalOffsets[names[i]] = {{"nominal", nominal}, {"actual", actual}, {"factor", factor}};
  }
}

/// One excitation of the given type, 3-5 s, inside the actuators' limits.
BlindRun drawExcitation(const std::string& type, BlindRandom& r) {
  BlindRun run;
  run.excitation = type;
  hw::TrajectorySpec& t = run.trajectory;
  if (type == "standard") {
    t.kind = hw::TrajectoryKind::Standard;
    run.duration = 3.0;
  } else if (type == "steps") {
    t.kind = hw::TrajectoryKind::Step;
    t.stepTime = r.uniform(0.3, 0.8);
    t.from = r.uniform(0.05, 0.3);
    t.to = t.from + r.sign() * r.uniform(0.03, 0.06);
    run.duration = r.uniform(3.0, 4.0);
    t.duration = run.duration;
  } else if (type == "sinusoid") {
    t.kind = hw::TrajectoryKind::Sinusoid;
    t.offset = r.uniform(0.1, 0.3);
    t.frequencyHz = r.uniform(0.5, 2.0);
    t.amplitude = std::min(r.uniform(0.04, 0.1), 0.45 / (2.0 * kPi * t.frequencyHz));
    t.phase = 0.0;
    run.duration = r.uniform(3.0, 5.0);
    t.duration = run.duration;
  } else if (type == "chirp") {
    t.kind = hw::TrajectoryKind::Chirp;
    t.offset = r.uniform(0.1, 0.3);
    t.f0Hz = r.uniform(0.2, 0.5);
    t.f1Hz = r.uniform(3.0, 6.0);
    t.amplitude = std::min(r.uniform(0.02, 0.05), 0.4 / (2.0 * kPi * t.f1Hz));
    t.logarithmic = r.uniform() < 0.5;
    run.duration = r.uniform(4.0, 5.0);
    t.duration = run.duration;
  } else if (type == "prbs") {
    t.kind = hw::TrajectoryKind::Prbs;
    t.offset = r.uniform(0.1, 0.3);
    t.amplitude = r.uniform(0.015, 0.03);
    t.bitPeriod = r.uniform(0.05, 0.15);
    t.registerLength = 7 + static_cast<int>(r.below(3));
    t.seed = 1 + static_cast<std::uint32_t>(r.below((1u << t.registerLength) - 1));
    run.duration = r.uniform(3.0, 5.0);
    t.duration = run.duration;
  } else if (type == "slow_reversals") {
    // Back and forth between two angles at a low line speed: friction and play at reversals.
    t.kind = hw::TrajectoryKind::ViaPoints;
    const double lo = r.uniform(0.0, 0.15);
    const double hi = lo + r.uniform(0.1, 0.25);
    const double speed = r.uniform(0.08, 0.2);
    const double acceleration = r.uniform(1.0, 4.0);
    std::vector<double> points{lo, hi};
    for (;;) {
      points.push_back(points.size() % 2 == 0 ? lo : hi);
      if (LinearParabolicBlend::withLimits(points, speed, acceleration).duration() > 4.5) {
        points.pop_back();
        break;
      }
    }
    const LinearParabolicBlend blend =
        LinearParabolicBlend::withLimits(points, speed, acceleration);
    t.times = blend.viaTimes();
    t.positions = blend.viaPositions();
    t.acceleration = blend.acceleration();
    run.duration = std::max(3.0, blend.duration() + 0.3);
  } else {
    throw std::invalid_argument("blind scenario: unknown excitation '" + type + "'");
  }
  // Whole control periods (1 ms).
  run.duration = std::round(run.duration * 1000.0) / 1000.0;
  if (t.kind != hw::TrajectoryKind::Standard && t.kind != hw::TrajectoryKind::ViaPoints) {
    t.duration = run.duration;
  }
  return run;
}

/// An excitation of `type` that passes checkFeasibility() with the scenario's limits.
BlindRun feasibleExcitation(const std::string& type, BlindRandom& r, const BlindScenario& s) {
  std::string reason;
  for (int attempt = 0; attempt < 20; ++attempt) {
    BlindRun run = drawExcitation(type, r);
    const auto trajectory = hw::makeTrajectory(run.trajectory);
    const FeasibilityReport f = checkFeasibility(*trajectory, s.nominal.geometry, s.limits,
                                                 s.nominal.inertia, s.nominal.controlPeriod);
    if (f.feasible) return run;
    reason = f.reason;
  }
  throw std::invalid_argument("blind scenario " + s.id + ": no feasible " + type +
                              " excitation: " + reason);
}

}  // namespace

BlindRun redrawBlindRun(const BlindScenario& scenario, const BlindRun& run, std::uint64_t seed) {
  BlindRandom r(seed);
  BlindRun again = feasibleExcitation(run.excitation, r, scenario);
  again.name = run.name;
  again.heldOut = run.heldOut;
  again.noiseSeed = run.noiseSeed;
  again.redrawn = run.redrawn + 1;
  return again;
}

const char* toString(BlindTruthKind kind) {
  switch (kind) {
    case BlindTruthKind::None:
      return "none";
    case BlindTruthKind::Effect:
      return "effect";
    case BlindTruthKind::OutOfCatalogue:
      return "out_of_catalogue";
  }
  return "?";
}

const char* toString(BlindMagnitude magnitude) {
  switch (magnitude) {
    case BlindMagnitude::Small:
      return "small";
    case BlindMagnitude::Medium:
      return "medium";
    case BlindMagnitude::Large:
      return "large";
  }
  return "?";
}

BlindMagnitude blindMagnitudeFromString(const std::string& text) {
  if (text == "small") return BlindMagnitude::Small;
  if (text == "medium") return BlindMagnitude::Medium;
  if (text == "large") return BlindMagnitude::Large;
  throw std::invalid_argument("blind scenario: magnitude '" + text +
                              "' is not one of small, medium, large");
}

const std::vector<std::string>& blindExcitationTypes() {
  static const std::vector<std::string> types{"standard", "steps", "sinusoid",
                                              "chirp",    "prbs",  "slow_reversals"};
  return types;
}

BlindScenario drawBlindScenario(const BlindScenarioRequest& request, std::uint64_t seed,
                                const std::string& id, const sim::JointSimulatorConfig& nominal,
                                const ActuatorLimits& limits, const BlindBounds& bounds) {
  BlindScenario s;
  s.id = id;
  s.seed = seed;
  s.kind = request.kind;
  s.effect = request.effect;
  s.magnitude = request.magnitude;
  s.nominal = nominal;
  s.plant = nominal;
  BlindRandom r(seed);

  // The rig's own noise, near the model's but not exactly it.
  s.baseChain.lvdtNoise = nominal.sensors.lvdtNoise * r.uniform(0.8, 1.3);
  s.baseChain.lvdtNoisePole = r.uniform(0.0, 0.15);
  s.baseChain.forceNoise = r.uniform(0.0, 0.1);
  s.baseChain.lvdtResolution = nominal.actuator.sensors.lvdtResolution;
  s.baseChain.forceResolution = nominal.actuator.sensors.forceResolution;
  s.chain = s.baseChain;

  const bool off = request.nominalOff < 0 ? r.uniform() < 0.4 : request.nominalOff == 1;
  if (off) drawNominalOffsets(s, r);

  if (request.controller.empty()) {
    const double u = r.uniform();
    s.controller = u < 0.7 ? "pd" : (u < 0.85 ? "pid" : "hinf");
  } else {
    s.controller = request.controller;
  }
  const ControllerKind kind =
      s.controller == "pd"    ? ControllerKind::Pd
      : s.controller == "pid" ? ControllerKind::RobustPid
      : s.controller == "hinf"
          ? ControllerKind::HInfLead
          : throw std::invalid_argument("blind scenario: controller '" + s.controller +
                                        "' is not pd, pid or hinf");
  s.law = sim::standardControlLaw(nominal, kind);

  Drawer d(r, bounds, s);
  switch (request.kind) {
    case BlindTruthKind::None:
      if (!request.effect.empty()) {
        throw std::invalid_argument("blind scenario: kind none with effect '" + request.effect +
                                    "'");
      }
      break;
    case BlindTruthKind::Effect: {
      if (!isCatalogue(request.effect)) {
        throw std::invalid_argument("blind scenario: '" + request.effect +
                                    "' is not a catalogue effect");
      }
      const bool canAlternate = request.effect == "transport_delay" ||
                                request.effect == "sensor_errors" || request.effect == "lvdt_noise";
      const bool alternative =
          canAlternate && (request.alternative < 0 ? r.uniform() < 0.5 : request.alternative == 1);
      s.mechanism = alternative ? "alternative" : "simulator";
      drawCatalogueEffect(s, r, d, alternative);
      break;
    }
    case BlindTruthKind::OutOfCatalogue:
      if (!isOutOfCatalogue(request.effect)) {
        throw std::invalid_argument("blind scenario: '" + request.effect +
                                    "' is not an out-of-catalogue effect of the blind suite");
      }
      s.mechanism = "alternative";
      drawOutOfCatalogueEffect(s, r, d);
      break;
  }

  // Excitations: one type only in the held-out set; the diagnosis runs have the other five and
  // one of them twice; the held-out set adds three of the five.
  std::vector<std::string> types = blindExcitationTypes();
  const std::size_t only = r.below(types.size());
  s.heldOutOnlyExcitation = types[only];
  std::vector<std::string> shared;
  for (std::size_t i = 0; i < types.size(); ++i) {
    if (i != only) shared.push_back(types[i]);
  }
  std::vector<std::string> diagnosis = shared;
  diagnosis.push_back(shared[r.below(shared.size())]);
  for (std::size_t i = diagnosis.size() - 1; i > 0; --i)
    std::swap(diagnosis[i], diagnosis[r.below(i + 1)]);
  std::vector<std::string> held{types[only]};
  std::vector<std::string> pool = shared;
  for (int n = 0; n < kBlindHeldOutRuns - 1; ++n) {
    const std::size_t k = r.below(pool.size());
    held.push_back(pool[k]);
    pool.erase(pool.begin() + static_cast<std::ptrdiff_t>(k));
  }
  for (std::size_t i = held.size() - 1; i > 0; --i) std::swap(held[i], held[r.below(i + 1)]);

  s.limits = limits;
  auto addRun = [&](const std::string& type, const std::string& name, bool heldOut) {
    BlindRun run = feasibleExcitation(type, r, s);
    run.name = name;
    run.heldOut = heldOut;
    run.noiseSeed = blindSeed(seed, s.runs.size(), 7);
    s.runs.push_back(std::move(run));
  };
  for (std::size_t i = 0; i < diagnosis.size(); ++i) {
    addRun(diagnosis[i], "d" + std::to_string(i + 1), false);
  }
  for (std::size_t i = 0; i < held.size(); ++i) addRun(held[i], "h" + std::to_string(i + 1), true);
  return s;
}

std::vector<BlindScenarioRequest> planBlindSuite(int count, std::uint64_t seed) {
  BlindRandom r(blindSeed(seed, 0xB11D));
  std::vector<std::string> effects = catalogueEffectNames();
  for (std::size_t i = effects.size() - 1; i > 0; --i)
    std::swap(effects[i], effects[r.below(i + 1)]);
  std::vector<std::string> outside = outOfCatalogueEffectNames();
  for (std::size_t i = outside.size() - 1; i > 0; --i)
    std::swap(outside[i], outside[r.below(i + 1)]);
  std::vector<BlindScenarioRequest> plan;
  int effectIndex = 0;
  int outsideIndex = 0;
  for (int i = 0; i < count; ++i) {
    BlindScenarioRequest q;
    const int slot = i % 5;
    if (slot == 0) {
      q.kind = BlindTruthKind::None;
    } else if (slot == 4) {
      q.kind = BlindTruthKind::OutOfCatalogue;
      q.effect = outside[static_cast<std::size_t>(outsideIndex) % outside.size()];
      q.magnitude = outsideIndex % 2 == 0 ? BlindMagnitude::Large : BlindMagnitude::Medium;
      ++outsideIndex;
    } else {
      q.kind = BlindTruthKind::Effect;
      q.effect = effects[static_cast<std::size_t>(effectIndex) % effects.size()];
      // Magnitudes cycle large, medium, small, shifted per round of the catalogue so that every
      // effect meets every class.
      const int round = effectIndex / static_cast<int>(effects.size());
      q.magnitude = static_cast<BlindMagnitude>(
          2 - (effectIndex % static_cast<int>(effects.size()) + round) % 3);
      ++effectIndex;
    }
    plan.push_back(q);
  }
  for (std::size_t i = plan.size(); i > 1; --i) std::swap(plan[i - 1], plan[r.below(i)]);
  return plan;
}

}  // namespace rigbench::diagnosis

#include "sim/blindSuite/blindRig.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/common/validation.h"
#include "core/kinematics/jointKinematics.h"
#include "sim/blindSuite/blindRandom.h"
#include "sim/jointSimulator.h"

namespace rigbench::diagnosis {

namespace {
constexpr double kTwoPi = 6.283185307179586;

double quantise(double value, double step) {
  return step > 0.0 ? step * std::round(value / step) : value;
}
}  // namespace

bool BlindRigChain::isValid(std::string* error) const {
  Validator v("BlindRigChain");
  v.nonNegative("lvdtNoise", lvdtNoise)
      .inRange("lvdtNoisePole", lvdtNoisePole, 0.0, 0.95)
      .nonNegative("forceNoise", forceNoise)
      .nonNegative("lvdtResolution", lvdtResolution)
      .nonNegative("forceResolution", forceResolution)
      .positive("lvdtGain[0]", lvdtGain[0])
      .positive("lvdtGain[1]", lvdtGain[1])
      .positive("forceGain[0]", forceGain[0])
      .positive("forceGain[1]", forceGain[1])
      .finite("lvdtOffset[0]", lvdtOffset[0])
      .finite("lvdtOffset[1]", lvdtOffset[1])
      .finite("forceOffset[0]", forceOffset[0])
      .finite("forceOffset[1]", forceOffset[1])
      .finite("forceDriftRate[0]", forceDriftRate[0])
      .finite("forceDriftRate[1]", forceDriftRate[1])
      .nonNegative("forceDriftWalk", forceDriftWalk)
      .inRange("commandDelay", commandDelay, 0.0, 0.05)
      .nonNegative("deadBand", deadBand)
      .inRange("gainRippleAmplitude", gainRippleAmplitude, 0.0, 0.9)
      .nonNegative("gainRippleHz", gainRippleHz)
      .finite("gainRipplePhase", gainRipplePhase)
      .finite("gravityTorque", gravityTorque)
      .finite("gravityPhase", gravityPhase);
  return v.report(error);
}

sim::JointSimulatorConfig chainedPlant(const sim::JointSimulatorConfig& plant) {
  sim::JointSimulatorConfig c = plant;
  c.actuator.sensors.lvdtResolution = 0.0;
  c.actuator.sensors.forceResolution = 0.0;
  c.actuator.sensors.lvdtNoise = 0.0;
  c.actuator.sensors.forceNoise = 0.0;
  c.sensors.lvdtNoise = 0.0;
  return c;
}

sim::RigLogSamples runBlindRig(const sim::JointSimulatorConfig& plant, const BlindRigChain& chain,
                               const JointControlLawConfig& law, const Trajectory& trajectory,
                               std::size_t samples, double initialAngle) {
  std::string error;
  if (!chain.isValid(&error)) throw std::invalid_argument(error);
  const sim::JointSimulatorConfig config = chainedPlant(plant);
  sim::JointSimulator sim(config);
  sim.reset(initialAngle);
  JointControlLaw control(law, trajectory);
  const double period = config.controlPeriod;

  BlindRandom random(chain.seed);
  std::array<double, 2> noise{chain.lvdtNoise * random.normal(), chain.lvdtNoise * random.normal()};
  const double innovation = std::sqrt(1.0 - chain.lvdtNoisePole * chain.lvdtNoisePole);
  std::array<double, 2> walk{0.0, 0.0};

  auto drift = [&](std::size_t i, double t) { return chain.forceDriftRate[i] * t + walk[i]; };
  auto sense = [&](double t) {
    SensorFrame frame = sim.sensors();
    for (std::size_t i = 0; i < 2; ++i) {
      const double lvdt = chain.lvdtGain[i] * frame.lvdt[i] + chain.lvdtOffset[i] + noise[i];
      frame.lvdt[i] = quantise(lvdt, chain.lvdtResolution);
      if (std::isfinite(frame.lvdtVelocity[i])) frame.lvdtVelocity[i] *= chain.lvdtGain[i];
      const double force = chain.forceGain[i] * frame.force[i] + chain.forceOffset[i] +
                           drift(i, t) + chain.forceNoise * random.normal();
      frame.force[i] = quantise(force, chain.forceResolution) + 0.0;  // no "-0" in the log
    }
    return frame;
  };

  std::vector<std::array<double, 2>> issued;  // the controller's commands, one per tick
  issued.reserve(samples);
  const double delaySteps = chain.commandDelay / period;
  const auto whole = static_cast<std::ptrdiff_t>(std::floor(delaySteps));
  const double fraction = delaySteps - static_cast<double>(whole);
  auto issuedAt = [&](std::ptrdiff_t k) {
    return k < 0 ? std::array<double, 2>{0.0, 0.0} : issued[static_cast<std::size_t>(k)];
  };

  sim::RigLogSamples log;
  log.reserve(samples);
  JointControlOutput out;
  for (std::size_t k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k) * period;
    const SensorFrame frame = sense(t);
    if (k == 0) control.reset(frame);
    const Status s = control.step(frame, &out);
    log.t.push_back(frame.time);
    log.lvdt1.push_back(frame.lvdt[0]);
    log.lvdt2.push_back(frame.lvdt[1]);
    log.fs1.push_back(frame.force[0]);
    log.fs2.push_back(frame.force[1]);
    log.i1.push_back(frame.valveCurrent[0]);
    log.i2.push_back(frame.valveCurrent[1]);
    log.gammaTrue.push_back(sim.signals().angle);
    log.beamForce.push_back(sim.signals().beamForce);
    log.touching.push_back(sim.signals().touching ? 1.0 : 0.0);
    sim::appendControlSample(out, s, &log);
    issued.push_back(out.command.force);

    // What reaches the plant's force loops over this control period.
    const auto kk = static_cast<std::ptrdiff_t>(k);
    const std::array<double, 2> a = issuedAt(kk - whole);
    const std::array<double, 2> b = issuedAt(kk - whole - 1);
    const double gain = 1.0 + chain.gainRippleAmplitude *
                                  std::sin(kTwoPi * chain.gainRippleHz * t + chain.gainRipplePhase);
    const double gamma = sim.signals().angle;
    const Eigen::Vector2d jac = jacobian(config.geometry, gamma);
    const double torque = chain.gravityTorque * std::sin(gamma + chain.gravityPhase);
    CommandFrame command;
    command.sequence = k;
    for (std::size_t i = 0; i < 2; ++i) {
      double f = (1.0 - fraction) * a[i] + fraction * b[i];
      if (chain.deadBand > 0.0) {
        f = std::abs(f) <= chain.deadBand ? 0.0 : f - std::copysign(chain.deadBand, f);
      }
      f *= gain;
      f -= drift(i, t);
      const double j = jac(static_cast<Eigen::Index>(i));
      f += j * torque / jac.squaredNorm();
      command.force[i] = f;
    }
    sim.stepControlPeriod(command);

    // Sensor noise and drift for the next sample.
    for (std::size_t i = 0; i < 2; ++i) {
      noise[i] = chain.lvdtNoisePole * noise[i] + innovation * chain.lvdtNoise * random.normal();
      walk[i] += chain.forceDriftWalk * std::sqrt(period) * random.normal();
    }
  }
  return log;
}

}  // namespace rigbench::diagnosis

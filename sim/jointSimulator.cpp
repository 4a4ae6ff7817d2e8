#include "sim/jointSimulator.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/kinematics/jointKinematics.h"

namespace rigbench::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;

const JointSimulatorConfig& validated(const JointSimulatorConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument(error);
  return config;
}

Status worse(Status a, Status b) {
  auto rank = [](Status s) {
    switch (s) {
      case Status::Ok:
        return 0;
      case Status::Saturated:
        return 1;
      default:
        return 2;
    }
  };
  return rank(b) > rank(a) ? b : a;
}
}  // namespace

ActuatorConfig jointActuatorConfig(const JointSimulatorConfig& config, int index) {
  ActuatorConfig a = config.actuator;
  a.sensors.lvdtNoise =
      config.effects.lvdtNoise.enabled ? config.effects.lvdtNoise.noise : config.sensors.lvdtNoise;
  a.sensors.seed = config.sensors.seed + static_cast<std::uint64_t>(index);
  return a;
}

JointSimulator::JointSimulator(const JointSimulatorConfig& config)
    : config_(validated(config)),
      actuator1_(jointActuatorConfig(config, 0), config.forceLoop),
      actuator2_(jointActuatorConfig(config, 1), config.forceLoop) {
  const UnmodelledEffectsConfig& e = config_.effects;
  shaftFlexible_ = e.backlash.enabled || e.resonance.enabled;
  if (e.resonance.enabled) {
    hubInertia_ = e.resonance.hubInertia;
    armInertia_ = config_.inertia - hubInertia_;
    // Two inertias joined by the shaft: omega^2 = k (1/I_h + 1/I_a). (The actuators' damping
    // acts through the 40 Hz band-limited velocity, so at the mode the hub is nearly free.)
    const double reduced = hubInertia_ * armInertia_ / config_.inertia;
    const double omega = kTwoPi * e.resonance.frequencyHz;
    shaftStiffness_ = omega * omega * reduced;
    shaftDamping_ = 2.0 * e.resonance.dampingRatio * omega * reduced;
  } else if (e.backlash.enabled) {
    hubInertia_ = e.backlash.hubInertia;
    armInertia_ = config_.inertia - hubInertia_;
    shaftStiffness_ = e.backlash.stiffness;
    shaftDamping_ = e.backlash.damping;
  } else {
    hubInertia_ = 0.0;
    armInertia_ = config_.inertia;
  }
  halfPlay_ = e.backlash.enabled ? 0.5 * e.backlash.width : 0.0;
  inverseInertia_ = 1.0 / config_.inertia;
  inverseHubInertia_ = shaftFlexible_ ? 1.0 / hubInertia_ : 0.0;
  inverseArmInertia_ = 1.0 / armInertia_;
  inverseCoulombVelocity_ = 1.0 / config_.friction.coulombVelocity;
  delay_.configure(
      e.transportDelay.enabled
          ? static_cast<int>(std::lround(e.transportDelay.delay / config_.actuator.samplePeriod))
          : 0);
  reset(0.0);
}

void JointSimulator::reset(double angle) noexcept {
  x_ = {angle, 0.0, angle, 0.0, 0.0, 0.0};
  plantSteps_ = 0;
  controlTicks_ = 0;
  mountDeflection_ = {0.0, 0.0};
  heldActuatorTorque_ = 0.0;
  delay_.reset({0.0, 0.0});
  const Eigen::Vector2d rho = inverseKinematics(config_.geometry, angle);
  const double rho0[2] = {config_.geometry.rho10, config_.geometry.rho20};
  Actuator* actuators[2] = {&actuator1_, &actuator2_};
  signals_ = JointSignals{};
  signals_.angle = angle;
  signals_.hubAngle = angle;
  for (std::size_t i = 0; i < 2; ++i) {
    const double xp = rho(static_cast<Eigen::Index>(i)) - rho0[i];
    actuators[i]->reset(xp);
    // One locked step with zero command gives consistent outputs (sensor values at rest).
    ActuatorOutput& out = outputs_[i];
    out = ActuatorOutput{};
    const ActuatorContinuousState& s = actuators[i]->continuousState();
    const double ks = actuators[i]->config().mechanics.sensorStiffness;
    const SensorConfig& sc = actuators[i]->config().sensors;
    auto quantise = [](double v, double q) { return q > 0.0 ? q * std::round(v / q) : v; };
    out.deflection = s[0];
    out.sensedForce = ks * s[0];
    out.measuredForce = quantise(out.sensedForce, sc.forceResolution);
    out.measuredLength = quantise(xp + s[0], sc.lvdtResolution);
    out.pistonPosition = xp;
    out.valveCurrent = actuators[i]->config().controller.currentOffset;
    signals_.pistonPosition[i] = xp;
    signals_.sensedForce[i] = out.sensedForce;
  }
  sampleSensors();
}

void JointSimulator::derivatives(const JointMechanicalState& x,
                                 JointMechanicalState& dxdt) const noexcept {
  const JointFrictionConfig& f = config_.friction;
  const double friction = f.viscous * x[1] + f.coulomb * tanhByExp(x[1] * inverseCoulombVelocity_);
  const BeamContact beam = config_.contact.enabled
                               ? beamContact(config_.contact, x[0], x[1], x[4], x[5])
                               : BeamContact{};
  const double contact = beam.contact.torque;
  dxdt[4] = x[5];
  dxdt[5] = beam.beamAcceleration;
  if (!shaftFlexible_) {
    const double acceleration = (heldActuatorTorque_ - friction + contact) * inverseInertia_;
    dxdt[0] = x[1];
    dxdt[1] = acceleration;
    dxdt[2] = x[1];
    dxdt[3] = acceleration;
    return;
  }
  // Shaft between hub (actuators) and arm: dead band of +-halfPlay, then spring and damper.
  const double twist = x[2] - x[0];
  double shaft = 0.0;
  if (twist > halfPlay_) {
    shaft = shaftStiffness_ * (twist - halfPlay_) + shaftDamping_ * (x[3] - x[1]);
  } else if (twist < -halfPlay_) {
    shaft = shaftStiffness_ * (twist + halfPlay_) + shaftDamping_ * (x[3] - x[1]);
  }
  dxdt[0] = x[1];
  dxdt[1] = (shaft - friction + contact) * inverseArmInertia_;
  dxdt[2] = x[3];
  dxdt[3] = (heldActuatorTorque_ - shaft) * inverseHubInertia_;
}

Status JointSimulator::stepPlant(const std::array<double, 2>& forceCommand) noexcept {
  if (!std::isfinite(forceCommand[0]) || !std::isfinite(forceCommand[1])) {
    return Status::InvalidInput;
  }
  const double dt = config_.actuator.samplePeriod;
  const UnmodelledEffectsConfig& e = config_.effects;
  const std::array<double, 2> command = delay_.push(forceCommand);

  const double hub = x_[2];
  const double hubRate = x_[3];
  const JointGeometry& g = config_.geometry;
  // rigbench::inverseKinematics and rigbench::jacobian(g, hub), term for term (the same bits;
  // jointSimulatorTest checks the piston velocities against jacobian), with one sincos per angle
  // instead of their separate sin and cos calls.
  double sinHub = 0.0;
  double cosHub = 0.0;
  double sinOther = 0.0;
  double cosOther = 0.0;
  ::sincos(hub, &sinHub, &cosHub);
  ::sincos(g.psi - hub, &sinOther, &cosOther);
  const double l1 = g.lambda1();
  const double l2 = g.lambda2();
  const Eigen::Vector2d rho(std::sqrt(l1 * l1 + g.r * g.r - 2.0 * l1 * g.r * cosHub),
                            std::sqrt(l2 * l2 + g.r * g.r - 2.0 * l2 * g.r * cosOther));
  const Eigen::Vector2d jac(l1 * g.r * sinHub / rho(0), -l2 * g.r * sinOther / rho(1));
  const double rho0[2] = {g.rho10, g.rho20};
  Actuator* actuators[2] = {&actuator1_, &actuator2_};

  // Supply pressure from the flow both pistons drew at the end of the last step; it enters each
  // actuator's static force characteristic and damping (sim::Actuator::setSupplyPressure). The
  // flow is the pistons' kinematic one, A J_i theta_h' (A1 extending, A2 retracting), not
  // ActuatorOutput::supplyFlow: that one also has the load cell's deflection rate, a stiff
  // zero-mean vibration of ~1e-5 m that, fed back through this one-step pressure update, made
  // the force loops diverge (NaN within 0.1 s of the standard move at R_s = 2e10 Pa s/m^3).
  double flow = 0.0;
  for (std::size_t i = 0; i < 2; ++i) {
    const double v = jac(static_cast<Eigen::Index>(i)) * hubRate;
    flow += v > 0.0 ? config_.actuator.force.pushArea * v : -config_.actuator.force.pullArea * v;
  }
  const double pressureRatio =
      supplyPressureRatio(e.supplyPressureDrop, config_.actuator.supplyPressure, flow);

  std::array<ActuatorInput, 2> inputs{};
  for (std::size_t i = 0; i < 2; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    // The mount yields under the load force of the previous step (quasi-static, massless). Its
    // rate is not added to the piston velocity: fed through the steep low-velocity damping it
    // would close an algebraic loop (gain c / (k_m dt) >> 1) that the quasi-static mount cannot
    // resolve; the deflection shifts the stroke and the LVDT (docs/model.md section 5).
    const double deflection = mountDeflection(e.mountCompliance, outputs_[i].forceOnLoad);
    mountDeflection_[i] = deflection;
    const double xp = rho(k) - rho0[i] + deflection;
    actuators[i]->setPistonPosition(xp);
    if (e.supplyPressureDrop.enabled) {
      actuators[i]->setSupplyPressure(pressureRatio * config_.actuator.supplyPressure);
    }
    inputs[i].forceCommand = command[i];
    inputs[i].pistonVelocity = jac(k) * hubRate;
  }
  // A non-finite piston velocity (a diverged arm) is refused before either actuator advances.
  if (!std::isfinite(inputs[0].pistonVelocity) || !std::isfinite(inputs[1].pistonVelocity)) {
    return Status::InvalidInput;
  }
  const std::array<Status, 2> stepped =
      Actuator::stepPair(actuator1_, inputs[0], &outputs_[0], actuator2_, inputs[1], &outputs_[1]);

  Status status = Status::Ok;
  double torque = 0.0;
  for (std::size_t i = 0; i < 2; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const double vp = inputs[i].pistonVelocity;
    status = worse(status, stepped[i]);
    const ActuatorOutput& out = outputs_[i];
    const double load = out.forceOnLoad - pistonFriction(e.pistonFriction, vp, pressureRatio);
    torque += jac(k) * load;
    signals_.forceCommand[i] = command[i];
    signals_.sensedForce[i] = out.sensedForce;
    signals_.loadForce[i] = load;
    signals_.pistonPosition[i] = out.pistonPosition;
    signals_.pistonVelocity[i] = vp;
    signals_.valveCurrent[i] = out.valveCurrent;
  }
  heldActuatorTorque_ = torque;

  const int n = config_.jointSubsteps;
  const double h = dt / n;
  double t = time();
  auto system = [this](const JointMechanicalState& x, JointMechanicalState& dxdt, double) {
    derivatives(x, dxdt);
  };
  for (int i = 0; i < n; ++i) {
    stepper_.do_step(system, x_, t, h);
    t += h;
  }
  ++plantSteps_;

  const ContactForce contact = beamContact(config_.contact, x_[0], x_[1], x_[4], x_[5]).contact;
  signals_.time = time();
  signals_.angle = x_[0];
  signals_.velocity = x_[1];
  signals_.hubAngle = x_[2];
  signals_.actuatorTorque = torque;
  signals_.beamForce = contact.force;
  signals_.touching = contact.touching;
  signals_.pressureRatio = pressureRatio;
  return status;
}

Status JointSimulator::stepControlPeriod(const CommandFrame& command) noexcept {
  if (!std::isfinite(command.force[0]) || !std::isfinite(command.force[1])) {
    return Status::InvalidInput;
  }
  Status status = Status::Ok;
  const int n = config_.plantStepsPerControl();
  for (int i = 0; i < n; ++i) {
    status = worse(status, stepPlant(command.force));
  }
  ++controlTicks_;
  sampleSensors();
  return status;
}

void JointSimulator::sampleSensors() noexcept {
  sensors_.sequence = controlTicks_;
  sensors_.time = time();
  for (std::size_t i = 0; i < 2; ++i) {
    const ActuatorOutput& out = outputs_[i];
    sensors_.lvdt[i] = out.measuredLength;
    sensors_.force[i] = out.measuredForce;
    sensors_.lvdtVelocity[i] = out.relativeVelocity;
    sensors_.valveCurrent[i] = out.valveCurrent;
  }
  applySensorErrors(config_.effects.sensorErrors, &sensors_);
}

}  // namespace rigbench::sim

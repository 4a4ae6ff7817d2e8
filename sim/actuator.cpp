#include "sim/actuator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rigbench::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;

const ActuatorConfig& validated(const ActuatorConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument(error);
  return config;
}

double quantise(double value, double resolution) {
  return resolution > 0.0 ? resolution * std::round(value / resolution) : value;
}
}  // namespace

Actuator::Actuator(const ActuatorConfig& config, ForceLoop loop)
    : config_(validated(config)),
      loop_(loop),
      hysteresis_(config.hysteresis),
      valve_(makeValveFilter(config.valve)),
      fluid_(makeFluidFilter(config.fluid)),
      arx_(makeArxValveFilter(config.valve)),
      useArx_(config.asBuilt.arxLinearPart),
      delaySteps_(static_cast<int>(std::lround(config.asBuilt.loopDelay / config.samplePeriod))),
      driverAlpha_(
          config.asBuilt.driverBandwidthHz > 0.0
              ? 1.0 - std::exp(-kTwoPi * config.asBuilt.driverBandwidthHz * config.samplePeriod)
              : 0.0),
      lowFrequencyGain_(config.asBuilt.lowFrequencyGainRatio,
                        config.asBuilt.lowFrequencyGainCornerHz, config.samplePeriod,
                        config.asBuilt.lowFrequencyGainSpan),
      force_(config.force, config.supplyPressure),
      damping_(config.damping, config.supplyPressure),
      leadLag_(makeLeadLag(config.controller)),
      velocityPole_(kTwoPi * config.damping.velocityFilterHz),
      inverseMass_(1.0 / config.mechanics.mass) {
  nullPosition_ = force_.nullPosition();
  fluidDcGain_ = fluid_.dcGain();
  forceStepLimit_ = config.asBuilt.forceRateLimit * config.samplePeriod;
  fixtureCompliant_ = config.asBuilt.fixtureStiffnessPush > 0.0;
  reset();
}

void Actuator::reset(double pistonPosition) {
  const ControllerConfig& c = config_.controller;
  const double current =
      std::clamp(quantise(c.currentOffset, c.currentResolution), -c.currentLimit, c.currentLimit);
  hysteresis_.resetTo(current);
  delayLine_.fill(current);
  delayIndex_ = 0;
  driverCurrent_ = current;
  const double xTilde = hysteresis_.output();
  valve_.reset(xTilde);
  arx_.reset(xTilde);
  const double xv = valve_.dcGain() * xTilde;
  lowFrequencyGain_.reset(xv - nullPosition_);
  const double fTilde = force_.force(seenOpening(xv));
  limitedForce_ = fTilde;
  fluid_.reset(fTilde);
  const double f = fluid_.dcGain() * fTilde;
  x_ = {f / config_.mechanics.sensorStiffness, 0.0, 0.0, 0.0, 0.0, 0.0};
  heldVelocityFactor_ = 1.0;
  fixtureDeflection_ = fixtureDeflection(config_.asBuilt, f);
  steps_ = 0;
  pistonPosition_ = pistonPosition;
  supplyPressure_ = config_.supplyPressure;
  noise_.seed(config_.sensors.seed);
  heldForce_ = f;
  heldCommand_ = 0.0;
  heldPistonVelocity_ = 0.0;
  heldCurve_ = damping_.curve(xv - nullPosition_);
}

template <class State>
void Actuator::derivatives(const State& x, std::size_t offset, State& dxdt) const {
  const MechanicsConfig& m = config_.mechanics;
  const double* xi = x.data() + offset;
  double* di = dxdt.data() + offset;
  const double relativeVelocity = heldPistonVelocity_ + heldVelocityFactor_ * xi[1];
  const double damping = heldCurve_.force(xi[2]);
  di[0] = xi[1];
  di[1] = (heldForce_ - damping - xi[3] - m.sensorStiffness * xi[0] - m.sensorDamping * xi[1]) *
          inverseMass_;
  di[2] = velocityPole_ * (relativeVelocity - xi[2]);
  di[3] =
      dahlFrictionRate(xi[3], relativeVelocity, config_.friction.sigma, config_.friction.coulomb);
  if (loop_ == ForceLoop::LeadLag) {
    const double error = heldCommand_ - m.sensorStiffness * xi[0];
    di[4] = xi[5];
    di[5] = -leadLag_.a0 * xi[4] - leadLag_.a1 * xi[5] + error;
  } else {
    di[4] = 0.0;
    di[5] = 0.0;
  }
}

double Actuator::seenOpening(double xv) {
  if (!lowFrequencyGain_.enabled()) return xv;
  return nullPosition_ + lowFrequencyGain_.step(xv - nullPosition_);
}

bool Actuator::isFinite(const ActuatorInput& input) {
  return std::isfinite(input.forceCommand) && std::isfinite(input.currentCommand) &&
         std::isfinite(input.pistonVelocity);
}

Status Actuator::beginStep(const ActuatorInput& input) {
  const ControllerConfig& c = config_.controller;
  const double ks = config_.mechanics.sensorStiffness;
  const double sensed = ks * x_[0];
  const double error = input.forceCommand - sensed;

  double current = c.currentOffset;
  switch (loop_) {
    case ForceLoop::OpenLoop:
      current += input.currentCommand;
      break;
    case ForceLoop::Proportional:
      current += c.ka * c.kf * error;
      break;
    case ForceLoop::LeadLag:
      current += c.ka * (leadLag_.c0 * x_[4] + leadLag_.c1 * x_[5] + leadLag_.d * error);
      break;
  }
  Status status = Status::Ok;
  if (std::abs(current) > c.currentLimit) status = Status::Saturated;
  current = std::clamp(
      quantise(std::clamp(current, -c.currentLimit, c.currentLimit), c.currentResolution),
      -c.currentLimit, c.currentLimit);

  if (delaySteps_ > 0) {
    // Ring buffer of delaySteps_ + 1 entries: write now, read what was written delaySteps_ ago.
    delayLine_[static_cast<std::size_t>(delayIndex_)] = current;
    delayIndex_ = (delayIndex_ + 1) % (delaySteps_ + 1);
    current = delayLine_[static_cast<std::size_t>(delayIndex_)];
  }
  if (driverAlpha_ > 0.0) {
    driverCurrent_ += driverAlpha_ * (current - driverCurrent_);
    current = driverCurrent_;
  }

  const double xTilde = hysteresis_.update(current);
  const double xv = useArx_ ? arx_.step(xTilde) : valve_.step(xTilde);
  double fTilde = force_.force(seenOpening(xv), supplyPressure_);
  if (forceStepLimit_ > 0.0) {
    limitedForce_ += std::clamp(fTilde - limitedForce_, -forceStepLimit_, forceStepLimit_);
    fTilde = limitedForce_;
  }
  heldForce_ = useArx_ ? fluidDcGain_ * fTilde : fluid_.step(fTilde);
  heldCurve_ = damping_.curve(xv - nullPosition_, supplyPressure_);
  heldCommand_ = input.forceCommand;
  heldPistonVelocity_ = input.pistonVelocity;
  if (fixtureCompliant_) {
    // Quasi-static fixture: it carries the load-cell force, so x_f' = x_f'(F_s) k_s x_s'.
    heldVelocityFactor_ = 1.0 + ks * fixtureCompliance(config_.asBuilt, sensed);
  }
  stepCurrent_ = current;
  stepStaticPosition_ = xTilde;
  stepValvePosition_ = xv;
  stepStaticForce_ = fTilde;
  return status;
}

void Actuator::endStep(const ActuatorInput& input, ActuatorOutput* out) {
  // The exact Dahl flow never leaves [-F_c, F_c]; keep the discrete one there too.
  x_[3] = std::clamp(x_[3], -config_.friction.coulomb, config_.friction.coulomb);
  ++steps_;
  pistonPosition_ += input.pistonVelocity * config_.samplePeriod;

  const SensorConfig& s = config_.sensors;
  const double ks = config_.mechanics.sensorStiffness;
  out->time = time();
  out->deflection = x_[0];
  if (fixtureCompliant_) fixtureDeflection_ = fixtureDeflection(config_.asBuilt, ks * x_[0]);
  out->fixtureDeflection = fixtureDeflection_;
  out->sensedForce = ks * x_[0];
  double forceNoise = 0.0;
  double lengthNoise = 0.0;
  if (s.forceNoise > 0.0) forceNoise = s.forceNoise * noise_();
  if (s.lvdtNoise > 0.0) lengthNoise = s.lvdtNoise * noise_();
  out->measuredForce = quantise(out->sensedForce + forceNoise, s.forceResolution);
  out->measuredLength =
      quantise(pistonPosition_ + x_[0] + fixtureDeflection_ + lengthNoise, s.lvdtResolution);
  out->relativeVelocity = input.pistonVelocity + heldVelocityFactor_ * x_[1];
  out->dampingForce = heldCurve_.force(x_[2]);
  out->frictionForce = x_[3];
  out->hydraulicForce = heldForce_;
  out->forceOnLoad = heldForce_ - out->dampingForce - out->frictionForce;
  out->staticForce = stepStaticForce_;
  out->valveCurrent = stepCurrent_;
  out->valveStaticPosition = stepStaticPosition_;
  out->valvePosition = stepValvePosition_;
  out->pistonPosition = pistonPosition_;
  out->supplyPressure = supplyPressure_;
  const double v = out->relativeVelocity;
  out->supplyFlow = v > 0.0 ? config_.force.pushArea * v : -config_.force.pullArea * v;
}

Status Actuator::step(const ActuatorInput& input, ActuatorOutput* out) {
  if (out == nullptr || !isFinite(input)) return Status::InvalidInput;
  const Status status = beginStep(input);
  const double dt = config_.samplePeriod / config_.substeps;
  double t = time();
  auto system = [this](const ActuatorContinuousState& x, ActuatorContinuousState& dxdt, double) {
    derivatives(x, 0, dxdt);
  };
  for (int i = 0; i < config_.substeps; ++i) {
    stepper_.do_step(system, x_, t, dt);
    t += dt;
  }
  endStep(input, out);
  return status;
}

std::array<Status, 2> Actuator::stepPair(Actuator& a, const ActuatorInput& inputA,
                                         ActuatorOutput* outA, Actuator& b,
                                         const ActuatorInput& inputB, ActuatorOutput* outB) {
  if (outA == nullptr || outB == nullptr || !isFinite(inputA) || !isFinite(inputB) ||
      a.config_.samplePeriod != b.config_.samplePeriod ||
      a.config_.substeps != b.config_.substeps) {
    const Status statusA = a.step(inputA, outA);
    return {statusA, b.step(inputB, outB)};
  }
  const std::array<Status, 2> status{a.beginStep(inputA), b.beginStep(inputB)};
  // The same runge_kutta4 as step() on the two states side by side: odeint's algebra works entry
  // by entry, so each half sees exactly the operations of its own 6-entry integration.
  using PairState = std::array<double, 12>;
  PairState x{};
  std::copy(a.x_.begin(), a.x_.end(), x.begin());
  std::copy(b.x_.begin(), b.x_.end(), x.begin() + 6);
  const double dt = a.config_.samplePeriod / a.config_.substeps;
  double t = a.time();
  auto system = [&a, &b](const PairState& state, PairState& dxdt, double) {
    a.derivatives(state, 0, dxdt);
    b.derivatives(state, 6, dxdt);
  };
  boost::numeric::odeint::runge_kutta4<PairState> stepper;
  for (int i = 0; i < a.config_.substeps; ++i) {
    stepper.do_step(system, x, t, dt);
    t += dt;
  }
  std::copy(x.begin(), x.begin() + 6, a.x_.begin());
  std::copy(x.begin() + 6, x.end(), b.x_.begin());
  a.endStep(inputA, outA);
  b.endStep(inputB, outB);
  return status;
}

Status Actuator::setSupplyPressure(double pressure) {
  if (!std::isfinite(pressure) || pressure < 0.0) return Status::InvalidInput;
  supplyPressure_ = pressure;
  return Status::Ok;
}

double restCurrentOffset(const ActuatorConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument(error);
  ValveHysteresis hysteresis(config.hysteresis);
  const ForceCharacteristic force(config.force, config.supplyPressure);
  const double target = force.nullPosition() / makeValveFilter(config.valve).dcGain();
  double low = -hysteresis.span();
  double high = hysteresis.span();
  for (int i = 0; i < 200 && high - low > 1e-12; ++i) {
    const double mid = 0.5 * (low + high);
    hysteresis.resetTo(mid);
    (hysteresis.output() > target ? high : low) = mid;
  }
  return 0.5 * (low + high);
}

}  // namespace rigbench::sim

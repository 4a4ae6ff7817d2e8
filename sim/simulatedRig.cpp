#include "sim/simulatedRig.h"

#include <algorithm>
#include <cmath>

#include "sim/unmodelledEffects.h"

namespace rigbench::sim {

SimulatedRig::SimulatedRig(const JointSimulatorConfig& config, double initialAngle)
    : simulator_(config) {
  simulator_.reset(initialAngle);
}

Status SimulatedRig::read(SensorFrame* out) noexcept {
  if (out == nullptr) return Status::InvalidInput;
  if (locked()) {
    *out = lockedFrame_;
    return Status::Ok;
  }
  *out = simulator_.sensors();
  out->sequence += sequenceOffset_;
  out->time += timeOffset_;
  return Status::Ok;
}

double SimulatedRig::valveCurrentLimit() const noexcept {
  return std::min(simulator_.actuator(0).config().controller.currentLimit,
                  simulator_.actuator(1).config().controller.currentLimit);
}

Status SimulatedRig::write(const CommandFrame& command) noexcept {
  if (!armed_) return Status::Error;
  if (command.mode == CommandMode::ValveCurrent) {
    if (!std::isfinite(command.valveCurrent[0]) || !std::isfinite(command.valveCurrent[1])) {
      return Status::InvalidInput;
    }
    // The joint's plant takes force set-points only: valve currents need the pistons held.
    if (!locked()) return Status::InvalidInput;
  } else if (!std::isfinite(command.force[0]) || !std::isfinite(command.force[1])) {
    return Status::InvalidInput;
  }
  if (locked()) return stepLocked(command);
  CommandFrame applied = command;
  if (safe_) applied.force = {0.0, 0.0};
  const Status s = simulator_.stepControlPeriod(applied);
  return s == Status::Saturated ? Status::Ok : s;
}

Status SimulatedRig::stepLocked(const CommandFrame& command) noexcept {
  const bool current = command.mode == CommandMode::ValveCurrent && !safe_;
  Actuator* actuators[2] = {&*locked1_, &*locked2_};
  const int steps = simulator_.config().plantStepsPerControl();
  const double limit = valveCurrentLimit();
  std::array<ActuatorOutput, 2> outputs{};
  for (std::size_t i = 0; i < 2; ++i) {
    Actuator& a = *actuators[i];
    ActuatorInput input;
    input.pistonVelocity = 0.0;
    if (current) {
      a.setForceLoop(ForceLoop::OpenLoop);
      // Absolute current, clamped at the rig whatever the caller clamped; the trim is bypassed.
      const double clamped = std::clamp(command.valveCurrent[i], -limit, limit);
      input.currentCommand = clamped - a.config().controller.currentOffset;
    } else {
      a.setForceLoop(simulator_.config().forceLoop);
      input.forceCommand = safe_ ? 0.0 : command.force[i];
    }
    for (int k = 0; k < steps; ++k) {
      const Status s = a.step(input, &outputs[i]);
      if (s == Status::InvalidInput || s == Status::Error) return s;
    }
  }
  ++lockedTicks_;
  lockedFrame_.sequence = sequenceOffset_ + lockedTicks_;
  lockedFrame_.time =
      timeOffset_ + static_cast<double>(lockedTicks_) * simulator_.config().controlPeriod;
  for (std::size_t i = 0; i < 2; ++i) {
    lockedFrame_.lvdt[i] = outputs[i].measuredLength;
    lockedFrame_.force[i] = outputs[i].measuredForce;
    lockedFrame_.lvdtVelocity[i] = outputs[i].relativeVelocity;
    lockedFrame_.valveCurrent[i] = outputs[i].valveCurrent;
  }
  applySensorErrors(simulator_.config().effects.sensorErrors, &lockedFrame_);
  return Status::Ok;
}

Status SimulatedRig::lockPistons(const PistonLock& lock, std::string* error) {
  const bool wanted = lock.locked[0] || lock.locked[1];
  if (wanted == locked()) {
    lock_ = lock;
    return Status::Ok;
  }
  if (wanted) {
    // The fixture holds the pistons where they are: the actuators go on from their present
    // state with the piston still (the arm of the joint cannot move with one piston held).
    const SensorFrame now = simulator_.sensors();
    lockedAngle_ = simulator_.signals().angle;
    sequenceOffset_ += now.sequence;
    timeOffset_ += now.time;
    lockedTicks_ = 0;
    locked1_.emplace(simulator_.actuator(0));
    locked2_.emplace(simulator_.actuator(1));
    lockedFrame_ = now;
    lockedFrame_.sequence = sequenceOffset_;
    lockedFrame_.time = timeOffset_;
    lock_ = lock;
    return Status::Ok;
  }
  // Released: the joint starts again at rest at the locked angle, frames go on counting.
  sequenceOffset_ += lockedTicks_;
  timeOffset_ = lockedFrame_.time;
  simulator_.reset(lockedAngle_);
  locked1_.reset();
  locked2_.reset();
  lock_ = lock;
  (void)error;
  return Status::Ok;
}

Status SimulatedRig::arm() {
  armed_ = true;
  safe_ = false;
  return Status::Ok;
}

Status SimulatedRig::disarm() noexcept {
  armed_ = false;
  return Status::Ok;
}

void SimulatedRig::safeState() noexcept { safe_ = true; }

void SimulatedRig::reset(double angle) noexcept {
  simulator_.reset(angle);
  safe_ = false;
  lock_ = PistonLock{};
  locked1_.reset();
  locked2_.reset();
  sequenceOffset_ = 0;
  timeOffset_ = 0.0;
  lockedTicks_ = 0;
}

}  // namespace rigbench::sim

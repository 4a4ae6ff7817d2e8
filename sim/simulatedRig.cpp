#include "sim/simulatedRig.h"

#include <cmath>

namespace rigbench::sim {

SimulatedRig::SimulatedRig(const JointSimulatorConfig& config, double initialAngle)
    : simulator_(config) {
  simulator_.reset(initialAngle);
}

Status SimulatedRig::read(SensorFrame* out) noexcept {
  if (out == nullptr) return Status::InvalidInput;
  *out = simulator_.sensors();
  return Status::Ok;
}

Status SimulatedRig::write(const CommandFrame& command) noexcept {
  if (!armed_) return Status::Error;
  if (!std::isfinite(command.force[0]) || !std::isfinite(command.force[1])) {
    return Status::InvalidInput;
  }
  CommandFrame applied = command;
  if (safe_) applied.force = {0.0, 0.0};
  const Status s = simulator_.stepControlPeriod(applied);
  return s == Status::Saturated ? Status::Ok : s;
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
}

}  // namespace rigbench::sim

#include "sim/unmodelledEffects.h"

#include <algorithm>
#include <cmath>

namespace rigbench::sim {

double supplyPressureRatio(const SupplyPressureDropConfig& config, double supplyPressure,
                           double flow) noexcept {
  if (!config.enabled) return 1.0;
  const double ratio = 1.0 - config.resistance * std::abs(flow) / supplyPressure;
  return std::clamp(ratio, config.minimumRatio, 1.0);
}

double mountDeflection(const MountComplianceConfig& config, double force) noexcept {
  if (!config.enabled || force == 0.0) return 0.0;
  const double k0 = force > 0.0 ? config.pushStiffness : config.pullStiffness;
  const double h = config.hardeningForce;
  // Integral of dF / k(F) with k(F) = k0 (1 + |F| / h): logarithmic, stiffening with load.
  return std::copysign((h / k0) * std::log1p(std::abs(force) / h), force);
}

double pistonFriction(const PistonFrictionConfig& config, double velocity,
                      double pressureRatio) noexcept {
  if (!config.enabled) return 0.0;
  const double kinetic = config.kinetic * std::pow(pressureRatio, config.pressureExponent);
  const double stiction = velocity >= 0.0 ? config.stictionPush : -config.stictionPull;
  const double s = velocity / config.stribeckVelocity;
  const double level = kinetic + (stiction - kinetic) * std::exp(-s * s);
  return std::tanh(velocity / config.smoothingVelocity) * level;
}

void applySensorErrors(const SensorErrorConfig& config, SensorFrame* frame) noexcept {
  if (!config.enabled || frame == nullptr) return;
  for (std::size_t i = 0; i < 2; ++i) {
    frame->lvdt[i] = config.lvdtGain[i] * frame->lvdt[i] + config.lvdtOffset[i];
    frame->force[i] = config.forceGain[i] * frame->force[i] + config.forceOffset[i];
    frame->lvdtVelocity[i] = config.lvdtGain[i] * frame->lvdtVelocity[i];
  }
}

void CommandDelay::configure(int steps) noexcept { steps_ = std::clamp(steps, 0, kMaxDelaySteps); }

void CommandDelay::reset(const std::array<double, 2>& initial) noexcept {
  line_.fill(initial);
  head_ = 0;
}

std::array<double, 2> CommandDelay::push(const std::array<double, 2>& command) noexcept {
  if (steps_ == 0) return command;
  const int size = steps_ + 1;
  line_[static_cast<std::size_t>(head_)] = command;
  const int tail = (head_ + 1) % size;
  head_ = tail;
  return line_[static_cast<std::size_t>(tail)];
}

}  // namespace rigbench::sim

#pragma once
/// @file unmodelledEffects.h
/// The switchable unmodelled effects of the joint (issue 3; docs/model.md section 5, "Unmodelled
/// effects"): the pieces that are functions of the state. Backlash and the structural resonance
/// are part of the shaft dynamics in jointSimulator.cpp. Every function here is real-time safe.

#include <array>

#include "core/control/rigFrames.h"
#include "sim/jointConfig.h"

namespace rigbench::sim {

/// Ratio P_eff / P_s of the supply pressure under the total flow `flow` (m^3/s, >= 0).
/// @return 1 when the effect is off. @note real-time safe.
double supplyPressureRatio(const SupplyPressureDropConfig& config, double supplyPressure,
                           double flow) noexcept;

/// Deflection (m, > 0 under push) of an actuator's mount under its load force `force` (N).
/// @return 0 when the effect is off. @note real-time safe.
double mountDeflection(const MountComplianceConfig& config, double force) noexcept;

/// Extra piston friction (N, opposing `velocity`, m/s) at supply-pressure ratio `pressureRatio`.
/// @return 0 when the effect is off. @note real-time safe.
double pistonFriction(const PistonFrictionConfig& config, double velocity,
                      double pressureRatio) noexcept;

/// Applies offset and gain errors to the LVDT and load-cell channels of `frame` in place
/// (nothing when off). @note real-time safe.
void applySensorErrors(const SensorErrorConfig& config, SensorFrame* frame) noexcept;

/// A fixed-capacity FIFO delaying the force commands by a whole number of plant steps.
class CommandDelay {
 public:
  /// @param steps delay in plant steps, clamped to [0, kMaxDelaySteps].
  void configure(int steps) noexcept;
  /// Fills the line with `initial` (the command in force before the first push).
  void reset(const std::array<double, 2>& initial) noexcept;
  /// Pushes this step's command and returns the one of `steps` steps ago. @note real-time safe.
  std::array<double, 2> push(const std::array<double, 2>& command) noexcept;
  int steps() const { return steps_; }

 private:
  std::array<std::array<double, 2>, kMaxDelaySteps + 1> line_{};
  int steps_ = 0;
  int head_ = 0;
};

}  // namespace rigbench::sim

#pragma once
/// @file directCommand.h
/// A run that drives the actuators directly instead of through the joint control law: force
/// set-points or valve currents (CommandMode) held on each actuator, with a staircase of levels
/// and a PRBS on one of them. The procedures of the actuator identification (PRBS on the valve
/// current, piston locked) and of the sensor calibration (locked-piston force levels, valve
/// current steps about the trim) are such runs. The joint control law still runs on every frame
/// (the angle, velocity and tracking the supervisor checks), but its command is replaced; the
/// supervisor stays armed on everything (stroke, forces, currents, frozen sensors, watchdog).
/// docs/runtime.md "Direct command runs".

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/control/rigFrames.h"
#include "core/trajectory/prbs.h"

namespace rigbench::hw {

/// Most staircase levels a direct command may have.
inline constexpr std::size_t kMaxDirectLevels = 1000;

/// The command as a value (part of hw::Experiment, stored with the run).
/// u(t) on actuator `actuator` = hold[actuator] + level(t) + prbs(t); the other holds its hold.
/// level(t) = levels[min(floor(t / levelHoldS), n - 1)] (0 without levels); prbs(t) = +-
/// prbsAmplitude from prbsStartS for prbsDuration (one bit every prbsBitPeriod, an LFSR of
/// prbsRegister bits, prbsSeed), 0 outside. Every value is clamped to +-limit (the controller's
/// clamp; the rig clamps again to its own limit). Units: A in ValveCurrent mode, N in Force mode.
struct DirectCommand {
  bool enabled = false;  ///< false: the joint control law's command (every ordinary run)
  CommandMode mode = CommandMode::ValveCurrent;
  std::array<double, 2> hold{};  ///< [A | N] held on each actuator
  int actuator = 0;              ///< 0 or 1: the actuator the levels and the PRBS act on
  std::vector<double> levels;    ///< [A | N] added in turn, at most kMaxDirectLevels
  double levelHoldS = 0.3;       ///< [s] > 0, each level
  double prbsAmplitude = 0.0;    ///< [A | N] >= 0 (0: no PRBS)
  double prbsStartS = 0.0;       ///< [s] >= 0
  double prbsDuration = 1.0;     ///< [s] > 0
  double prbsBitPeriod = 1e-3;   ///< [s] > 0 (at least one loop period to be seen)
  int prbsRegister = 12;         ///< [2, 20]
  std::uint32_t prbsSeed = 1;    ///< its low prbsRegister bits not all 0
  double limit = 0.1;            ///< [A | N] > 0: |u| clamp

  /// [s] When the last level or the PRBS ends.
  double duration() const;
  /// @return false, with every broken rule (field, value, rule) in `error`.
  bool isValid(std::string* error) const;
};

/// The command evaluated on the control thread. Built at arm time (allocates).
class DirectCommandSource {
 public:
  /// @throws std::invalid_argument for an invalid (enabled) command, with its message.
  explicit DirectCommandSource(const DirectCommand& command);
  /// The frame at run time `t` [s]: mode, the two values clamped (the other field zero).
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  void command(double t, CommandFrame* out) const noexcept;
  const DirectCommand& spec() const { return spec_; }

 private:
  DirectCommand spec_;
  std::unique_ptr<Prbs> prbs_;
};

}  // namespace rigbench::hw

#pragma once
/// @file rigFrames.h
/// The frames exchanged with a rig once per control tick: what the sensors read and what the
/// controller commands. Plain values, copied across threads.

#include <array>
#include <cstdint>
#include <limits>

namespace rigbench {

constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

/// One reading of the rig's sensors. SI units. Index 0 is actuator 1, index 1 actuator 2.
struct SensorFrame {
  std::uint64_t sequence = 0;     ///< tick counter of the backend
  double time = 0.0;              ///< [s] since the run started
  std::array<double, 2> lvdt{};   ///< piston displacement [m]
  std::array<double, 2> force{};  ///< load-cell force [N], positive pushing
  /// Analog derivative of the LVDT signal [m/s]; NaN when the backend has none (then the
  /// velocity estimator differentiates the LVDT digitally).
  std::array<double, 2> lvdtVelocity{kNotMeasured, kNotMeasured};
  std::array<double, 2> valveCurrent{kNotMeasured, kNotMeasured};  ///< [A], when measured
};

/// What a command frame drives (docs/rig-link.md "Command modes").
enum class CommandMode : std::uint8_t {
  /// Force set-points for the two analog force loops (every joint run).
  Force = 0,
  /// Valve currents written directly to the valve drivers, the analog force loops and their
  /// trim bypassed (actuator identification and sensor calibration, piston locked). Only on a
  /// backend whose RigInterface::valveCurrentLimit() is above zero.
  ValveCurrent = 1,
};

/// "force", "valve_current" (never allocates).
constexpr const char* toString(CommandMode mode) {
  return mode == CommandMode::ValveCurrent ? "valve_current" : "force";
}

/// One command to the rig: force set-points for the two analog force loops [N], or, in
/// ValveCurrent mode, the two valve currents [A] (absolute: the trim current included).
struct CommandFrame {
  std::uint64_t sequence = 0;
  std::array<double, 2> force{};  ///< [N] Force mode
  CommandMode mode = CommandMode::Force;
  std::array<double, 2> valveCurrent{};  ///< [A] ValveCurrent mode
};

}  // namespace rigbench

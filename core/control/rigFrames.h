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

/// One command to the rig: force set-points for the two analog force loops [N].
struct CommandFrame {
  std::uint64_t sequence = 0;
  std::array<double, 2> force{};
};

}  // namespace rigbench

#pragma once
/// @file controlTick.h
/// One tick of the control thread: read -> control law -> supervisor -> write -> telemetry.

#include <cstdint>
#include <limits>

#include "core/control/jointControlLaw.h"
#include "core/control/rigInterface.h"
#include "hw/directCommand.h"
#include "hw/safetySupervisor.h"
#include "hw/startRamp.h"
#include "hw/telemetry.h"

namespace rigbench::hw {

/// The work of one period, without the timing (ControlLoop owns the clock). Holds references to
/// objects that must outlive it. Not copyable.
class ControlTick {
 public:
  ControlTick(JointControlLaw& law, SafetySupervisor& supervisor, RigInterface& rig,
              Telemetry& telemetry) noexcept
      : law_(law), supervisor_(supervisor), rig_(rig), telemetry_(telemetry) {}
  ControlTick(const ControlTick&) = delete;
  ControlTick& operator=(const ControlTick&) = delete;

  /// Starts a run at loop time `now` [s]: the supervisor's history restarts, and the control law
  /// is reset at the first fresh frame. At that frame the measured angle must lie within
  /// `startTolerance` [rad] of the trajectory's start (inf: no check); otherwise step() commands
  /// nothing, puts the rig in its safe state and startRefused() becomes true. With a `ramp` (the
  /// law's trajectory) such an arm is not refused: the ramp begins at the measured angle, the law
  /// restarts on it and the tick goes on.
  /// @note real-time safe.
  void begin(double now, double startTolerance = std::numeric_limits<double>::infinity(),
             StartRamp* ramp = nullptr) noexcept;

  /// One tick. Reads a frame; without a fresh one, only the watchdog (and emergency stop) are
  /// checked and nothing is written. Otherwise the control law runs on the frame with its time
  /// replaced by `runTime` (the trajectory's clock), the supervisor checks frame and output, and
  /// only if it does not trip is the command written and the sample published. A refused write
  /// trips with BackendFailure.
  /// @param runTime [s] trajectory time (stops while paused); @param now [s] loop time for the
  /// watchdog; @param tick index; @param paused recorded in the telemetry.
  /// @return the latched trip (tripped() false on a good tick).
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  Trip step(double runTime, double now, std::uint64_t tick, bool paused) noexcept;

  /// Replaces the control law's command by `source` (at the trajectory's run time) from the next
  /// tick on, or gives it back (nullptr). The law still runs on every frame (angle, velocity,
  /// tracking for the supervisor); the supervisor checks the replaced command. The source must
  /// outlive its use. Call between runs. @note real-time safe.
  void setDirectCommand(const DirectCommandSource* source) noexcept { direct_ = source; }

  /// [s] The wake-up latency of the coming tick, published with its sample (NaN: not measured).
  /// @note real-time safe.
  void setWakeLatency(double seconds) noexcept { wakeLatency_ = seconds; }

  /// Ticks of this run without a fresh frame.
  std::uint64_t staleFrames() const noexcept { return stale_; }
  /// True once the first fresh frame found the arm away from the trajectory's start.
  bool startRefused() const noexcept { return startRefused_; }
  /// [rad] The measured angle and the trajectory's start at the first fresh frame (NaN before).
  double startAngle() const noexcept { return startAngle_; }
  double startTarget() const noexcept { return startTarget_; }

 private:
  JointControlLaw& law_;
  SafetySupervisor& supervisor_;
  RigInterface& rig_;
  Telemetry& telemetry_;
  SensorFrame frame_;
  JointControlOutput output_;
  bool first_ = true;
  std::uint64_t stale_ = 0;
  double wakeLatency_ = std::numeric_limits<double>::quiet_NaN();
  double startTolerance_ = std::numeric_limits<double>::infinity();
  bool startRefused_ = false;
  StartRamp* ramp_ = nullptr;
  const DirectCommandSource* direct_ = nullptr;
  double startAngle_ = std::numeric_limits<double>::quiet_NaN();
  double startTarget_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace rigbench::hw

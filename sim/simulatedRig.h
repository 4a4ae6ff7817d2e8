#pragma once
/// @file simulatedRig.h
/// The simulator as a rig backend (core's RigInterface), lockstep: each write() advances one
/// control period of the JointSimulator with the written force set-points held (sample and
/// hold); read() returns the sensor frame sampled at the end of the last period.
///
/// With pistons locked (lockPistons(): the simulated locked-piston fixture) the arm is held where
/// it is and both actuators run on their own models with the piston still (sim::Actuator,
/// pistonVelocity 0, the joint's actuator state at the moment of locking), so the rig can also
/// be driven in CommandMode::ValveCurrent (the analog loop bypassed: open loop, the trim
/// bypassed). Releasing the lock restarts the joint at rest at the locked angle. The sensor
/// errors of effects.sensor_errors apply in both states. docs/rig-link.md "Command modes".

#include <array>
#include <optional>
#include <string>

#include "core/control/rigInterface.h"
#include "sim/actuator.h"
#include "sim/jointSimulator.h"

namespace rigbench::sim {

class SimulatedRig final : public RigInterface {
 public:
  /// @param initialAngle arm angle at rest at t = 0 (rad).
  /// @throws std::invalid_argument for an invalid configuration (JointSimulator).
  explicit SimulatedRig(const JointSimulatorConfig& config, double initialAngle = 0.0);

  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  Status read(SensorFrame* out) noexcept override;
  /// Advances one control period with `command` held. Error when not armed, InvalidInput for a
  /// non-finite value of the mode or ValveCurrent without a locked piston (nothing advanced);
  /// valve currents are clamped to +-valveCurrentLimit(); Saturated is reported as Ok (the valve
  /// clipping is a property of the plant, visible in the valve currents).
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  Status write(const CommandFrame& command) noexcept override;
  /// Arms the rig (always succeeds).
  Status arm() override;
  Status disarm() noexcept override;
  /// Zero force set-points from now on (the force loops hold zero force, also after a
  /// ValveCurrent command); the plant keeps running on writes. @note real-time safe.
  void safeState() noexcept override;
  const char* name() const override { return "sim"; }
  bool lockstep() const override { return true; }
  /// The valves' saturation (actuator currentLimit).
  double valveCurrentLimit() const noexcept override;
  std::string valveCurrentMissing() const override { return ""; }
  /// Locks (or releases) the pistons where they are; see the file comment. Setup code.
  Status lockPistons(const PistonLock& lock, std::string* error) override;
  PistonLock pistonLock() const noexcept override { return lock_; }

  /// Back to rest at `angle` (rad), t = 0, pistons released; stays armed or disarmed as it was.
  void reset(double angle = 0.0) noexcept;
  bool armed() const { return armed_; }
  bool inSafeState() const { return safe_; }
  bool locked() const { return lock_.locked[0] || lock_.locked[1]; }
  const JointSimulator& simulator() const { return simulator_; }
  /// The actuator models running while locked (empty when not locked).
  const std::optional<Actuator>& lockedActuator(int index) const {
    return index == 0 ? locked1_ : locked2_;
  }

 private:
  Status stepLocked(const CommandFrame& command) noexcept;

  JointSimulator simulator_;
  bool armed_ = false;
  bool safe_ = false;
  PistonLock lock_;
  std::optional<Actuator> locked1_, locked2_;
  double lockedAngle_ = 0.0;
  // Frames continue their sequence and time across a lock and its release.
  std::uint64_t sequenceOffset_ = 0;
  double timeOffset_ = 0.0;
  std::uint64_t lockedTicks_ = 0;
  SensorFrame lockedFrame_;
};

}  // namespace rigbench::sim

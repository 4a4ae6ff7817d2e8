#pragma once
/// @file simulatedRig.h
/// The simulator as a rig backend (core's RigInterface), lockstep: each write() advances one
/// control period of the JointSimulator with the written force set-points held (sample and
/// hold); read() returns the sensor frame sampled at the end of the last period.

#include "core/control/rigInterface.h"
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
  /// non-finite force (nothing advanced); Saturated is reported as Ok (the valve clipping is a
  /// property of the plant, visible in the valve currents).
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  Status write(const CommandFrame& command) noexcept override;
  /// Arms the rig (always succeeds).
  Status arm() override;
  Status disarm() noexcept override;
  /// Zero force set-points from now on (the force loops hold zero force); the plant keeps
  /// running on writes. @note real-time safe.
  void safeState() noexcept override;
  const char* name() const override { return "sim"; }
  bool lockstep() const override { return true; }

  /// Back to rest at `angle` (rad), t = 0; stays armed or disarmed as it was.
  void reset(double angle = 0.0) noexcept;
  bool armed() const { return armed_; }
  bool inSafeState() const { return safe_; }
  const JointSimulator& simulator() const { return simulator_; }

 private:
  JointSimulator simulator_;
  bool armed_ = false;
  bool safe_ = false;
};

}  // namespace rigbench::sim

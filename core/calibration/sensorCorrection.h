#pragma once
/// @file sensorCorrection.h
/// A sensor calibration applied to a run (thesis chapter 2, "Sensor Calibration and Dynamics";
/// docs/calibration.md "Applying a sensor calibration"): the readings of each actuator's LVDT and
/// load cell corrected by the calibrated gain and offsets before the controller and the
/// supervisor see them, as a rig backend wrapped around the real one (CorrectedRig), so that the
/// run, the recording and every backend go through the one read path.
///
/// An LVDT reads r = gain * length + offset (identification::LvdtCalibration), so the corrected
/// length is (r - offset) / gain and the analog LVDT velocity v / gain; a load cell reads
/// F + forceOffset, so the corrected force is the reading - forceOffset.

#include <array>
#include <memory>
#include <string>

#include "core/control/rigInterface.h"

namespace rigbench {

/// The correction of both actuators' readings (index 0 actuator 1). The default corrects nothing.
struct SensorCorrection {
  std::array<double, 2> lvdtGain{1.0, 1.0};     ///< reading per true m, in [0.5, 2]
  std::array<double, 2> lvdtOffset{0.0, 0.0};   ///< [m] the reading at length 0, |.| <= 0.05
  std::array<double, 2> forceOffset{0.0, 0.0};  ///< [N] the reading at zero load, |.| <= 200

  /// Every field finite and in its range (an LVDT gain outside [0.5, 2] is a frozen or mis-wired
  /// sensor, not a calibration). @return false with the field, value and rule in `error`.
  bool isValid(std::string* error) const;
  /// True when it changes no reading.
  bool identity() const;
  /// Corrects `frame` in place; a NaN reading stays NaN (not measured).
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  void apply(SensorFrame* frame) const noexcept;
};

/// A rig backend whose readings are corrected (SensorCorrection::apply); everything else is the
/// wrapped backend's (commands, arming, the piston lock, the valve-current limit, its name).
class CorrectedRig final : public RigInterface {
 public:
  /// `rig` must outlive this object.
  /// @throws std::invalid_argument for an invalid correction (its message).
  CorrectedRig(RigInterface& rig, const SensorCorrection& correction);
  /// The same, owning `rig` (not null).
  CorrectedRig(std::unique_ptr<RigInterface> rig, const SensorCorrection& correction);

  /// The wrapped backend's frame, corrected. @note real-time safe: no allocation, no locks.
  Status read(SensorFrame* out) noexcept override;
  /// @note real-time safe: the wrapped backend's write.
  Status write(const CommandFrame& command) noexcept override { return rig_.write(command); }
  Status arm() override { return rig_.arm(); }
  Status disarm() noexcept override { return rig_.disarm(); }
  /// @note real-time safe: the wrapped backend's safe state.
  void safeState() noexcept override { rig_.safeState(); }
  double valveCurrentLimit() const noexcept override { return rig_.valveCurrentLimit(); }
  std::string valveCurrentMissing() const override { return rig_.valveCurrentMissing(); }
  Status lockPistons(const PistonLock& lock, std::string* error) override {
    return rig_.lockPistons(lock, error);
  }
  PistonLock pistonLock() const noexcept override { return rig_.pistonLock(); }
  const char* name() const override { return rig_.name(); }
  bool lockstep() const override { return rig_.lockstep(); }

  RigInterface& wrapped() { return rig_; }
  const RigInterface& wrapped() const { return rig_; }
  const SensorCorrection& correction() const { return correction_; }

 private:
  std::unique_ptr<RigInterface> owned_;
  RigInterface& rig_;
  SensorCorrection correction_;
};

}  // namespace rigbench

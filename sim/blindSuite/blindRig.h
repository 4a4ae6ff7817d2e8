#pragma once
/// @file blindRig.h
/// The blind suite's "rig": the simulated joint (sim::JointSimulator, with whatever simulator
/// effects its configuration switches on) inside a sensor and command chain of the suite's own,
/// so that the runs carry effects in forms other than the simulator's equations. The chain:
/// - sensors: the plant's exact LVDT and load-cell readings get the rig's noise (white or AR(1)
///   coloured, at a level that need not be the simulator's), offset/gain errors applied before the
///   12-bit quantisation, a slowly drifting load-cell offset, then the quantisation;
/// - commands: a fractional transport delay by linear interpolation of the control-rate commands
///   (the simulator rounds its delay to whole plant steps), a dead band of the force commands, a
///   time-varying force-loop gain, the drifting load-cell offset (the analog force loop regulates
///   the drifted reading, so the true force is the command minus the drift), and a disturbance
///   torque of an unbalanced arm (tau = A sin(gamma + phase)) mapped to the actuators.
/// The controller sees and the log records the chain's sensor frame and the controller's own
/// commands (what a rig's logger writes). Setup code: allocates, may throw.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/control/jointControlLaw.h"
#include "core/trajectory/trajectory.h"
#include "sim/jointConfig.h"
#include "sim/replay.h"

namespace rigbench::diagnosis {

struct BlindRigChain {
  // Sensors.
  double lvdtNoise = 2e-6;          ///< m, marginal standard deviation of the LVDT noise, >= 0
  double lvdtNoisePole = 0.0;       ///< AR(1) pole of the LVDT noise in [0, 0.95]; 0: white
  double forceNoise = 0.0;          ///< N, standard deviation of the load-cell noise, >= 0
  double lvdtResolution = 1.78e-5;  ///< m, quantisation step (12-bit LVDT), >= 0
  double forceResolution = 0.37;    ///< N, quantisation step (12-bit force A/D), >= 0
  std::array<double, 2> lvdtOffset{0.0, 0.0};      ///< m
  std::array<double, 2> lvdtGain{1.0, 1.0};        ///< > 0
  std::array<double, 2> forceOffset{0.0, 0.0};     ///< N
  std::array<double, 2> forceGain{1.0, 1.0};       ///< > 0
  std::array<double, 2> forceDriftRate{0.0, 0.0};  ///< N/s, load-cell offset drift
  double forceDriftWalk = 0.0;  ///< N/sqrt(s), random-walk part of the drift, >= 0
  // Commands.
  double commandDelay = 0.0;         ///< s, in [0, 0.05]; fractional, linearly interpolated
  double deadBand = 0.0;             ///< N, >= 0: |F| below it gives 0, above it |F| - deadBand
  double gainRippleAmplitude = 0.0;  ///< in [0, 0.9]: force gain 1 + a sin(2 pi f t + phase)
  double gainRippleHz = 0.0;         ///< Hz, >= 0
  double gainRipplePhase = 0.0;      ///< rad
  double gravityTorque = 0.0;        ///< N m: disturbance A sin(gamma + gravityPhase) on the arm
  double gravityPhase = 0.0;         ///< rad
  std::uint64_t seed = 1;            ///< noise and drift generator seed

  /// @return false with the field, value and rule in `error`.
  bool isValid(std::string* error) const;
};

/// The plant configuration runBlindRig() simulates: `plant` with the simulator's own sensor noise
/// and quantisation switched off (the chain adds them), except a simulator LVDT-noise effect.
sim::JointSimulatorConfig chainedPlant(const sim::JointSimulatorConfig& plant);

/// Closed-loop run of `law` on `trajectory` through the chain, `samples` control periods from rest
/// at `initialAngle` (rad). Channels as sim::runClosedLoop (the physical-truth channels are the
/// plant's).
/// @throws std::invalid_argument for an invalid plant, law or chain.
sim::RigLogSamples runBlindRig(const sim::JointSimulatorConfig& plant, const BlindRigChain& chain,
                               const JointControlLawConfig& law, const Trajectory& trajectory,
                               std::size_t samples, double initialAngle);

}  // namespace rigbench::diagnosis

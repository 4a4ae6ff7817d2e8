#pragma once
/// @file simulatedRecording.h
/// A rig log made by the simulator, as the rig's logger would write it (rig-log CSV v1 columns
/// and the documented replay metadata keys): test and benchmark data for the diagnosis, where
/// the truth (the simulator's configuration) is known. Setup code.

#include <memory>
#include <string>

#include "core/control/jointControlLaw.h"
#include "core/trajectory/trajectory.h"
#include "db/rigLogCsv.h"
#include "sim/jointConfig.h"

namespace rigbench::diagnosis {

/// Runs `law` on `trajectory` in closed loop with `config` for `seconds` from rest at
/// `initialAngle` and returns the log: t, gamma_des, gamma_des_dot, gamma_des_ddot, f1_cmd,
/// f2_cmd, lvdt1, lvdt2, fs1, fs2, gamma, tau_cmd, i1, i2, contact, with the metadata controller,
/// gains, allocation, preload_n, nonlinear_fa_n, feedforward, inertia_estimate, kinematics,
/// force_loop and `excitation` (the trajectory's kind, free text).
/// @throws std::invalid_argument for invalid configurations or seconds <= 0.
db::RigLog simulatedRigLog(const sim::JointSimulatorConfig& config,
                           const JointControlLawConfig& law, const Trajectory& trajectory,
                           double seconds, double initialAngle, const std::string& excitation);

/// Excitations for test runs, all within the joint's range (0.05..0.55 rad): "standard" (the
/// standard trajectory), "step" (0.2 -> 0.4 rad at 0.5 s), "sine" (0.3 + 0.1 sin, 1.5 Hz),
/// "chirp" (0.3 + 0.08 sin, 0.5 -> 6 Hz), "prbs" (0.3 +- 0.08, 0.15 s bits), "reversals"
/// (0.3 + 0.2 sin, 0.25 Hz). `seconds` is the trajectory's duration.
/// @throws std::invalid_argument for another kind.
std::unique_ptr<Trajectory> excitationTrajectory(const std::string& kind, double seconds,
                                                 unsigned seed = 1);

}  // namespace rigbench::diagnosis

#pragma once
/// @file jointExperiments.h
/// The chapter-5 joint experiments on the simulated joint, one function per reproduction target
/// J1-J11 of targets.md. Standard conditions (targets.md): 1 kHz control, lead-lag force loops,
/// minimum 2-norm allocation, I = I^ = 0.71, acceleration feedforward on, the standard trajectory
/// (core/trajectory/standardTrajectory.h). Each returns the TargetResult of actuatorExperiments.h
/// and the runs behind it (desired vs actual angle, forces) for plots. docs/model.md section 5
/// defines every measurement. Setup code: allocates, may throw std::invalid_argument for an invalid
/// configuration; not real-time safe.

#include <string>
#include <vector>

#include "core/control/jointControlLaw.h"
#include "sim/actuatorExperiments.h"
#include "sim/jointConfig.h"
#include "sim/replay.h"

namespace rigbench::sim {

/// One labelled run of an experiment.
struct JointRun {
  std::string label;  ///< e.g. "pd", "hinf, I^ = 0.36"
  RigLogSamples samples;
};

/// A joint target with its evidence.
struct JointExperiment {
  TargetResult target;
  std::vector<JointRun> runs;
};

/// The controller of the standard conditions: `kind` with inertia estimate `inertiaEstimate`
/// (kg m^2) and feedforward on or off, minimum 2-norm allocation, the joint's geometry.
JointControlLawConfig standardControlLaw(const JointSimulatorConfig& config, ControllerKind kind,
                                         double inertiaEstimate = 0.71, bool feedforward = true);

/// Overshoot of the force regulation of J10: the regulator starts at detection from the beam
/// force `atDetection` (N) and steps to `setPoint` (N); like any step response (A12), its overshoot
/// is the excursion past the set-point, in the direction of the step, over the step's size:
/// (peak - setPoint) / step for a step up, (setPoint - lowest) / |step| for a step down (the
/// force at detection already above the set-point), with |step| taken as at least 1 N. `peak` and
/// `lowest` are the beam force's extremes from detection on. Never throws.
struct RegulationOvershoot {
  double step = 0.0;       ///< N, setPoint - atDetection
  double overshoot = 0.0;  ///< fraction of the step, >= 0
};
RegulationOvershoot regulationOvershoot(double atDetection, double peak, double lowest,
                                        double setPoint) noexcept;

/// RMS of gamma_des - gamma (rad, gamma as computed from the sensors) over a run.
double rmsTrackingError(const RigLogSamples& run);

/// The standard trajectory run under `law` for `duration` s (from rest at 0 rad).
RigLogSamples runStandardTrajectory(const JointSimulatorConfig& config,
                                    const JointControlLawConfig& law, double duration = 2.5);

JointExperiment targetJ1(const JointSimulatorConfig& config);   ///< PD < H-inf, PD < PID (RMS)
JointExperiment targetJ2(const JointSimulatorConfig& config);   ///< infinity-norm allocation
JointExperiment targetJ3(const JointSimulatorConfig& config);   ///< 50 N pre-load keeps its sign
JointExperiment targetJ4(const JointSimulatorConfig& config);   ///< PD with I^ = 0.36
JointExperiment targetJ5(const JointSimulatorConfig& config);   ///< I^ = 0.36: H-inf < PID
JointExperiment targetJ6(const JointSimulatorConfig& config);   ///< PID, I^ = 0.2, no feedforward
JointExperiment targetJ7(const JointSimulatorConfig& config);   ///< feedforward off
JointExperiment targetJ8(const JointSimulatorConfig& config);   ///< variable bandwidth, Fa 200 N
JointExperiment targetJ9(const JointSimulatorConfig& config);   ///< contact, PD and H-inf
JointExperiment targetJ10(const JointSimulatorConfig& config);  ///< force regulation on contact
JointExperiment targetJ11(const JointSimulatorConfig& config);  ///< PD frequency response

/// Runs J1-J11 in order.
std::vector<JointExperiment> runJointTargets(const JointSimulatorConfig& config);

}  // namespace rigbench::sim

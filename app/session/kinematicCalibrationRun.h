#pragma once
/// @file kinematicCalibrationRun.h
/// The autonomous kinematic calibration as a recorded run (thesis section 3.3.2): the pose
/// procedure (core/calibration/posePlan.h) runs as a via-point experiment on a rig backend
/// through ExperimentSession (supervised, recorded), the dwell averages of the measured lengths
/// LVDT_i - F_s,i / k_s,i are read back from the recorded run, and the kinematic parameters are
/// fitted (core/calibration/kinematicCalibration.h). docs/calibration.md.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "app/session/calibrationInUse.h"
#include "app/session/experimentSession.h"
#include "app/session/rigBackends.h"
#include "core/calibration/kinematicCalibration.h"
#include "core/calibration/posePlan.h"
#include "core/control/rigInterface.h"
#include "hw/experiment.h"

namespace rigbench::app {

/// What to run and how to fit.
struct KinematicCalibrationRunOptions {
  /// sampleRateHz is taken from the experiment's loop rate and startAngle from the rig (its first
  /// sensor frame through the geometry in use).
  PoseProcedureSettings procedure;
  KinematicCalibrationSettings fit;
  SessionOptions session;  ///< databasePath must be set: the fit reads the recorded run
  /// Called, from the thread running the procedure, with the session just before its run starts
  /// and with nullptr once it ended (before it is destroyed): another thread may abort() or
  /// emergencyStop() it in between (a wizard's Cancel, the emergency stop). Optional.
  std::function<void(ExperimentSession*)> sessionControl;
};

/// One calibration run and its fit.
struct KinematicCalibrationRun {
  SessionResult session;
  PosePlan plan;
  DwellAverages dwells;
  KinematicCalibrationResult fit;
};

/// Standard deviation of a dwell-averaged length from the sensor's resolution q and its white
/// noise sigma over n samples: sqrt(sigma^2 / n + q^2 / 12), m. The quantisation term does not
/// average out when the noise is below one count (the error of the mean stays within +-q/2).
double averagedLengthNoise(double resolution, double noiseStd, int samples);

/// The experiment of the procedure: `base` (controller with the geometry in use, loop rate,
/// limits, backend) with its trajectory replaced by the plan's via points and its duration by the
/// plan's plus base.checks.settleMargin.
hw::Experiment kinematicCalibrationExperiment(const hw::Experiment& base, const PosePlan& plan);

/// The rig a kinematic calibration runs on, built as every run's is (`rigbench-cli run`, the
/// workbench): backend `name` from `backend`, with the sensor calibrations in use on `rigName`
/// (empty: base->backend) of session->databasePath applied (applySensorCalibrationsInUse: k_s to
/// base->law.velocity, the valve trim to the simulated rig, their ids to
/// session->calibrationIds) and its readings corrected (withSensorCorrection): the poses'
/// lengths are then the corrected LVDT readings, not the raw ones. Without a sensor calibration
/// in use (or a database file) it is makeBackend(name, backend). What was applied goes to
/// `applied` when given. Setup code.
/// @throws as makeBackend() and applySensorCalibrationsInUse().
std::unique_ptr<RigInterface> kinematicCalibrationRig(
    const std::string& name, BackendOptions backend, const std::string& rigName,
    hw::Experiment* base, SessionOptions* session,
    std::optional<AppliedSensorCalibrations>* applied = nullptr);

/// Runs the procedure on `rig` and fits. The first estimate is base.law.geometry; r and k2 (or
/// whatever options.fit.fixed names) keep its values. The lengths are read from what `rig` gives:
/// build it with kinematicCalibrationRig() so that a sensor calibration in use corrects them.
/// @throws std::invalid_argument for invalid options or experiment, or no database path;
///   std::runtime_error when the run did not complete ("the calibration run was tripped: ...;
///   nothing was fitted"), the arm did not follow the poses (actuator 1 moved X mm of the Y mm
///   the poses span), or a dwell lacks samples. The recorded run stays in the database either way.
KinematicCalibrationRun runKinematicCalibration(const hw::Experiment& base, RigInterface& rig,
                                                const KinematicCalibrationRunOptions& options);

}  // namespace rigbench::app

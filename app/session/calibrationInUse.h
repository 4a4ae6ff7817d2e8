#pragma once
/// @file calibrationInUse.h
/// The calibrations in use on a rig (db::CalibrationStore::use, one of each kind) applied to a
/// run: the controller's geometry becomes the kinematic calibration's; the sensor calibrations'
/// LVDT gains and offsets and load-cell offsets correct the readings (CorrectedRig around the
/// backend), their k_s goes to the velocity estimator and their valve trim to the backend (the
/// simulated rig's analog controllers; a real rig's trim is set on its valve amplifiers); and the
/// run records every calibration it ran with. The plant's truth (a simulator's parameter file and
/// its [effects.sensor_errors]) is not touched. Used by `rigbench-cli run` and the workbench.
/// docs/calibration.md "Applying a sensor calibration".

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/session/experimentSession.h"
#include "app/session/rigBackends.h"
#include "core/calibration/sensorCorrection.h"
#include "core/kinematics/jointGeometry.h"
#include "db/calibrationStore.h"
#include "hw/experiment.h"

namespace rigbench::app {

/// `base` with every kinematic parameter the calibration holds (k1, k2, r, rho10, rho20, psi)
/// replaced by its calibrated value; the others kept.
JointGeometry calibratedGeometry(const db::Calibration& calibration, const JointGeometry& base);

/// Applies the kinematic calibration in use on rig `rigName` (empty: experiment->backend) of the
/// database options->databasePath: experiment->law.geometry becomes its geometry and
/// options->calibrationId and options->rigId name it (and it is appended to
/// options->calibrationIds). Nothing changes without a database path,
/// a database file, or a kinematic calibration in use. Setup code.
/// @return the calibration applied, if any.
/// @throws std::runtime_error from the database; std::invalid_argument when the calibrated
///   geometry is invalid (naming the calibration and the field).
std::optional<db::Calibration> applyCalibrationInUse(hw::Experiment* experiment,
                                                     SessionOptions* options,
                                                     const std::string& rigName = "");

/// What one sensor calibration (procedure db::kSensorCalibrationProcedure, from the wizard or the
/// command line) says about its actuator; NaN where it holds no value.
struct SensorCalibrationValues {
  int actuator = 0;  ///< 1 or 2
  double lvdtGain = 1.0;
  double lvdtOffset = 0.0;                  ///< m
  double forceOffset = 0.0;                 ///< N
  double loadCellStiffness = kNotMeasured;  ///< N/m
  double valveTrim = kNotMeasured;          ///< A, absolute trim current
};
/// @throws std::invalid_argument naming the calibration when it is no sensor calibration or says
///   no actuator.
SensorCalibrationValues sensorCalibrationValues(const db::Calibration& calibration);

/// The sensor calibrations applied to a run.
struct AppliedSensorCalibrations {
  std::vector<db::Calibration> calibrations;  ///< in use, actuator 1's first
  SensorCorrection correction;                ///< the readings' correction (validated)
  /// [A] the trim current the backend runs with, per actuator (NaN: the backend's own).
  std::array<double, 2> valveTrim{kNotMeasured, kNotMeasured};
  /// What could not be applied, in the operator's words (e.g. a trim a backend cannot set); "".
  std::string note;
};

/// Applies the sensor calibrations in use on rig `rigName` (empty: experiment->backend) of the
/// database options->databasePath: k_s to experiment->law.velocity, the valve trim to
/// backend->valveCurrentTrim where the backend takes one ("sim"), their ids appended to
/// options->calibrationIds (and options->rigId set); the returned correction is for
/// withSensorCorrection(). Nothing changes without a database file or a sensor calibration in
/// use. Setup code.
/// @throws std::runtime_error from the database; std::invalid_argument when a calibration's
///   values are out of range (naming the calibration and the field).
std::optional<AppliedSensorCalibrations> applySensorCalibrationsInUse(
    hw::Experiment* experiment, SessionOptions* options, BackendOptions* backend,
    const std::string& rigName = "");

/// `backend` itself when `applied` is empty or corrects nothing, else a CorrectedRig owning it.
/// @throws std::invalid_argument for an invalid correction.
std::unique_ptr<RigInterface> withSensorCorrection(
    std::unique_ptr<RigInterface> backend, const std::optional<AppliedSensorCalibrations>& applied);
/// The backend behind a CorrectedRig (itself otherwise): for what only the backend knows (a
/// networked rig's link statistics).
const RigInterface& unwrappedBackend(const RigInterface& rig);

/// "with calibrations 3 (kinematic), 5 (sensors1)": the calibrations a run is made with, for a
/// status line; "" when none.
std::string calibrationsInUseText(const SessionOptions& options);

/// Records in the run database at `path` that run `run` ran with `ids` (the store's
/// run_calibrations); nothing for an empty list or no run. Setup code.
/// @throws std::runtime_error from the database.
void recordRunCalibrations(const std::string& path, db::RunId run,
                           const std::vector<db::ParameterSetId>& ids);

}  // namespace rigbench::app

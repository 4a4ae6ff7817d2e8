#pragma once
/// @file calibrationInUse.h
/// The kinematic calibration in use on a rig (db::CalibrationStore::use) applied to a run: the
/// controller's geometry becomes the calibration's, and the run records which calibration it ran
/// with. The plant (a simulator's parameter file) is not touched: it stays the rig's truth.
/// Used by `rigbench-cli run` and the workbench alike.

#include <optional>
#include <string>

#include "app/session/experimentSession.h"
#include "core/kinematics/jointGeometry.h"
#include "db/calibrationStore.h"
#include "hw/experiment.h"

namespace rigbench::app {

/// `base` with every kinematic parameter the calibration holds (k1, k2, r, rho10, rho20, psi)
/// replaced by its calibrated value; the others kept.
JointGeometry calibratedGeometry(const db::Calibration& calibration, const JointGeometry& base);

/// Applies the kinematic calibration in use on rig `rigName` (empty: experiment->backend) of the
/// database options->databasePath: experiment->law.geometry becomes its geometry and
/// options->calibrationId and options->rigId name it. Nothing changes without a database path,
/// a database file, or a kinematic calibration in use. Setup code.
/// @return the calibration applied, if any.
/// @throws std::runtime_error from the database; std::invalid_argument when the calibrated
///   geometry is invalid (naming the calibration and the field).
std::optional<db::Calibration> applyCalibrationInUse(hw::Experiment* experiment,
                                                     SessionOptions* options,
                                                     const std::string& rigName = "");

}  // namespace rigbench::app

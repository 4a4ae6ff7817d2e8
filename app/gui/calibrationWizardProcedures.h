#pragma once
/// @file calibrationWizardProcedures.h
/// What the workbench's calibration wizards run, without Qt: the kinematic calibration as a
/// recorded run on a rig backend (app/session/kinematicCalibrationRun.h), the sensor calibration
/// and valve trim (calib-path's runSensorCalibration, app/session/calibrationProcedures.h, on the
/// backend: the simulated rig only so far), and how their results are stored
/// (db/calibrationStore.h). Sim headers stay in the .cpp (Qt's `signals` macro clashes with them).
/// docs/calibration.md, "Workbench wizards".

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "app/session/calibrationProcedures.h"
#include "app/session/kinematicCalibrationRun.h"
#include "app/session/rigBackends.h"
#include "core/identification/sensorCalibration.h"
#include "core/kinematics/jointGeometry.h"
#include "db/calibrationStore.h"
#include "db/runTypes.h"

namespace rigbench::app {

/// Where a wizard's procedure runs and what the controller believes.
struct WizardRig {
  std::string backend = "sim";  ///< a name of availableBackends()
  /// How to reach the backend; for "sim" its rig (else its parameterFile) is the simulated rig as
  /// built (the truth the calibration must find); neither: rigFilePath("") read.
  BackendOptions backendOptions;
  /// The rig model the workbench loaded once (loadRigModel(), the window's): when set, it is the
  /// model the controller believes and no file is read (a rig file changed or deleted since
  /// changes nothing); the workbench gives it as backendOptions.rig too.
  std::shared_ptr<const RigModel> model;
  /// Without `model`: the file of the model the controller believes (geometry, sensors, gains),
  /// read by the procedure; empty: rigFilePath("") (RIGBENCH_PARAMETERS, else rig.toml).
  std::string parameterFile;
  std::string databasePath;  ///< run database (must be a file)
  std::string rigName;       ///< the rig's name in the database; empty: the backend's name
  /// The rig's name as stored.
  std::string resolvedRigName() const { return rigName.empty() ? backend : rigName; }
};

/// Forwards Cancel and the emergency stop from the GUI thread to the session a worker thread runs,
/// also when asked before the session started (it is then stopped as soon as it exists).
class SessionSwitch {
 public:
  /// Worker thread: the running session, or nullptr once it ended.
  void attach(ExperimentSession* session);
  /// Any thread: ends the run (outcome aborted).
  void abort();
  /// Any thread: trips the supervisor (outcome tripped).
  void emergencyStop();
  bool abortRequested() const;
  bool emergencyStopRequested() const;

 private:
  mutable std::mutex mutex_;
  ExperimentSession* session_ = nullptr;
  bool abort_ = false;
  bool stop_ = false;
};

// -- kinematic calibration ------------------------------------------------------------------------

/// The settings page of the kinematic calibration wizard.
struct KinematicWizardSettings {
  int poses = 50;            ///< M (>= 6)
  int samplesPerPose = 100;  ///< averaged at each dwell (section 3.3.2)
  bool fixK2 = true;         ///< fixed: r and k2 (true, the thesis' final choice) or r alone
  double lowAngle = 0.05;    ///< rad, first pose
  double highAngle = 0.80;   ///< rad, last pose
  /// The pose procedure's settings from these (the rest at their defaults).
  PoseProcedureSettings procedure() const;
  /// The fixed parameters.
  std::vector<KinematicParameter> fixed() const;
  /// As PoseProcedureSettings::isValid, naming the settings page's fields.
  bool isValid(std::string* error) const;
};

/// What the wizard starts from: the geometry in use (the calibration in use on the rig, else the
/// parameter file's) and the noise a dwell average has.
struct KinematicWizardStart {
  JointGeometry inUse;
  std::optional<db::ParameterSetId> inUseId;  ///< the calibration in use, if any
  std::string inUseName;                      ///< its name, or "parameter file <path>"
  /// The sensor calibrations in use on the rig, which correct the poses' lengths
  /// (kinematicCalibrationRig), in words: "calibration 3 (sensors1), calibration 4 (sensors2)",
  /// or "" when none is in use (the poses' lengths are then the raw LVDT readings).
  std::string sensorsInUse;
  double lengthNoiseStd = 0.0;     ///< m, of a dwell-averaged length
  double expectedDurationS = 0.0;  ///< s, of the run (for the progress bar)
};

/// @throws std::invalid_argument for a bad parameter file or settings; std::runtime_error from
///   the database.
KinematicWizardStart prepareKinematicWizard(const WizardRig& rig,
                                            const KinematicWizardSettings& settings);

/// The run and its fit, or why there is none.
struct KinematicWizardOutcome {
  bool fitted = false;  ///< false: `error` says why (run aborted, tripped, arm not following...)
  std::string error;
  KinematicWizardStart start;
  KinematicCalibrationRun run;  ///< run.fit valid when fitted
  /// Why Save is refused (the fit's refusals), empty when it may be saved.
  std::vector<std::string> saveRefusals() const;
};

/// Builds the backend and runs the procedure; `progress(run time s)` is called from the
/// session's pump thread. Never throws: every failure is in the outcome. Blocks (a worker thread).
KinematicWizardOutcome runKinematicWizard(const WizardRig& rig,
                                          const KinematicWizardSettings& settings,
                                          const std::function<void(double)>& progress,
                                          SessionSwitch& control);

/// Stores an accepted fit as a calibration (procedure "kinematic", the run as its source) and, if
/// `use`, puts it in use. @return its id.
/// @throws std::logic_error when the outcome may not be saved (the reasons); std::runtime_error
///   or std::invalid_argument from the store.
db::ParameterSetId saveKinematicCalibration(const WizardRig& rig,
                                            const KinematicWizardSettings& settings,
                                            const KinematicWizardOutcome& outcome,
                                            const std::string& name, bool use);

/// The calibration in use on the rig (store.use). @throws as CalibrationStore::use.
void useCalibration(const WizardRig& rig, db::ParameterSetId id);

/// The calibrations stored for the rig (oldest first). @throws std::runtime_error from SQLite.
std::vector<db::Calibration> storedCalibrations(const WizardRig& rig);

/// The calibrations in use on the rig, one per kind, in the operator's words: per kind a line
/// "kinematic: calibration 3 'name' (made 2026-12-25 10:40:00 UTC, in use since ...)" and its
/// values with units; "No calibration is in use on rig 'sim': the controller runs with the
/// parameter file's values." when none. Nothing is created without a database file.
/// @throws std::runtime_error from SQLite.
std::string calibrationsInUseReport(const WizardRig& rig);

// -- sensor calibration and valve trim ----------------------------------------------------------

/// The sensor wizard's settings (one actuator at a time).
struct SensorWizardSettings {
  int actuator = 1;               ///< 1 or 2
  double retractedLengthM = 0.0;  ///< piston extension at the retracted stop
  double extendedLengthM = 0.05;  ///< at the extended stop
  int samplesPerPose = 100;       ///< readings averaged per stroke end (>= 2)
  double testForceN = 500.0;      ///< locked-piston test forces 0, +-F/2, +-F (> 0)
  bool isValid(std::string* error) const;
};

/// One calibrated value beside the one in use.
struct SensorWizardValue {
  std::string name;  ///< as stored, e.g. "lvdt_gain" (db::kSensorCalibrationProcedure)
  std::string label;
  std::string unit;
  double value = 0.0;
  double uncertainty = 0.0;
  double inUse = 0.0;  ///< the value before (parameter file or the last sensor calibration)
};

struct SensorWizardOutcome {
  bool fitted = false;
  std::string error;
  std::string measured;  ///< what was measured, in words and numbers
  std::vector<SensorWizardValue> values;
  double residualBeforeN = 0.0;     ///< A14: force at rest, zero command, trim in use
  double residualAfterN = 0.0;      ///< with the fitted trim
  std::string inUseName;            ///< where the "in use" values come from
  db::RunId run = 0;                ///< the recorded locked-piston run (the calibration's source)
  std::vector<db::RunId> trimRuns;  ///< the valve trim's recorded runs (sources too)
  std::vector<ValveTrimStep> trimSteps;  ///< their per-step forces at rest
};

/// Runs the stroke-end, locked-piston and trim tests through runSensorCalibration on the backend
/// (the simulated rig only: its [effects.sensor_errors] are the truth; the others are refused).
/// Refuses an LVDT that does not follow the stroke (gain outside 0.5-2) and adds the LVDT's
/// quantisation to the k_s uncertainty. `cancel` (may be null), set from any thread, cancels:
/// the recorded locked-piston run or valve trim run is aborted through its session at its next
/// tick (recorded as aborted), the steps between the tests stop, and nothing is fitted. Never
/// throws.
SensorWizardOutcome runSensorWizard(const WizardRig& rig, const SensorWizardSettings& settings,
                                    const std::atomic<bool>* cancel);

/// Stores the sensor calibration (procedure db::kSensorCalibrationProcedure, settings.actuator, as
/// `rigbench-cli calibrate sensors` stores it) and, if `use`, puts it in use for its
/// actuator (kind sensors<i>: the kinematic calibration in use stays). @throws std::logic_error
/// when not fitted; as the store otherwise. @return its id.
db::ParameterSetId saveSensorCalibration(const WizardRig& rig, const SensorWizardSettings& settings,
                                         const SensorWizardOutcome& outcome,
                                         const std::string& name, bool use = false);

}  // namespace rigbench::app

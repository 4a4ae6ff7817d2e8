#pragma once
/// @file rigBackends.h
/// The rig backends the workbench and the command line can run on, built by name, and the rig's
/// parameter file read once into the value that the trajectory designer, the controller and the
/// simulated backend are all given. Built without Qt in sight (sim's headers use names that Qt
/// defines as macros, such as `signals`: the simulator's configuration is only declared here).

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/control/rigInterface.h"
#include "core/kinematics/jointGeometry.h"
#include "core/trajectory/feasibility.h"

namespace rigbench::hw {
struct Experiment;
}  // namespace rigbench::hw

namespace rigbench::sim {
struct JointSimulatorConfig;
}  // namespace rigbench::sim

namespace rigbench::app {

/// The rig parameter file (resources/rig.toml form) read once and validated: one value handed to
/// whoever needs the rig (the trajectory designer, the controller through applyRigModel(), the
/// simulated backend through BackendOptions::rig), so that all of them see the same numbers and
/// nobody reads the file again (a file changed or deleted after loading changes nothing).
struct RigModel {
  std::string path;              ///< the file it was read from (for messages)
  /// The file's text as read and validated (a diagnosis writes its augmented model from it).
  std::string text;
  JointGeometry geometry;        ///< [geometry] (m, rad)
  ActuatorLimits limits;         ///< [actuator_limits]: stroke, piston velocity, stall forces
  double inertia = 0.0;          ///< [joint] inertia I [kg m^2]
  double sensorStiffness = 0.0;  ///< [actuator] sensorStiffness k_s of both load cells [N/m]
  /// The whole simulated joint of the same text (sim::parseJointSimulatorConfig), validated.
  std::shared_ptr<const sim::JointSimulatorConfig> simulator;
};

/// The rig parameter file a command or the workbench reads: `given` (an option such as --params),
/// else defaultParameterFilePath(): RIGBENCH_PARAMETERS when set and not empty, else
/// $RIGBENCH_RESOURCE_DIR/rig.toml, else the build's resources/rig.toml. The one default-path
/// rule (sim::defaultRigFile() returns the same).
std::string rigFilePath(const std::string& given);

/// Reads the rig parameter file at rigFilePath(path) once and validates it. Setup code.
/// @throws std::invalid_argument naming the file and the key or rule, as
///   sim::loadJointSimulatorConfig() and loadActuatorLimits() (a missing file, a directory, a
///   wrong schema or type, an invalid value).
std::shared_ptr<const RigModel> loadRigModel(const std::string& path = "");

/// Gives the controller of `experiment` the rig's numbers: law.geometry (before any calibration
/// in use replaces it), the force clip law.maxPushForce / maxPullForce (the stall forces of
/// [actuator_limits]), both load-cell stiffnesses of the velocity estimator, and the plant
/// inertia of the design check (checks.plantInertia).
void applyRigModel(const RigModel& rig, hw::Experiment* experiment);

/// One selectable backend: its RigInterface::name() and a label for the UI.
struct BackendChoice {
  std::string name;
  std::string label;
};

/// Where and how to reach a backend. Fields a backend does not use are ignored.
struct BackendOptions {
  /// The rig model for "sim" (loadRigModel()): the simulator runs its `simulator` configuration,
  /// and no file is read. Without it, "sim" reads parameterFile.
  std::shared_ptr<const RigModel> rig;
  /// Rig model file (TOML) for "sim" when `rig` is not given; empty: rigFilePath("").
  std::string parameterFile;
  /// The actuators' force loop for "sim" (one of hw::kForceLoopNames but "open_loop", which
  /// cannot drive the joint); empty: the parameter file's `joint_model.forceLoop`. A real rig's
  /// force loops are analog: there the experiment's value is a record, not a setting.
  std::string forceLoop;
  double initialAngle = 0.0;  ///< [rad] the simulated arm at rest at the start
  /// [A] the valve current trim of each actuator's analog controller for "sim" (a sensor
  /// calibration's valve trim, calibrationInUse.h); NaN: the parameter file's. The simulated
  /// joint has one actuator configuration for both: it takes the mean of those given.
  std::array<double, 2> valveCurrentTrim{kNotMeasured, kNotMeasured};
  /// "HOST:PORT" of a running rig-emulator for "emulator" (hw::NetworkedRig).
  std::string rigAddress = "127.0.0.1:47800";
  /// Channel and scale map (TOML) of the DAQ card for "comedi"; empty: resources/comedi.toml.
  std::string daqMapFile = "";
};

/// The backends this build offers, in the order a UI lists them ("sim" first: the default).
std::vector<BackendChoice> availableBackends();

/// Builds the backend named `name` ("sim": the full nonlinear joint simulator of options.rig (else
/// of options.parameterFile) in lockstep;
/// "emulator": a rig-emulator at options.rigAddress over UDP, on the wall clock; "comedi": a DAQ
/// card through libcomedi with the channel map options.daqMapFile, on the wall clock).
/// Setup code.
/// @throws std::invalid_argument for an unknown name (the message lists the known ones), a bad
///   parameter file, a bad rig address or a bad channel map; std::runtime_error when the card
///   cannot be opened ("no DAQ card: cannot open /dev/comedi0 (...)"); as the backend's
///   constructor otherwise.
std::unique_ptr<RigInterface> makeBackend(const std::string& name, const BackendOptions& options);

}  // namespace rigbench::app

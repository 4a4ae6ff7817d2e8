#pragma once
/// @file rigBackends.h
/// The rig backends the workbench and the command line can run on, built by name. Built without
/// Qt in sight (sim's headers use names that Qt defines as macros, such as `signals`).

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/control/rigInterface.h"

namespace rigbench::app {

/// One selectable backend: its RigInterface::name() and a label for the UI.
struct BackendChoice {
  std::string name;
  std::string label;
};

/// Where and how to reach a backend. Fields a backend does not use are ignored.
struct BackendOptions {
  std::string parameterFile;  ///< rig model (TOML) for "sim"; empty: resources/rig.toml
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

/// Builds the backend named `name` ("sim": the full nonlinear joint simulator in lockstep;
/// "emulator": a rig-emulator at options.rigAddress over UDP, on the wall clock; "comedi": a DAQ
/// card through libcomedi with the channel map options.daqMapFile, on the wall clock).
/// Setup code.
/// @throws std::invalid_argument for an unknown name (the message lists the known ones), a bad
///   parameter file, a bad rig address or a bad channel map; std::runtime_error when the card
///   cannot be opened ("no DAQ card: cannot open /dev/comedi0 (...)"); as the backend's
///   constructor otherwise.
std::unique_ptr<RigInterface> makeBackend(const std::string& name, const BackendOptions& options);

}  // namespace rigbench::app

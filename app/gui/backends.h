#pragma once
/// @file backends.h
/// The rig backends the workbench can run on, built without Qt in sight (sim's headers use names
/// that Qt defines as macros, such as `signals`).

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

/// The backends this build offers ("sim": the simulated rig of resources/rig.toml).
std::vector<BackendChoice> availableBackends();

/// Builds the backend `name`, at rest at `initialAngle` [rad]. Setup code.
/// @throws std::invalid_argument for an unknown name; as the backend's constructor otherwise
///   (e.g. an invalid or missing parameter file).
std::unique_ptr<RigInterface> makeBackend(const std::string& name, double initialAngle);

}  // namespace rigbench::app

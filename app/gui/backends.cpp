#include "app/gui/backends.h"

#include <stdexcept>

#include "sim/jointConfig.h"
#include "sim/simulatedRig.h"

namespace rigbench::app {

std::vector<BackendChoice> availableBackends() { return {{"sim", "Simulated rig (sim)"}}; }

std::unique_ptr<RigInterface> makeBackend(const std::string& name, double initialAngle) {
  if (name == "sim") {
    return std::make_unique<sim::SimulatedRig>(sim::loadJointSimulatorConfig(sim::defaultRigFile()),
                                               initialAngle);
  }
  throw std::invalid_argument("backend = '" + name + "': unknown (available: sim)");
}

}  // namespace rigbench::app

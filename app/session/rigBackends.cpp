#include "app/session/rigBackends.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "hw/comediRig.h"
#include "hw/networkedRig.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"
#include "sim/simulatedRig.h"

namespace rigbench::app {

namespace {

// A calibrated valve trim into the simulated joint's analog controllers (one configuration for
// both actuators: the mean of the trims given).
void applyValveTrim(const std::array<double, 2>& trim, sim::JointSimulatorConfig* config) {
  double sum = 0.0;
  int given = 0;
  for (double t : trim) {
    if (std::isfinite(t)) {
      sum += t;
      ++given;
    }
  }
  if (given == 0) return;
  config->actuator.controller.currentOffset = sum / given;
  std::string error;
  if (!config->isValid(&error)) {
    throw std::invalid_argument("the valve trim " + std::to_string(sum / given) +
                                " A does not suit the simulated rig: " + error);
  }
}

}  // namespace

std::vector<BackendChoice> availableBackends() {
  return {{"sim", "Simulated rig (sim)"},
          {"emulator", "Networked rig-emulator (emulator)"},
          {"comedi", "DAQ card through Comedi (comedi)"}};
}

std::unique_ptr<RigInterface> makeBackend(const std::string& name, const BackendOptions& options) {
  if (name == "sim") {
    const std::string file =
        options.parameterFile.empty() ? sim::defaultRigFile() : options.parameterFile;
    sim::JointSimulatorConfig config = sim::loadJointSimulatorConfig(file);
    if (options.forceLoop == "lead_lag") {
      config.forceLoop = sim::ForceLoop::LeadLag;
    } else if (options.forceLoop == "proportional") {
      config.forceLoop = sim::ForceLoop::Proportional;
    } else if (!options.forceLoop.empty()) {
      throw std::invalid_argument("force loop '" + options.forceLoop +
                                  "' cannot drive the simulated joint (it commands forces): "
                                  "use lead_lag or proportional");
    }
    applyValveTrim(options.valveCurrentTrim, &config);
    return std::make_unique<sim::SimulatedRig>(config, options.initialAngle);
  }
  if (name == "emulator") {
    hw::NetworkedRigConfig config;
    hw::parseRigAddress(options.rigAddress, &config);
    return std::make_unique<hw::NetworkedRig>(config);
  }
  if (name == "comedi") return hw::makeComediRig(options.daqMapFile);
  std::string known;
  for (const BackendChoice& b : availableBackends()) known += (known.empty() ? "" : ", ") + b.name;
  throw std::invalid_argument("backend '" + name + "' is not known here (known: " + known + ")");
}

}  // namespace rigbench::app

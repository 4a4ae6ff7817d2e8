#include "app/session/rigBackends.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/params/parameterFile.h"
#include "hw/comediRig.h"
#include "hw/experiment.h"
#include "hw/networkedRig.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"
#include "sim/simulatedRig.h"

namespace rigbench::app {

std::string rigFilePath(const std::string& given) {
  return given.empty() ? defaultParameterFilePath() : given;
}

std::shared_ptr<const RigModel> loadRigModel(const std::string& path) {
  auto rig = std::make_shared<RigModel>();
  rig->path = rigFilePath(path);
  // One read of the file; the simulator's configuration and the limits come from the same text.
  rig->text = readParameterFileText(rig->path);
  const std::string& text = rig->text;
  auto simulator = std::make_shared<const sim::JointSimulatorConfig>(
      sim::parseJointSimulatorConfig(text, rig->path));
  rig->geometry = simulator->geometry;
  rig->inertia = simulator->inertia;
  rig->sensorStiffness = simulator->actuator.mechanics.sensorStiffness;
  rig->limits = loadActuatorLimits(ParameterFile::parse(text, rig->path));
  rig->simulator = std::move(simulator);
  return rig;
}

void applyRigModel(const RigModel& rig, hw::Experiment* experiment) {
  JointControlLawConfig& law = experiment->law;
  law.geometry = rig.geometry;
  law.maxPushForce = rig.limits.maxPushForce;
  law.maxPullForce = rig.limits.maxPullForce;
  law.velocity.loadCellStiffness.setConstant(rig.sensorStiffness);
  experiment->checks.plantInertia = rig.inertia;
}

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
    if (options.rig && !options.rig->simulator) {
      throw std::invalid_argument("the rig model of " + options.rig->path +
                                  " holds no simulator configuration (use loadRigModel())");
    }
    sim::JointSimulatorConfig config =
        options.rig ? *options.rig->simulator
                    : sim::loadJointSimulatorConfig(rigFilePath(options.parameterFile));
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

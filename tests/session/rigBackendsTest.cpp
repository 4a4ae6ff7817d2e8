// One parameter source (issue 12): the rig file is read once into app::RigModel, and that value
// is what the simulated backend runs and what the controller is built with. Before, makeBackend
// read the file again at every arm (a file changed or deleted after loading changed the plant or
// refused the run) and the controller kept the compiled-in Table 3.1 geometry, 900 / -700 N and
// 0.71 kg m^2 whatever the file said.
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "app/session/rigBackends.h"
#include "core/params/parameterFile.h"
#include "hw/experiment.h"
#include "sim/jointConfig.h"
#include "sim/simulatedRig.h"

namespace rigbench::app {
namespace {

/// `text` with its one occurrence of `from` replaced by `to` (the test fails when it is absent).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The shipped rig file with other numbers, written to a temporary file: k1 22.40 cm (the
/// shipped 22.30), inertia 0.75 kg m^2 (0.71), push stall force 880 N (900), pull -690 N (-700),
/// load cells 3.8e6 N/m (3.7592e6).
std::string otherRigFile(const std::string& name) {
  std::ifstream in(defaultParameterFilePath());
  std::ostringstream text;
  text << in.rdbuf();
  std::string t = text.str();
  t = replaced(t, "k1 = 0.2230", "k1 = 0.2240");
  t = replaced(t, "inertia = 0.71", "inertia = 0.75");
  t = replaced(t, "max_push_force = 900.0", "max_push_force = 880.0");
  t = replaced(t, "max_pull_force = -700.0", "max_pull_force = -690.0");
  t = replaced(t, "sensorStiffness = 3.7592e6", "sensorStiffness = 3.8e6");
  const auto path = std::filesystem::temp_directory_path() /
                    ("rigbench-rigBackends-" + name + "-" + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << t;
  return path.string();
}

TEST(RigModel, HoldsTheFilesNumbersForTheDesignerTheControllerAndTheSimulator) {
  const std::string path = otherRigFile("numbers");
  const std::shared_ptr<const RigModel> rig = loadRigModel(path);
  std::filesystem::remove(path);
  EXPECT_EQ(rig->path, path);
  EXPECT_DOUBLE_EQ(rig->geometry.k1, 0.2240);
  EXPECT_DOUBLE_EQ(rig->geometry.k2, 0.2229);
  EXPECT_DOUBLE_EQ(rig->inertia, 0.75);
  EXPECT_DOUBLE_EQ(rig->sensorStiffness, 3.8e6);
  EXPECT_DOUBLE_EQ(rig->limits.maxPushForce, 880.0);
  EXPECT_DOUBLE_EQ(rig->limits.maxPullForce, -690.0);
  EXPECT_DOUBLE_EQ(rig->limits.maxVelocity, 0.035);
  // Lengths rho_i0 -+ stroke / 2 (73 mm).
  EXPECT_NEAR(rig->limits.minLength(0), 0.2209 - 0.0365, 1e-12);
  EXPECT_NEAR(rig->limits.maxLength(1), 0.2204 + 0.0365, 1e-12);
  ASSERT_NE(rig->simulator, nullptr);
  EXPECT_DOUBLE_EQ(rig->simulator->geometry.k1, 0.2240);
  EXPECT_DOUBLE_EQ(rig->simulator->inertia, 0.75);
  EXPECT_DOUBLE_EQ(rig->simulator->actuator.mechanics.sensorStiffness, 3.8e6);
}

TEST(RigModel, AFileThatCannotBeUsedIsRefusedNamingTheFile) {
  const std::string missing =
      (std::filesystem::temp_directory_path() / "rigbench-no-such-rig.toml").string();
  try {
    (void)loadRigModel(missing);
    FAIL() << "a missing rig file was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string path = otherRigFile("badLimit");
  {
    std::ifstream in(path);
    std::ostringstream text;
    text << in.rdbuf();
    std::ofstream(path) << replaced(text.str(), "stroke = 0.073", "stroke = -0.073");
  }
  try {
    (void)loadRigModel(path);
    FAIL() << "a negative stroke was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("actuator_limits.stroke"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(RigModel, TheControllerIsGivenTheRigsGeometryForceLimitsLoadCellsAndInertia) {
  const std::string path = otherRigFile("controller");
  const std::shared_ptr<const RigModel> rig = loadRigModel(path);
  std::filesystem::remove(path);
  hw::Experiment e;
  applyRigModel(*rig, &e);
  EXPECT_DOUBLE_EQ(e.law.geometry.k1, 0.2240);
  EXPECT_DOUBLE_EQ(e.law.geometry.psi, 0.633);
  EXPECT_DOUBLE_EQ(e.law.maxPushForce, 880.0);
  EXPECT_DOUBLE_EQ(e.law.maxPullForce, -690.0);
  EXPECT_DOUBLE_EQ(e.law.velocity.loadCellStiffness(0), 3.8e6);
  EXPECT_DOUBLE_EQ(e.law.velocity.loadCellStiffness(1), 3.8e6);
  EXPECT_DOUBLE_EQ(e.checks.plantInertia, 0.75);
  std::string error;
  EXPECT_TRUE(e.isValid(&error)) << error;
}

// An experiment file that leaves the controller's numbers out gets the rig's; what it states is
// kept (the operator's explicit choice).
TEST(RigModel, AnExperimentFileKeepsWhatItStatesAndTakesTheRestFromTheRig) {
  const std::string path = otherRigFile("json");
  const std::shared_ptr<const RigModel> rig = loadRigModel(path);
  std::filesystem::remove(path);
  hw::Experiment base;
  applyRigModel(*rig, &base);
  const hw::Experiment e = hw::experimentFromJson(
      R"({"schema": "rigbench-experiment/1", "law": {"forceClip": {"maxPushForce": 800.0}}})",
      base);
  EXPECT_DOUBLE_EQ(e.law.maxPushForce, 800.0);
  EXPECT_DOUBLE_EQ(e.law.maxPullForce, -690.0);
  EXPECT_DOUBLE_EQ(e.law.geometry.k1, 0.2240);
  EXPECT_DOUBLE_EQ(e.checks.plantInertia, 0.75);
}

TEST(RigBackends, TheSimulatedRigRunsTheLoadedModelAfterItsFileIsGone) {
  const std::string path = otherRigFile("gone");
  const std::shared_ptr<const RigModel> rig = loadRigModel(path);
  std::filesystem::remove(path);  // nothing reads it again
  BackendOptions where;
  where.rig = rig;
  where.parameterFile = path;  // ignored when the model is given
  const std::unique_ptr<RigInterface> backend = makeBackend("sim", where);
  const auto* simulated = dynamic_cast<const sim::SimulatedRig*>(backend.get());
  ASSERT_NE(simulated, nullptr);
  const sim::JointSimulatorConfig& plant = simulated->simulator().config();
  EXPECT_DOUBLE_EQ(plant.geometry.k1, 0.2240);
  EXPECT_DOUBLE_EQ(plant.inertia, 0.75);
  EXPECT_DOUBLE_EQ(plant.actuator.mechanics.sensorStiffness, 3.8e6);
  // The file's force loop unless the experiment names one (lead-lag in the shipped file).
  EXPECT_EQ(plant.forceLoop, sim::ForceLoop::LeadLag);
  where.forceLoop = "proportional";
  const std::unique_ptr<RigInterface> proportional = makeBackend("sim", where);
  EXPECT_EQ(dynamic_cast<const sim::SimulatedRig&>(*proportional).simulator().config().forceLoop,
            sim::ForceLoop::Proportional);
}

}  // namespace
}  // namespace rigbench::app

#include <fstream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/jointConfig.h"

namespace rigbench::sim {
namespace {

using ::testing::HasSubstr;

TEST(JointConfig, ShippedRigFileGivesTableThreeOneAndThePublishedInertia) {
  const JointSimulatorConfig c = loadJointSimulatorConfig(defaultRigFile());
  EXPECT_DOUBLE_EQ(c.geometry.k1, 0.2230);
  EXPECT_DOUBLE_EQ(c.geometry.k2, 0.2229);
  EXPECT_DOUBLE_EQ(c.geometry.r, 0.06374);
  EXPECT_DOUBLE_EQ(c.geometry.rho10, 0.2209);
  EXPECT_DOUBLE_EQ(c.geometry.rho20, 0.2204);
  EXPECT_DOUBLE_EQ(c.geometry.psi, 0.633);
  EXPECT_DOUBLE_EQ(c.inertia, 0.71);
  EXPECT_DOUBLE_EQ(c.contact.radius, 0.49);
  EXPECT_EQ(c.plantStepsPerControl(), 5);  // 1 kHz control over a 5 kHz plant
  EXPECT_EQ(c.forceLoop, ForceLoop::LeadLag);
}

TEST(JointConfig, NominalModelHasEveryUnmodelledEffectOff) {
  const JointSimulatorConfig c = loadJointSimulatorConfig(defaultRigFile());
  const UnmodelledEffectsConfig& e = c.effects;
  EXPECT_FALSE(e.backlash.enabled);
  EXPECT_FALSE(e.supplyPressureDrop.enabled);
  EXPECT_FALSE(e.mountCompliance.enabled);
  EXPECT_FALSE(e.pistonFriction.enabled);
  EXPECT_FALSE(e.sensorErrors.enabled);
  EXPECT_FALSE(e.transportDelay.enabled);
  EXPECT_FALSE(e.resonance.enabled);
  EXPECT_FALSE(e.lvdtNoise.enabled);
  EXPECT_FALSE(c.contact.enabled);
}

TEST(JointConfig, StictionDefaultsAreTheTableTwoTwoValues) {
  const JointSimulatorConfig c = loadJointSimulatorConfig(defaultRigFile());
  EXPECT_DOUBLE_EQ(c.effects.pistonFriction.stictionPush, 27.0);
  EXPECT_DOUBLE_EQ(c.effects.pistonFriction.stictionPull, -15.0);
}

TEST(JointConfig, ControlPeriodThatIsNotAWholeNumberOfPlantStepsIsRejectedByName) {
  JointSimulatorConfig c;
  c.actuator = loadActuatorConfig(defaultRigFile());
  c.controlPeriod = 1.1e-3 + 1e-5;
  std::string error;
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_THAT(error, HasSubstr("controlPeriod"));
  EXPECT_THAT(error, HasSubstr("whole multiple"));
}

TEST(JointConfig, BadEffectParametersAreRejectedNamingTheField) {
  JointSimulatorConfig c;
  c.actuator = loadActuatorConfig(defaultRigFile());
  std::string error;
  ASSERT_TRUE(c.isValid(&error)) << error;
  c.effects.pistonFriction.stictionPull = 15.0;
  c.effects.backlash.hubInertia = 1.0;
  c.contact.side = 0;
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_THAT(error, HasSubstr("effects.piston_friction.stictionPull"));
  EXPECT_THAT(error, HasSubstr("effects.backlash.hubInertia"));
  EXPECT_THAT(error, HasSubstr("contact.side"));
}

TEST(JointConfig, WrongTypeInTheFileIsReportedWithFileAndKey) {
  std::ifstream in(defaultRigFile());
  std::string text;
  for (std::string line; std::getline(in, line);) text += line + "\n";
  const std::string from = "[effects.backlash]\nenabled = false";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "[effects.backlash]\nenabled = \"yes\"");
  const std::string path = ::testing::TempDir() + "jointConfigBadType.toml";
  std::ofstream(path) << text;
  try {
    loadJointSimulatorConfig(path);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("effects.backlash.enabled"));
  }
}

}  // namespace
}  // namespace rigbench::sim

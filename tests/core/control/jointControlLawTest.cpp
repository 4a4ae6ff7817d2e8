#include <cmath>

#include <gtest/gtest.h>

#include "core/control/jointControlLaw.h"
#include "core/kinematics/jointKinematics.h"
#include "core/trajectory/standardTrajectory.h"
#include "core/trajectory/step.h"

namespace rigbench {
namespace {

// Sensor frame of a joint standing at gamma with the given load-cell forces.
SensorFrame frameAt(const JointGeometry& g, double gamma, double t,
                    std::array<double, 2> force = {0.0, 0.0}, double ks = 3759200.0) {
  SensorFrame f;
  f.time = t;
  const Eigen::Vector2d rho = inverseKinematics(g, gamma);
  // rho = rho0 + LVDT - F / k_s, so LVDT = rho - rho0 + F / k_s.
  f.lvdt = {rho(0) - g.rho10 + force[0] / ks, rho(1) - g.rho20 + force[1] / ks};
  f.force = force;
  return f;
}

class JointControlLawTest : public ::testing::Test {
 protected:
  JointControlLawConfig config;
  Step hold{0.0, 0.3, 0.3, 10.0};  // stands at 0.3 rad from t = 0
};

TEST_F(JointControlLawTest, AngleFromTheSensorFrameIsTheTrueAngleIncludingDeflection) {
  JointControlLaw law(config, hold);
  JointControlOutput out;
  const SensorFrame f = frameAt(config.geometry, 0.25, 0.0, {150.0, -80.0});
  law.reset(f);
  ASSERT_NE(law.step(f, &out), Status::InvalidInput);
  EXPECT_NEAR(out.angle, 0.25, 1e-12);
}

TEST_F(JointControlLawTest, CommandedForcesProduceTheControllersTorque) {
  JointControlLaw law(config, hold);
  JointControlOutput out;
  const SensorFrame f = frameAt(config.geometry, 0.28, 0.0);
  law.reset(f);
  ASSERT_EQ(law.step(f, &out), Status::Ok);
  // At rest with the filters started at rest: tau = I^ Kp e.
  EXPECT_NEAR(out.torque, 0.71 * 632.0 * 0.02, 1e-9);
  const Eigen::Vector2d force(out.command.force[0], out.command.force[1]);
  EXPECT_NEAR(jointTorque(jacobian(config.geometry, 0.28), force), out.torque, 1e-9);
}

TEST_F(JointControlLawTest, InfinityNormGivesEqualMagnitudes) {
  config.allocation = AllocationKind::MinimumInfinityNorm;
  JointControlLaw law(config, hold);
  JointControlOutput out;
  const SensorFrame f = frameAt(config.geometry, 0.29, 0.0);
  law.reset(f);
  ASSERT_EQ(law.step(f, &out), Status::Ok);
  EXPECT_NEAR(std::abs(out.command.force[0]), std::abs(out.command.force[1]), 1e-9);
}

TEST_F(JointControlLawTest, VariableBandwidthKeepsEveryForceAboveFa) {
  config.variableBandwidthFaN = 200.0;
  JointControlLaw law(config, hold);
  JointControlOutput out;
  for (double gamma : {0.29, 0.295, 0.3, 0.305}) {
    const SensorFrame f = frameAt(config.geometry, gamma, 0.0);
    law.reset(f);
    ASSERT_EQ(law.step(f, &out), Status::Ok);
    EXPECT_GE(std::abs(out.command.force[0]), 200.0 - 1e-9);
    EXPECT_GE(std::abs(out.command.force[1]), 200.0 - 1e-9);
    const Eigen::Vector2d force(out.command.force[0], out.command.force[1]);
    EXPECT_NEAR(jointTorque(out.jacobian, force), out.torque, 1e-9);
  }
}

TEST_F(JointControlLawTest, ContactSwitchesToTheRegulationTorque) {
  config.contactRegulation = true;
  config.controller = ControllerKind::RobustPid;
  JointControlLaw law(config, hold);
  JointControlOutput out;
  law.reset(frameAt(config.geometry, 0.3, 0.0));
  ASSERT_EQ(law.step(frameAt(config.geometry, 0.3, 0.0, {0.0, 0.0}), &out), Status::Ok);
  EXPECT_FALSE(out.contact);
  ASSERT_EQ(law.step(frameAt(config.geometry, 0.3, 0.001, {5.0, 25.0}), &out), Status::Ok);
  EXPECT_TRUE(out.contact);
  EXPECT_DOUBLE_EQ(out.torque, -4.91);
  const Eigen::Vector2d force(out.command.force[0], out.command.force[1]);
  EXPECT_NEAR(jointTorque(out.jacobian, force), -4.91, 1e-9);
}

TEST_F(JointControlLawTest, NanSensorGivesInvalidInputAndTheZeroForceCommand) {
  JointControlLaw law(config, hold);
  JointControlOutput out;
  out.command.force = {100.0, 100.0};
  SensorFrame f = frameAt(config.geometry, 0.3, 0.0);
  f.force[1] = std::nan("");
  EXPECT_EQ(law.step(f, &out), Status::InvalidInput);
  EXPECT_EQ(out.command.force[0], 0.0);
  EXPECT_EQ(out.command.force[1], 0.0);
}

TEST_F(JointControlLawTest, ForceCommandsAreClippedToTheActuatorLimits) {
  config.maxPushForce = 50.0;
  config.maxPullForce = -50.0;
  JointControlLaw law(config, hold);
  JointControlOutput out;
  const SensorFrame f = frameAt(config.geometry, 0.0, 0.0);  // 0.3 rad error: large torque
  law.reset(f);
  EXPECT_EQ(law.step(f, &out), Status::Saturated);
  EXPECT_TRUE(out.saturated);
  EXPECT_LE(std::abs(out.command.force[0]), 50.0);
  EXPECT_LE(std::abs(out.command.force[1]), 50.0);
}

TEST_F(JointControlLawTest, PreloadWithTheInfinityNormIsAConfigurationError) {
  config.allocation = AllocationKind::MinimumInfinityNorm;
  config.preloadN = 50.0;
  std::string error;
  EXPECT_FALSE(config.isValid(&error));
  EXPECT_NE(error.find("preloadN = 50"), std::string::npos) << error;
  EXPECT_THROW(JointControlLaw(config, hold), std::invalid_argument);
}

TEST_F(JointControlLawTest, DefaultConfigurationIsValid) {
  std::string error;
  EXPECT_TRUE(config.isValid(&error)) << error;
}

TEST_F(JointControlLawTest, RetunedPdGainsGiveTheNewTorqueAtTheNextTick) {
  JointControlLaw law(config, hold);
  JointControlOutput out;
  const SensorFrame f = frameAt(config.geometry, 0.28, 0.0);
  law.reset(f);
  ASSERT_EQ(law.step(f, &out), Status::Ok);
  JointControlLawConfig next = config;
  next.pd.gains.kp = 900.0;
  next.pd.inertiaEstimate = 0.8;
  ASSERT_TRUE(isRetunable(law.config(), next, nullptr));
  law.retune(next);
  ASSERT_EQ(law.step(f, &out), Status::Ok);
  // Still at rest: tau = I^ Kp e with the new values.
  EXPECT_NEAR(out.torque, 0.8 * 900.0 * 0.02, 1e-9);
  EXPECT_DOUBLE_EQ(law.config().pd.gains.kp, 900.0);
}

TEST_F(JointControlLawTest, DescribeRetuneListsExactlyTheChangedFields) {
  JointControlLawConfig next = config;
  EXPECT_EQ(describeRetune(config, next), "");
  next.pd.gains.kp = 700.0;
  next.preloadN = 50.0;
  next.allocation = AllocationKind::MinimumInfinityNorm;
  EXPECT_EQ(describeRetune(config, next),
            "pd.kp 632 -> 700, allocation min_2norm -> min_infnorm, preloadN 0 -> 50");
}

TEST_F(JointControlLawTest, RetuneAcceptsAllocationPreloadAndLimitsButNotTheControllerKind) {
  JointControlLawConfig next = config;
  next.preloadN = 100.0;
  next.variableBandwidthFaN = 50.0;
  next.maxPushForce = 800.0;
  std::string error;
  EXPECT_TRUE(isRetunable(config, next, &error)) << error;

  next = config;
  next.controller = ControllerKind::RobustPid;
  EXPECT_FALSE(isRetunable(config, next, &error));
  EXPECT_NE(error.find("controller = pd -> pid"), std::string::npos) << error;
  EXPECT_NE(error.find("disarm"), std::string::npos) << error;

  next = config;
  next.geometry.r += 1e-3;
  EXPECT_FALSE(isRetunable(config, next, &error));
  EXPECT_NE(error.find("geometry"), std::string::npos) << error;

  next = config;
  next.pd.gains.kp = -1.0;  // invalid in itself: the configuration's own message
  EXPECT_FALSE(isRetunable(config, next, &error));
  EXPECT_NE(error.find("kp = -1"), std::string::npos) << error;
}

}  // namespace
}  // namespace rigbench

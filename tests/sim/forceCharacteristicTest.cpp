#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/actuatorConfig.h"
#include "sim/forceCharacteristic.h"

namespace rigbench::sim {
namespace {

ActuatorConfig rig() { return loadActuatorConfig(defaultRigFile()); }

TEST(ForceCharacteristic, SaturatesAtPistonAreaTimesStallPressure) {
  const ActuatorConfig c = rig();
  const ForceCharacteristic f(c.force, c.supplyPressure);
  const double stall = c.force.stallPressureRatio * c.supplyPressure;
  EXPECT_DOUBLE_EQ(f.force(c.force.centre + c.force.underlap), c.force.pushArea * stall);
  EXPECT_DOUBLE_EQ(f.force(c.force.centre + 3.0 * c.force.underlap), c.force.pushArea * stall);
  EXPECT_DOUBLE_EQ(f.force(c.force.centre - c.force.underlap), -c.force.pullArea * stall);
}

TEST(ForceCharacteristic, RigValuesReproduceFigure26) {
  const ActuatorConfig c = rig();
  const ForceCharacteristic f(c.force, c.supplyPressure);
  EXPECT_NEAR(f.maxPush(), 900.0, 20.0);
  EXPECT_NEAR(f.maxPull(), -700.0, 20.0);
  EXPECT_GT(f.force(0.0), 0.0);  // positive bias with the valve centred
  // Transition over a few 1e-3 cm.
  EXPECT_GT(c.force.underlap, 1.0e-5);
  EXPECT_LT(c.force.underlap, 5.0e-5);
}

TEST(ForceCharacteristic, EqualOrificesGiveHalfSupplyInBothChambers) {
  // Eq. 2.6-2.8 with a1 = a2 = a3 = a4: P1 = P2 = P~s/2, F~ = (A1 - A2) P~s / 2.
  const ActuatorConfig c = rig();
  const ForceCharacteristic f(c.force, c.supplyPressure);
  double p1 = 0.0;
  double p2 = 0.0;
  f.chamberPressures(c.force.centre, &p1, &p2);
  EXPECT_DOUBLE_EQ(p1, 0.5);
  EXPECT_DOUBLE_EQ(p2, 0.5);
  EXPECT_NEAR(
      f.force(c.force.centre),
      0.5 * (c.force.pushArea - c.force.pullArea) * c.force.stallPressureRatio * c.supplyPressure,
      1e-9);
}

TEST(ForceCharacteristic, IsMonotoneInValvePosition) {
  const ActuatorConfig c = rig();
  const ForceCharacteristic f(c.force, c.supplyPressure);
  double previous = f.force(-1e-4);
  for (double x = -1e-4; x <= 1e-4; x += 1e-7) {
    EXPECT_GE(f.force(x), previous) << x;
    previous = f.force(x);
  }
}

TEST(ForceCharacteristic, ScalesWithSupplyPressure) {
  const ActuatorConfig c = rig();
  const ForceCharacteristic nominal(c.force, c.supplyPressure);
  const ForceCharacteristic half(c.force, 0.5 * c.supplyPressure);
  for (double x = -4e-5; x <= 4e-5; x += 5e-6) {
    EXPECT_NEAR(half.force(x), 0.5 * nominal.force(x), 1e-9);
  }
}

TEST(ForceCharacteristic, RunTimeSupplyPressureEqualsTheOneGivenAtConstruction) {
  // The supply pressure is an input of eq. 2.8: force(x, P) is the characteristic built at P.
  const ActuatorConfig c = rig();
  const ForceCharacteristic nominal(c.force, c.supplyPressure);
  for (const double ratio : {0.3, 0.7, 1.0, 1.2}) {
    const ForceCharacteristic built(c.force, ratio * c.supplyPressure);
    for (double x = -4e-5; x <= 4e-5; x += 5e-6) {
      EXPECT_NEAR(nominal.force(x, ratio * c.supplyPressure), built.force(x), 1e-9) << ratio;
    }
  }
  EXPECT_EQ(nominal.force(2e-6, c.supplyPressure), nominal.force(2e-6));
}

TEST(ForceCharacteristic, NullPositionHasZeroForce) {
  const ActuatorConfig c = rig();
  const ForceCharacteristic f(c.force, c.supplyPressure);
  EXPECT_NEAR(f.force(f.nullPosition()), 0.0, 1e-6);
  EXPECT_LT(f.nullPosition(), c.force.centre);  // A1 > A2: the null lies on the pull side
}

TEST(ForceCharacteristic, BadGeometryThrowsNamingTheField) {
  ForceCharacteristicConfig config;
  config.underlap = 0.0;
  EXPECT_THAT([&] { ForceCharacteristic f(config, 3.45e6); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("ForceCharacteristic.underlap = 0")));
}

}  // namespace
}  // namespace rigbench::sim

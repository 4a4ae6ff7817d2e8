// The actuator's seeded sensor noise is the defined sequence of core/common/standardNormal.h, so
// a seed means the same run with every standard library: per step one force draw, then one LVDT
// draw, scaled by their standard deviations.
#include <gtest/gtest.h>

#include "sim/actuator.h"
#include "sim/actuatorConfig.h"

namespace rigbench::sim {
namespace {

TEST(SensorNoiseSequence, TheFirstStepsCarryTheReferenceDrawsOfTheirSeed) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.sensors.forceResolution = 0.0;  // unquantised: the noise is read back exactly
  c.sensors.lvdtResolution = 0.0;
  c.sensors.forceNoise = 2.0;  // N
  c.sensors.lvdtNoise = 1e-5;  // m
  c.sensors.seed = 1;
  Actuator actuator(c, ForceLoop::Proportional);
  actuator.reset(0.0);
  // Seed 1: the independent reference of tests/core/common/standardNormalTest.cpp.
  const double z[] = {0.35099249780849107, 0.405290193321616, 1.0859449105047105,
                      0.14429265930606544, 0.789188776110496, -0.49143895425895007};
  ActuatorInput in;
  ActuatorOutput out;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(actuator.step(in, &out), Status::Ok);
    EXPECT_NEAR(out.measuredForce - out.sensedForce, 2.0 * z[2 * k], 1e-9) << "step " << k;
    EXPECT_NEAR(out.measuredLength - out.deflection, 1e-5 * z[2 * k + 1], 1e-15) << "step " << k;
  }
}

}  // namespace
}  // namespace rigbench::sim

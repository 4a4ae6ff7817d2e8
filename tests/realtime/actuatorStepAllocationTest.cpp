// One 5 kHz step of the actuator model allocates nothing, with every block active.
#include <gtest/gtest.h>

#include "sim/actuator.h"
#include "sim/actuatorConfig.h"

#include "support/allocationCounter.h"

namespace rigbench::sim {
namespace {

TEST(ActuatorStepAllocation, LeadLagStepWithNoiseAMovingPistonAndAVaryingSupplyAllocatesNothing) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.sensors.forceNoise = 0.5;
  c.sensors.lvdtNoise = 1e-5;
  Actuator actuator(c, ForceLoop::LeadLag);
  ActuatorOutput out;
  ActuatorInput in;
  in.forceCommand = 100.0;
  in.pistonVelocity = 0.01;
  test::AllocationCounter guard;
  for (int k = 0; k < 1000; ++k) {
    actuator.setSupplyPressure((1.0 - 1e-4 * (k % 100)) * c.supplyPressure);
    actuator.step(in, &out);
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

TEST(ActuatorStepAllocation, PairStepOfTwoNoisyActuatorsAllocatesNothing) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.sensors.forceNoise = 0.5;
  c.sensors.lvdtNoise = 1e-5;
  Actuator a(c, ForceLoop::LeadLag);
  Actuator b(c, ForceLoop::LeadLag);
  ActuatorOutput outA;
  ActuatorOutput outB;
  ActuatorInput in;
  in.forceCommand = 100.0;
  in.pistonVelocity = 0.01;
  test::AllocationCounter guard;
  for (int k = 0; k < 1000; ++k) {
    b.setSupplyPressure((1.0 - 1e-4 * (k % 100)) * c.supplyPressure);
    Actuator::stepPair(a, in, &outA, b, in, &outB);
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

TEST(ActuatorStepAllocation, StepWithEveryAsBuiltEffectOnAllocatesNothing) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.asBuilt.arxLinearPart = true;
  c.asBuilt.driverBandwidthHz = 150.0;
  c.asBuilt.driverSlewRate = 300.0;
  c.asBuilt.loopDelay = 6 * c.samplePeriod;
  c.asBuilt.forceRateLimit = 5.0e4;
  c.asBuilt.fixtureStiffnessPush = 1.0e6;
  c.asBuilt.fixtureStiffnessPull = 5.0e5;
  c.asBuilt.fixtureNonlinearity = 0.5;
  c.asBuilt.lowFrequencyGainRatio = 2.0;
  c.asBuilt.lowFrequencyGainCornerHz = 1.0;
  Actuator actuator(c, ForceLoop::LeadLag);
  ActuatorOutput out;
  ActuatorInput in;
  in.forceCommand = 200.0;
  in.pistonVelocity = 0.01;
  test::AllocationCounter guard;
  for (int k = 0; k < 1000; ++k) actuator.step(in, &out);
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
}  // namespace rigbench::sim

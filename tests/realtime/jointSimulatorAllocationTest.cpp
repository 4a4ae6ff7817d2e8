// Proves that one control period of the simulated joint (and the lockstep rig around it)
// allocates nothing on the heap, with every unmodelled effect on.
#include <gtest/gtest.h>

#include "sim/simulatedRig.h"

#include "support/allocationCounter.h"

namespace rigbench::sim {
namespace {

JointSimulatorConfig everythingOn() {
  JointSimulatorConfig c = loadJointSimulatorConfig(defaultRigFile());
  UnmodelledEffectsConfig& e = c.effects;
  e.backlash.enabled = true;
  e.supplyPressureDrop.enabled = true;
  e.mountCompliance.enabled = true;
  e.pistonFriction.enabled = true;
  e.sensorErrors.enabled = true;
  e.transportDelay.enabled = true;
  e.resonance.enabled = true;
  e.lvdtNoise.enabled = true;
  c.contact.enabled = true;
  return c;
}

TEST(JointSimulatorAllocation, OneControlPeriodAllocatesNothing) {
  for (bool effects : {false, true}) {
    JointSimulator sim(effects ? everythingOn() : loadJointSimulatorConfig(defaultRigFile()));
    sim.reset(0.2);
    CommandFrame command;
    command.force = {120.0, -80.0};
    sim.stepControlPeriod(command);  // warm up outside the counter
    test::AllocationCounter guard;
    for (int k = 0; k < 200; ++k) {
      command.force[0] = k % 50 < 25 ? 120.0 : -120.0;
      sim.stepControlPeriod(command);
    }
    sim.reset(0.1);
    EXPECT_EQ(guard.allocations(), 0u) << (effects ? "effects on" : "nominal");
  }
}

TEST(JointSimulatorAllocation, SimulatedRigReadAndWriteAllocateNothing) {
  SimulatedRig rig(everythingOn(), 0.3);
  rig.arm();
  SensorFrame frame;
  CommandFrame command;
  command.force = {50.0, 50.0};
  test::AllocationCounter guard;
  for (int k = 0; k < 100; ++k) {
    rig.read(&frame);
    rig.write(command);
  }
  rig.safeState();
  rig.write(command);
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
}  // namespace rigbench::sim

#include <cmath>

#include <gtest/gtest.h>

#include "sim/simulatedRig.h"

namespace rigbench::sim {
namespace {

JointSimulatorConfig nominal() { return loadJointSimulatorConfig(defaultRigFile()); }

TEST(SimulatedRig, IsALockstepBackendNamedSim) {
  SimulatedRig rig(nominal(), 0.3);
  const RigInterface& base = rig;
  EXPECT_TRUE(base.lockstep());
  EXPECT_STREQ(base.name(), "sim");
}

TEST(SimulatedRig, EachWriteAdvancesExactlyOneControlPeriod) {
  SimulatedRig rig(nominal(), 0.3);
  ASSERT_EQ(rig.arm(), Status::Ok);
  SensorFrame f;
  ASSERT_EQ(rig.read(&f), Status::Ok);
  EXPECT_EQ(f.sequence, 0u);
  EXPECT_EQ(f.time, 0.0);
  for (int k = 1; k <= 3; ++k) {
    CommandFrame c;
    c.force = {10.0, -10.0};
    EXPECT_EQ(rig.write(c), Status::Ok);
    ASSERT_EQ(rig.read(&f), Status::Ok);
    EXPECT_EQ(f.sequence, static_cast<std::uint64_t>(k));
    EXPECT_NEAR(f.time, 1e-3 * k, 1e-12);
  }
  // Without a write the frame does not change.
  SensorFrame again;
  rig.read(&again);
  EXPECT_EQ(again.sequence, f.sequence);
  EXPECT_EQ(again.lvdt[0], f.lvdt[0]);
}

TEST(SimulatedRig, RefusesCommandsWhenDisarmedAndNonFiniteForces) {
  SimulatedRig rig(nominal(), 0.3);
  CommandFrame c;
  EXPECT_EQ(rig.write(c), Status::Error);  // not armed yet
  rig.arm();
  c.force = {std::nan(""), 0.0};
  EXPECT_EQ(rig.write(c), Status::InvalidInput);
  EXPECT_EQ(rig.simulator().controlTicks(), 0u);
  rig.disarm();
  c.force = {0.0, 0.0};
  EXPECT_EQ(rig.write(c), Status::Error);
  EXPECT_EQ(rig.read(nullptr), Status::InvalidInput);
}

TEST(SimulatedRig, SafeStateCommandsZeroForceUntilRearmed) {
  SimulatedRig rig(nominal(), 0.3);
  rig.arm();
  rig.safeState();
  CommandFrame c;
  c.force = {300.0, 300.0};
  for (int k = 0; k < 50; ++k) rig.write(c);
  EXPECT_EQ(rig.simulator().signals().forceCommand[0], 0.0);
  EXPECT_LT(std::abs(rig.simulator().signals().sensedForce[0]), 10.0);
  rig.arm();
  rig.write(c);
  EXPECT_EQ(rig.simulator().signals().forceCommand[0], 300.0);
}

}  // namespace
}  // namespace rigbench::sim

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

// --- Command modes and the simulated locked-piston fixture (issue 13) --------------------------

CommandFrame currents(double i1, double i2) {
  CommandFrame c;
  c.mode = CommandMode::ValveCurrent;
  c.valveCurrent = {i1, i2};
  return c;
}

TEST(SimulatedRig, RefusesValveCurrentsUnlessAPistonIsLocked) {
  SimulatedRig rig(nominal(), 0.3);
  rig.arm();
  EXPECT_GT(rig.valveCurrentLimit(), 0.0);
  EXPECT_EQ(rig.valveCurrentMissing(), "");
  EXPECT_EQ(rig.write(currents(0.0, 0.0)), Status::InvalidInput);  // the joint takes forces only
  EXPECT_EQ(rig.simulator().controlTicks(), 0u);
  ASSERT_EQ(rig.lockPistons(PistonLock{{true, false}}, nullptr), Status::Ok);
  EXPECT_TRUE(rig.pistonLock().locked[0]);
  EXPECT_EQ(rig.write(currents(std::nan(""), 0.0)), Status::InvalidInput);
  EXPECT_EQ(rig.write(currents(0.0, 0.0)), Status::Ok);
}

TEST(SimulatedRig, AValveCurrentIsAppliedAsCommandedToTheDriverResolutionAndClampedAtTheLimit) {
  const JointSimulatorConfig config = nominal();
  SimulatedRig rig(config, 0.3);
  rig.arm();
  ASSERT_EQ(rig.lockPistons(PistonLock{{true, true}}, nullptr), Status::Ok);
  const double limit = config.actuator.controller.currentLimit;
  const double q = config.actuator.controller.currentResolution;
  SensorFrame f;
  for (double i : {0.0123, -0.031, 0.2}) {
    for (int k = 0; k < 5; ++k) ASSERT_EQ(rig.write(currents(i, -i)), Status::Ok);
    ASSERT_EQ(rig.read(&f), Status::Ok);
    EXPECT_NEAR(f.valveCurrent[0], i, q / 2 + 1e-12) << i;
    EXPECT_NEAR(f.valveCurrent[1], -i, q / 2 + 1e-12) << i;
  }
  // Beyond the valves' saturation the rig clamps whatever the caller sent.
  rig.write(currents(5.0 * limit, -5.0 * limit));
  rig.read(&f);
  EXPECT_NEAR(f.valveCurrent[0], limit, q);
  EXPECT_NEAR(f.valveCurrent[1], -limit, q);
}

TEST(SimulatedRig, ALockedPistonStaysWithinTheLoadCellsDeflectionWhileTheArmDoesNotMove) {
  const JointSimulatorConfig config = nominal();
  SimulatedRig rig(config, 0.3);
  rig.arm();
  SensorFrame before;
  rig.read(&before);
  ASSERT_EQ(rig.lockPistons(PistonLock{{true, true}}, nullptr), Status::Ok);
  const double trim = config.actuator.controller.currentOffset;
  SensorFrame f;
  double largestForce = 0.0;
  for (int k = 0; k < 300; ++k) {
    rig.write(currents(trim + 0.03, trim));
    rig.read(&f);
    largestForce = std::max(largestForce, std::abs(f.force[0]));
  }
  // A locked piston moves only by the load cell's deflection F / k_s (within one LVDT count).
  const double ks = config.actuator.mechanics.sensorStiffness;
  const double q = config.actuator.sensors.lvdtResolution;
  EXPECT_GT(largestForce, 5.0);  // the current pushed against the fixture
  EXPECT_NEAR(f.lvdt[0] - before.lvdt[0], f.force[0] / ks, 1.5 * q);
  EXPECT_EQ(rig.simulator().signals().angle, 0.3);  // the joint was not stepped
}

TEST(SimulatedRig, FramesCountOnAcrossALockAndItsRelease) {
  SimulatedRig rig(nominal(), 0.3);
  rig.arm();
  CommandFrame c;
  SensorFrame f;
  std::uint64_t last = 0;
  double lastTime = 0.0;
  auto advance = [&](const CommandFrame& command, int n) {
    for (int k = 0; k < n; ++k) {
      ASSERT_EQ(rig.write(command), Status::Ok);
      ASSERT_EQ(rig.read(&f), Status::Ok);
      EXPECT_EQ(f.sequence, last + 1);
      EXPECT_NEAR(f.time, lastTime + 1e-3, 1e-9);
      last = f.sequence;
      lastTime = f.time;
    }
  };
  advance(c, 10);
  ASSERT_EQ(rig.lockPistons(PistonLock{{false, true}}, nullptr), Status::Ok);
  advance(currents(0.0, 0.0), 10);
  ASSERT_EQ(rig.lockPistons(PistonLock{}, nullptr), Status::Ok);
  EXPECT_FALSE(rig.locked());
  advance(c, 10);
  EXPECT_EQ(last, 30u);
}

TEST(SimulatedRig, TheSafeStateHoldsZeroForceAlsoAfterValveCurrents) {
  SimulatedRig rig(nominal(), 0.3);
  rig.arm();
  rig.lockPistons(PistonLock{{true, true}}, nullptr);
  for (int k = 0; k < 100; ++k) rig.write(currents(0.2, 0.2));
  rig.safeState();
  SensorFrame f;
  for (int k = 0; k < 400; ++k) rig.write(currents(0.2, 0.2));
  rig.read(&f);
  // The force loops hold zero force (lead-lag): a count or two of the load cell.
  EXPECT_LT(std::abs(f.force[0]), 2.0);
  EXPECT_LT(std::abs(f.force[1]), 2.0);
}

}  // namespace
}  // namespace rigbench::sim

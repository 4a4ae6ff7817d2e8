// Proves that the actuator-level command mode allocates nothing on the control thread: the direct
// command's evaluation (levels and PRBS), the simulated rig's locked pistons in valve-current mode,
// and whole control ticks of a valve-current run on the simulated rig.
#include <gtest/gtest.h>

#include "core/trajectory/step.h"
#include "hw/controlTick.h"
#include "hw/directCommand.h"
#include "sim/simulatedRig.h"

#include "support/allocationCounter.h"

namespace rigbench::hw {
namespace {

DirectCommand prbsOnTheValve(double trim) {
  DirectCommand d;
  d.enabled = true;
  d.mode = CommandMode::ValveCurrent;
  d.hold = {trim, trim};
  d.levels = {0.0, 0.005, -0.005};
  d.levelHoldS = 0.05;
  d.prbsAmplitude = 0.02;
  d.prbsStartS = 0.1;
  d.prbsDuration = 0.5;
  d.limit = 0.5;
  return d;
}

TEST(DirectCommandAllocation, EvaluatingTheCommandAllocatesNothing) {
  const DirectCommandSource source(prbsOnTheValve(-0.17));
  CommandFrame c;
  double sink = 0.0;
  rigbench::test::AllocationCounter guard;
  for (int k = 0; k < 2000; ++k) {
    source.command(1e-3 * k, &c);
    sink += c.valveCurrent[0];
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_NE(sink, 0.0);
}

TEST(DirectCommandAllocation, ValveCurrentTicksOnALockedSimulatedRigAllocateNothing) {
  const sim::JointSimulatorConfig config = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  sim::SimulatedRig rig(config, 0.3);
  ASSERT_EQ(rig.lockPistons(PistonLock{{true, true}}, nullptr), Status::Ok);  // setup: allocates
  const Step hold(0.0, 0.3, 0.3, 1.0);
  JointControlLawConfig lawConfig;
  JointControlLaw law(lawConfig, hold);
  SafetySupervisor supervisor(SupervisorLimits{}, rig);
  Telemetry telemetry;
  telemetry.addConsumer("recorder", 4096);
  ControlTick tick(law, supervisor, rig, telemetry);
  const DirectCommandSource source(prbsOnTheValve(config.actuator.controller.currentOffset));
  tick.setDirectCommand(&source);
  ASSERT_EQ(supervisor.arm(), Status::Ok);

  rigbench::test::AllocationCounter guard;
  tick.begin(0.0);
  Trip trip;
  for (std::uint64_t k = 0; k < 600 && !trip.tripped(); ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    trip = tick.step(t, t, k, false);
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_FALSE(trip.tripped()) << describe(trip);
}

}  // namespace
}  // namespace rigbench::hw

// Reading through the sensor correction (the run's backend with a sensor calibration in use)
// allocates nothing.
#include <gtest/gtest.h>

#include "core/calibration/sensorCorrection.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"
#include "sim/simulatedRig.h"

#include "support/allocationCounter.h"

namespace rigbench {
namespace {

TEST(SensorCorrectionAllocation, ReadAndWriteThroughTheCorrectedSimulatedRigAllocateNothing) {
  sim::SimulatedRig rig(sim::loadJointSimulatorConfig(sim::defaultRigFile()), 0.3);
  SensorCorrection c;
  c.lvdtGain = {1.03, 0.98};
  c.lvdtOffset = {0.0012, -0.0007};
  c.forceOffset = {4.2, -3.1};
  CorrectedRig corrected(rig, c);
  ASSERT_EQ(corrected.arm(), Status::Ok);
  SensorFrame frame;
  CommandFrame command;
  test::AllocationCounter guard;
  for (int k = 0; k < 200; ++k) {
    corrected.read(&frame);
    command.force = {100.0, 100.0};
    corrected.write(command);
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
}  // namespace rigbench

// Proves that the move to the start (hw::StartRamp, begun by the control thread at the first
// frame and sampled by the control law every tick) allocates nothing.
#include <cmath>

#include <gtest/gtest.h>

#include "core/trajectory/standardTrajectory.h"
#include "hw/startRamp.h"

#include "support/allocationCounter.h"

namespace rigbench {
namespace {

TEST(StartRampAllocation, BeginAndSampleAllocateNothing) {
  const LinearParabolicBlend standard = standardTrajectory();
  hw::StartRamp ramp(standard, 0.1);
  double sink = 0.0;
  test::AllocationCounter guard;
  ramp.begin(0.4);
  for (int k = 0; k < 10000; ++k) sink += ramp.sample(k * 1e-3).position;
  ramp.clear();
  sink += ramp.sample(0.5).velocity;
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace rigbench

// The Comedi backend's real-time calls (read, write, safeState) allocate nothing, on the success
// and the failure paths, over the scripted card of tests/hw/fakeDaqDevice.h.
#include <gtest/gtest.h>

#include "hw/comediRig.h"
#include "hw/fakeDaqDevice.h"

#include "support/allocationCounter.h"

namespace rigbench::hw {
namespace {

TEST(ComediRigAllocation, ReadWriteAndSafeStateAllocateNothing) {
  test::FakeDaqDevice card;
  DaqChannelMap map;
  map.valveCurrent[0] = {0, 4, 0, 0.1, 0.0};
  map.valveCurrent[1] = {0, 5, 0, 0.1, 0.0};
  ComediRig rig(map, card);
  ASSERT_EQ(rig.arm(), Status::Ok);
  SensorFrame frame;
  CommandFrame command;

  rigbench::test::AllocationCounter guard;
  for (int k = 0; k < 2000; ++k) {
    card.setInput(static_cast<unsigned>(k % 4), static_cast<std::uint32_t>(k % 4096));
    rig.read(&frame);
    command.force = {0.7 * k - 500.0, 1200.0 - k};  // clamps at both ends on the way
    rig.write(command);
    if (k == 1500) card.failReads(true);  // the failure paths too
    if (k == 1700) card.failWrites(true);
  }
  rig.safeState();
  card.failWrites(false);
  rig.safeState();
  rig.write(command);
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_GT(rig.clampedWrites(), 0u);
  EXPECT_GT(card.analogReads(), 2000u);
}

}  // namespace
}  // namespace rigbench::hw

// Proves that applying a gain change on the control thread allocates nothing.
#include <gtest/gtest.h>

#include "core/trajectory/step.h"
#include "hw/retuneChannel.h"

#include "support/allocationCounter.h"

namespace rigbench::hw {
namespace {

class RetuneAllocation : public ::testing::TestWithParam<ControllerKind> {};

TEST_P(RetuneAllocation, ApplyingQueuedChangesAllocatesNothing) {
  JointControlLawConfig config;
  config.controller = GetParam();
  const Step hold{0.0, 0.3, 0.3, 10.0};
  JointControlLaw law(config, hold);
  RetuneChannel channel(config);
  for (std::size_t i = 0; i < RetuneChannel::kSlots; ++i) {
    JointControlLawConfig next = channel.offered();
    next.pd.gains.kp += 10.0;
    next.pid.gains.ki += 5.0;
    next.hinf.spec.omegaA += 1.0;
    next.preloadN += 20.0;
    ASSERT_GT(channel.offer(next, nullptr), 0u);
  }
  int applied = 0;
  std::size_t allocations = 0;
  {
    test::AllocationCounter guard;
    applied = channel.applyPending(law, 100, 0.1);
    allocations = guard.allocations();
  }
  EXPECT_EQ(applied, static_cast<int>(RetuneChannel::kSlots));
  EXPECT_EQ(allocations, 0u);
  EXPECT_DOUBLE_EQ(law.config().preloadN, 20.0 * RetuneChannel::kSlots);
}

INSTANTIATE_TEST_SUITE_P(EveryController, RetuneAllocation,
                         ::testing::Values(ControllerKind::Pd, ControllerKind::RobustPid,
                                           ControllerKind::HInfLead));

}  // namespace
}  // namespace rigbench::hw

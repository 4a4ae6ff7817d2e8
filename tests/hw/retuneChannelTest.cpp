// Parameter changes while armed: checked on the operator's side, applied by the control thread at
// a tick boundary, reported back with the tick at which they took effect.
#include <string>

#include <gtest/gtest.h>

#include "core/trajectory/step.h"
#include "hw/retuneChannel.h"

namespace rigbench::hw {
namespace {

class RetuneChannelTest : public ::testing::Test {
 protected:
  JointControlLawConfig config;
  Step hold{0.0, 0.3, 0.3, 10.0};
  JointControlLaw law{config, hold};
  RetuneChannel channel{config};

  JointControlLawConfig withKp(double kp) const {
    JointControlLawConfig c = channel.offered();
    c.pd.gains.kp = kp;
    return c;
  }
};

TEST_F(RetuneChannelTest, AnOfferedChangeTakesEffectAtTheNextTickBoundaryAndIsReportedWithIt) {
  std::string error;
  const std::uint64_t id = channel.offer(withKp(900.0), &error);
  ASSERT_GT(id, 0u) << error;
  EXPECT_DOUBLE_EQ(law.config().pd.gains.kp, 632.0);  // nothing changes before the boundary
  RetuneRecord record;
  EXPECT_FALSE(channel.collectApplied(&record));

  EXPECT_EQ(channel.applyPending(law, 417, 0.417), 1);
  EXPECT_DOUBLE_EQ(law.config().pd.gains.kp, 900.0);
  ASSERT_TRUE(channel.collectApplied(&record));
  EXPECT_EQ(record.id, id);
  EXPECT_EQ(record.tick, 417u);
  EXPECT_DOUBLE_EQ(record.runTime, 0.417);
  EXPECT_EQ(channel.inFlight(), 0u);
  EXPECT_EQ(channel.applyPending(law, 418, 0.418), 0);  // applied once only
}

TEST_F(RetuneChannelTest, ChangesAreAppliedInTheOrderOffered) {
  const std::uint64_t first = channel.offer(withKp(700.0), nullptr);
  const std::uint64_t second = channel.offer(withKp(800.0), nullptr);
  ASSERT_GT(first, 0u);
  ASSERT_GT(second, first);
  EXPECT_EQ(channel.applyPending(law, 10, 0.01), 2);
  EXPECT_DOUBLE_EQ(law.config().pd.gains.kp, 800.0);
  RetuneRecord a, b;
  ASSERT_TRUE(channel.collectApplied(&a));
  ASSERT_TRUE(channel.collectApplied(&b));
  EXPECT_EQ(a.id, first);
  EXPECT_EQ(b.id, second);
}

TEST_F(RetuneChannelTest, AChangeOfWhatIsFixedForTheRunIsRefusedAndNothingIsQueued) {
  JointControlLawConfig next = channel.offered();
  next.controller = ControllerKind::HInfLead;
  std::string error;
  EXPECT_EQ(channel.offer(next, &error), 0u);
  EXPECT_NE(error.find("controller = pd -> hinf"), std::string::npos) << error;
  EXPECT_EQ(channel.inFlight(), 0u);
  EXPECT_EQ(channel.offered().controller, ControllerKind::Pd);
  EXPECT_EQ(channel.applyPending(law, 1, 0.001), 0);
}

TEST_F(RetuneChannelTest, InvalidGainsAreRefusedWithTheFieldAndValue) {
  std::string error;
  EXPECT_EQ(channel.offer(withKp(-5.0), &error), 0u);
  EXPECT_NE(error.find("kp = -5"), std::string::npos) << error;
}

TEST_F(RetuneChannelTest, WhenEverySlotIsInFlightOfferRefusesUntilAChangeIsCollected) {
  for (std::size_t i = 0; i < RetuneChannel::kSlots; ++i) {
    ASSERT_GT(channel.offer(withKp(640.0 + static_cast<double>(i)), nullptr), 0u);
  }
  std::string error;
  EXPECT_EQ(channel.offer(withKp(700.0), &error), 0u);
  EXPECT_NE(error.find("still waiting"), std::string::npos) << error;
  EXPECT_EQ(channel.applyPending(law, 5, 0.005), static_cast<int>(RetuneChannel::kSlots));
  // Applied but not collected: the slots are not the operator's yet.
  EXPECT_EQ(channel.offer(withKp(700.0), &error), 0u);
  RetuneRecord r;
  ASSERT_TRUE(channel.collectApplied(&r));
  EXPECT_GT(channel.offer(withKp(700.0), &error), 0u) << error;
}

}  // namespace
}  // namespace rigbench::hw

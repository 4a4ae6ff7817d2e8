// The telemetry fan-out: one ring per consumer, drops counted per consumer.
#include <gtest/gtest.h>

#include "hw/telemetry.h"

namespace rigbench::hw {
namespace {

TelemetrySample sampleAt(std::uint64_t tick) {
  TelemetrySample s;
  s.tick = tick;
  s.time = static_cast<double>(tick) * 1e-3;
  return s;
}

TEST(Telemetry, EveryConsumerGetsEverySampleInOrder) {
  Telemetry t;
  Telemetry::Ring& a = t.addConsumer("plot", 8);
  Telemetry::Ring& b = t.addConsumer("recorder", 8);
  for (std::uint64_t k = 0; k < 5; ++k) t.push(sampleAt(k));
  for (Telemetry::Ring* r : {&a, &b}) {
    TelemetrySample s;
    for (std::uint64_t k = 0; k < 5; ++k) {
      ASSERT_TRUE(r->tryPop(&s, 1));
      EXPECT_EQ(s.tick, k);
    }
    EXPECT_FALSE(r->tryPop(&s, 1));
  }
  EXPECT_EQ(t.drops(0), 0u);
  EXPECT_EQ(t.drops(1), 0u);
}

TEST(Telemetry, AFullRingDropsForThatConsumerOnly) {
  Telemetry t;
  Telemetry::Ring& slow = t.addConsumer("slow", 4);
  Telemetry::Ring& fast = t.addConsumer("fast", 4);
  TelemetrySample s;
  for (std::uint64_t k = 0; k < 10; ++k) {
    t.push(sampleAt(k));
    ASSERT_TRUE(fast.tryPop(&s, 1));  // the fast consumer keeps up
    EXPECT_EQ(s.tick, k);
  }
  EXPECT_EQ(t.drops(0), 6u);  // 4 kept, 6 dropped
  EXPECT_EQ(t.drops(1), 0u);
  ASSERT_TRUE(slow.tryPop(&s, 1));
  EXPECT_EQ(s.tick, 0u);  // the oldest samples are kept; the newest were dropped
  EXPECT_EQ(t.consumerName(0), "slow");
}

TEST(Telemetry, CapacityIsRoundedUpToAPowerOfTwo) {
  Telemetry t;
  EXPECT_EQ(t.addConsumer("plot", 1000).capacity(), 1024u);
}

TEST(Telemetry, RegistrationIsRefusedWhileSealedAndForBadArguments) {
  Telemetry t;
  EXPECT_THROW(t.addConsumer("", 8), std::invalid_argument);
  EXPECT_THROW(t.addConsumer("plot", 0), std::invalid_argument);
  t.seal(true);
  try {
    t.addConsumer("plot", 8);
    FAIL() << "expected std::logic_error";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("'plot'"), std::string::npos) << e.what();
  }
  t.seal(false);
  EXPECT_NO_THROW(t.addConsumer("plot", 8));
  EXPECT_EQ(t.consumerCount(), 1u);
}

TEST(Telemetry, PushWithoutConsumersDoesNothing) {
  Telemetry t;
  t.push(sampleAt(0));
  EXPECT_EQ(t.consumerCount(), 0u);
  EXPECT_EQ(t.drops(3), 0u);
}

}  // namespace
}  // namespace rigbench::hw

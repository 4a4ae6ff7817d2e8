#include <cstdint>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/spscRing.h"

namespace rigbench {
namespace {

TEST(SpscRing, RejectsACapacityThatIsNotAPowerOfTwo) {
  EXPECT_THROW(SpscRing<double>(0), std::invalid_argument);
  EXPECT_THROW(SpscRing<double>(1), std::invalid_argument);
  try {
    SpscRing<double> ring(12);
    FAIL() << "12 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("capacity = 12"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(SpscRing<double>(16));
  EXPECT_EQ(SpscRing<double>::roundUpCapacity(33), 64u);
}

TEST(SpscRing, BlocksComeOutWholeAndInOrderAcrossTheWrap) {
  SpscRing<int> ring(8);
  int out[3] = {};
  for (int round = 0; round < 10; ++round) {  // indices wrap several times
    const int block[3] = {3 * round, 3 * round + 1, 3 * round + 2};
    ASSERT_TRUE(ring.tryPush(block, 3));
    ASSERT_EQ(ring.size(), 3u);
    ASSERT_TRUE(ring.tryPop(out, 3));
    EXPECT_EQ(out[0], 3 * round);
    EXPECT_EQ(out[2], 3 * round + 2);
  }
  EXPECT_FALSE(ring.tryPop(out, 1));
  EXPECT_EQ(ring.drops(), 0u);
}

TEST(SpscRing, AFullRingRefusesTheWholeBlockAndCountsADrop) {
  SpscRing<int> ring(8);
  const int block[3] = {1, 2, 3};
  EXPECT_TRUE(ring.tryPush(block, 3));
  EXPECT_TRUE(ring.tryPush(block, 3));
  EXPECT_FALSE(ring.tryPush(block, 3));  // 2 free slots only: nothing is written
  EXPECT_EQ(ring.size(), 6u);
  EXPECT_EQ(ring.drops(), 1u);
  EXPECT_FALSE(ring.tryPush(block, 9));  // larger than the ring
  EXPECT_EQ(ring.drops(), 2u);
  int out[6];
  EXPECT_FALSE(ring.tryPop(out, 7));  // not that many: nothing is taken
  EXPECT_TRUE(ring.tryPop(out, 6));
  EXPECT_EQ(out[3], 1);
}

TEST(SpscRing, AProducerAndAConsumerThreadTransferEveryFrameInOrder) {
  constexpr std::uint64_t kFrames = 200000;
  constexpr std::size_t kWidth = 4;
  SpscRing<std::uint64_t> ring(64);  // small, so both full and empty states occur often
  std::thread producer([&] {
    std::uint64_t frame[kWidth];
    for (std::uint64_t i = 0; i < kFrames;) {
      for (std::size_t c = 0; c < kWidth; ++c) frame[c] = i * kWidth + c;
      if (ring.tryPush(frame, kWidth)) ++i;
    }
  });
  std::uint64_t frame[kWidth];
  std::uint64_t expected = 0;
  bool inOrder = true;
  while (expected < kFrames * kWidth) {
    if (!ring.tryPop(frame, kWidth)) continue;
    for (std::size_t c = 0; c < kWidth; ++c) inOrder = inOrder && frame[c] == expected++;
  }
  producer.join();
  EXPECT_TRUE(inOrder);
  EXPECT_EQ(ring.size(), 0u);
}

}  // namespace
}  // namespace rigbench

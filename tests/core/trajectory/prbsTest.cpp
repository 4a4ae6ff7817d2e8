#include <cmath>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/trajectory/prbs.h"

namespace rigbench {
namespace {

TEST(Prbs, SameSeedGivesTheSameSequence) {
  const Prbs a(0.2, 0.05, 0.01, 10, 0x155u, 5.0);
  const Prbs b(0.2, 0.05, 0.01, 10, 0x155u, 5.0);
  for (double t = 0.0; t <= 5.0; t += 0.0037) {
    EXPECT_EQ(a.sample(t).position, b.sample(t).position) << t;
  }
}

TEST(Prbs, DifferentSeedsGiveShiftedCopiesOfTheSameMaximalSequence) {
  const Prbs a(0.0, 1.0, 1.0, 7, 1u, 200.0);
  const Prbs b(0.0, 1.0, 1.0, 7, 0x5Au, 200.0);
  bool differs = false;
  bool shifted = false;
  const std::uint64_t n = a.sequenceLength();
  for (std::uint64_t shift = 0; shift < n; ++shift) {
    bool same = true;
    for (std::uint64_t k = 0; k < n && same; ++k) same = a.bit(k + shift) == b.bit(k);
    shifted = shifted || same;
  }
  for (std::uint64_t k = 0; k < n; ++k) differs = differs || a.bit(k) != b.bit(k);
  EXPECT_TRUE(differs);
  EXPECT_TRUE(shifted);
}

TEST(Prbs, EveryRegisterLengthGivesAMaximalLengthSequence) {
  // An m-sequence of an n-bit register has period 2^n - 1 and shows every non-zero n-bit window
  // exactly once per period (hence 2^(n-1) ones and 2^(n-1) - 1 zeros).
  for (int n = 2; n <= 20; ++n) {
    const Prbs prbs(0.0, 1.0, 1.0, n, 1u, 1.0);
    const std::uint64_t length = (std::uint64_t{1} << n) - 1;
    ASSERT_EQ(prbs.sequenceLength(), length);
    std::vector<int> seen(std::size_t{1} << n, 0);
    int ones = 0;
    for (std::uint64_t k = 0; k < length; ++k) {
      std::uint32_t window = 0;
      for (int i = 0; i < n; ++i) window = (window << 1) | (prbs.bit(k + i) > 0 ? 1u : 0u);
      ++seen[window];
      ones += prbs.bit(k) > 0 ? 1 : 0;
    }
    EXPECT_EQ(seen[0], 0) << n;
    for (std::size_t w = 1; w < seen.size(); ++w) EXPECT_EQ(seen[w], 1) << n << " window " << w;
    EXPECT_EQ(ones, 1 << (n - 1)) << n;
  }
}

TEST(Prbs, HoldsEachBitForOneBitPeriodAroundTheOffset) {
  const Prbs prbs(0.3, 0.05, 0.02, 9, 7u, 10.0);
  for (int k = 0; k < 300; ++k) {
    const double expected = 0.3 + 0.05 * prbs.bit(static_cast<std::uint64_t>(k));
    for (double fraction : {0.01, 0.5, 0.99}) {
      const TrajectorySample s = prbs.sample((k + fraction) * 0.02);
      EXPECT_DOUBLE_EQ(s.position, expected) << k;
      EXPECT_EQ(s.velocity, 0.0);
      EXPECT_EQ(s.acceleration, 0.0);
    }
  }
  EXPECT_EQ(prbs.sample(-1.0).position, 0.3);
  EXPECT_EQ(prbs.sample(10.5).position, 0.3);
}

TEST(Prbs, ZeroSeedAndOutOfRangeRegisterAreRejectedNamingThem) {
  try {
    Prbs(0.0, 1.0, 0.01, 8, 0x100u, 1.0);  // low 8 bits all zero
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("Prbs.seed = 256"));
  }
  try {
    Prbs(0.0, 1.0, 0.01, 40, 1u, 1.0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("Prbs.registerLength = 40"));
  }
  EXPECT_THROW(Prbs(0.0, 1.0, 0.0, 8, 1u, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench

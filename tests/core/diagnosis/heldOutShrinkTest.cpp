#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "core/diagnosis/heldOutShrink.h"

namespace rigbench::diagnosis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Two channels carry the gap (0.20 -> 0.05, 0.10 -> 0.05), four sit at the noise (0.02 both).
TEST(HeldOutShrink, TheLocalisedShrinkIsTakenOverTheGapChannelsOnlyAndTheAllChannelMeanBesideIt) {
  std::vector<ChannelNrmsePair> c = {{0.20, 0.05, true},  {0.10, 0.05, true},  {0.02, 0.02, false},
                                     {0.02, 0.02, false}, {0.02, 0.02, false}, {0.02, 0.02, false}};
  const HeldOutShrink r = heldOutShrink(c);
  EXPECT_EQ(r.compared, 6);
  EXPECT_EQ(r.localised, 2);
  // Localised: mean 0.15 -> 0.05, shrink 2/3.
  EXPECT_NEAR(r.nrmseBeforeLocalised, 0.15, 1e-15);
  EXPECT_NEAR(r.nrmseAfterLocalised, 0.05, 1e-15);
  EXPECT_NEAR(r.shrinkLocalised, 2.0 / 3.0, 1e-14);
  // All channels: (0.30 + 0.08) / 6 -> (0.10 + 0.08) / 6, shrink 1 - 0.18 / 0.38.
  EXPECT_NEAR(r.nrmseBeforeAll, 0.38 / 6.0, 1e-15);
  EXPECT_NEAR(r.nrmseAfterAll, 0.18 / 6.0, 1e-15);
  EXPECT_NEAR(r.shrinkAll, 1.0 - 0.18 / 0.38, 1e-14);
  EXPECT_TRUE(r.shrinkIsLocalised);
  EXPECT_EQ(r.shrink, r.shrinkLocalised);
}

TEST(HeldOutShrink, ALocalisedChannelTheEffectMadeWorseCountsAgainstTheShrink) {
  // The selection is by the nominal residual: a localised channel the augmented model worsens
  // stays in (0.10 -> 0.02 and 0.10 -> 0.14: mean 0.10 -> 0.08, shrink 20 %).
  const HeldOutShrink r =
      heldOutShrink({{0.10, 0.02, true}, {0.10, 0.14, true}, {0.03, 0.01, false}});
  EXPECT_NEAR(r.shrinkLocalised, 0.2, 1e-14);
  EXPECT_NEAR(r.shrink, 0.2, 1e-14);
}

TEST(HeldOutShrink, WithNothingLocalisedTheHeadlineIsTheAllChannelShrink) {
  const HeldOutShrink r = heldOutShrink({{0.04, 0.03, false}, {0.02, 0.01, false}});
  EXPECT_EQ(r.localised, 0);
  EXPECT_TRUE(std::isnan(r.shrinkLocalised));
  EXPECT_FALSE(r.shrinkIsLocalised);
  EXPECT_NEAR(r.shrink, 1.0 - 0.04 / 0.06, 1e-14);
}

TEST(HeldOutShrink, NonFiniteChannelsAreLeftOutAndAnEmptySetGivesNaN) {
  const HeldOutShrink r = heldOutShrink({{kNaN, 0.1, true}, {0.1, kNaN, true}, {0.2, 0.1, true}});
  EXPECT_EQ(r.compared, 1);
  EXPECT_NEAR(r.shrink, 0.5, 1e-15);
  const HeldOutShrink empty = heldOutShrink({});
  EXPECT_EQ(empty.compared, 0);
  EXPECT_TRUE(std::isnan(empty.shrink));
}

}  // namespace
}  // namespace rigbench::diagnosis

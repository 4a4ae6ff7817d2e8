#include <cmath>

#include <gtest/gtest.h>

#include "core/control/contactDetector.h"

namespace rigbench {
namespace {

TEST(ContactDetector, AForceJumpAboveTheThresholdBetweenTwoSamplesIsContact) {
  ContactDetector d;
  EXPECT_FALSE(d.update(50.0, 0.000));
  EXPECT_FALSE(d.update(59.0, 0.001));  // 9 N: below 10 N
  EXPECT_TRUE(d.update(70.5, 0.002));   // 11.5 N
  EXPECT_DOUBLE_EQ(d.detectionTime(), 0.002);
  EXPECT_TRUE(d.update(70.5, 0.003));  // latched
}

TEST(ContactDetector, SlowRampsOfAnySizeAreNotContact) {
  ContactDetector d;
  for (int k = 0; k < 1000; ++k) EXPECT_FALSE(d.update(0.5 * k, k * 1e-3));
}

TEST(ContactDetector, NanSamplesNeitherTriggerNorResetTheReference) {
  ContactDetector d;
  d.update(0.0, 0.0);
  EXPECT_FALSE(d.update(std::nan(""), 0.001));
  EXPECT_TRUE(d.update(20.0, 0.002));
}

TEST(ContactDetector, InvalidConfigurationIsRefused) {
  EXPECT_THROW(ContactDetector(ContactDetectorConfig{-1.0, 2}), std::invalid_argument);
  EXPECT_THROW(ContactDetector(ContactDetectorConfig{10.0, 3}), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench

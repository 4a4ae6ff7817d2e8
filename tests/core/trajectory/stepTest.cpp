#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/trajectory/step.h"

namespace rigbench {
namespace {

TEST(Step, JumpsFromTheFirstToTheSecondValueAtTheStepTime) {
  const Step step(1.0, 0.2, 0.4, 3.0);
  EXPECT_EQ(step.sample(0.0).position, 0.2);
  EXPECT_EQ(step.sample(0.999999).position, 0.2);
  EXPECT_EQ(step.sample(1.0).position, 0.4);
  EXPECT_EQ(step.sample(2.5).position, 0.4);
  EXPECT_EQ(step.sample(1.0).velocity, 0.0);
  EXPECT_EQ(step.sample(1.0).acceleration, 0.0);
  EXPECT_EQ(step.duration(), 3.0);
}

TEST(Step, DurationBeforeTheStepIsRejectedNamingIt) {
  try {
    Step(2.0, 0.0, 1.0, 1.0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(),
                ::testing::HasSubstr("Step.duration = 1: must be finite and >= stepTime"));
  }
}

}  // namespace
}  // namespace rigbench

// The overshoot of J10's force regulation (sim/jointExperiments.h, regulationOvershoot): a step
// response's overshoot measured from where the regulator starts, the force at detection, against
// closed-form cases. docs/model.md section 5 (J10) and 7.5.
#include <gtest/gtest.h>

#include "sim/jointExperiments.h"

namespace rigbench::sim {
namespace {

TEST(RegulationOvershoot, FromRestItIsThePeakAboveTheSetPointOverTheSetPointAsForA12) {
  // 0 -> 10 N peaking at 16 N: (16 - 10) / 10, the rule of a step from zero (A12's 16 %).
  const RegulationOvershoot o = regulationOvershoot(0.0, 16.0, 0.0, 10.0);
  EXPECT_DOUBLE_EQ(o.step, 10.0);
  EXPECT_DOUBLE_EQ(o.overshoot, 0.6);
}

TEST(RegulationOvershoot, FromAForceAboveTheSetPointItIsTheDipBelowItOverTheStepDown) {
  // Detected at 19.56 N, regulated to 10 N, lowest 6.55 N: (10 - 6.55) / 9.56 = 0.3609; the
  // peak before the force turns (20.2 N) lies on the start's side and is no overshoot.
  const RegulationOvershoot o = regulationOvershoot(19.56, 20.21, 6.55, 10.0);
  EXPECT_DOUBLE_EQ(o.step, 10.0 - 19.56);
  EXPECT_NEAR(o.overshoot, 3.45 / 9.56, 1e-12);
}

TEST(RegulationOvershoot, AResponseThatNeverPassesTheSetPointHasNone) {
  EXPECT_DOUBLE_EQ(regulationOvershoot(18.0, 18.5, 10.5, 10.0).overshoot, 0.0);
  EXPECT_DOUBLE_EQ(regulationOvershoot(2.0, 9.9, 2.0, 10.0).overshoot, 0.0);
}

TEST(RegulationOvershoot, AStartWithinOneNewtonOfTheSetPointIsMeasuredAgainstOneNewton) {
  // 10.4 N at detection, dips to 9.2 N: 0.8 N against the 1 N floor, not against 0.4 N.
  EXPECT_NEAR(regulationOvershoot(10.4, 10.4, 9.2, 10.0).overshoot, 0.8, 1e-12);
  EXPECT_NEAR(regulationOvershoot(9.5, 11.5, 9.5, 10.0).overshoot, 1.5, 1e-12);
}

}  // namespace
}  // namespace rigbench::sim

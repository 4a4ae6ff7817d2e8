// The joint reproduction targets that run fast (a few seconds in all): J1, J2, J3, J6, J9, J11. The
// whole set J1-J11 runs in jointTargetsSlowTest.cpp (suite JointTargetsSlow).
#include <gtest/gtest.h>

#include "sim/jointExperiments.h"

namespace rigbench::sim {
namespace {

JointSimulatorConfig nominal() { return loadJointSimulatorConfig(defaultRigFile()); }

void expectPass(const JointExperiment& e) {
  EXPECT_TRUE(e.target.pass) << e.target.id << " " << e.target.what << ": " << e.target.value
                             << " not in [" << e.target.low << ", " << e.target.high << "]; "
                             << e.target.note;
  EXPECT_FALSE(e.runs.empty());
  for (const JointRun& r : e.runs) {
    EXPECT_FALSE(r.label.empty());
    EXPECT_GT(r.samples.size(), 100u);
  }
}

TEST(JointTargets, J1PdTracksTheStandardTrajectoryBestOfTheThreeControllers) {
  expectPass(targetJ1(nominal()));
}

TEST(JointTargets, J2InfinityNormForcesAreEqualInMagnitudeAndTrackLikeTheTwoNorm) {
  expectPass(targetJ2(nominal()));
}

TEST(JointTargets, J3FiftyNewtonPreloadAlongTheArmNeverChangesSign) {
  expectPass(targetJ3(nominal()));
}

TEST(JointTargets, J6PidWithAFifthOfTheInertiaAndNoFeedforwardIsNearlyUnstable) {
  expectPass(targetJ6(nominal()));
}

TEST(JointTargets, J9ContactIsNeverLostAndPdPeakForceIsSeveralTimesHInf) {
  const JointExperiment e = targetJ9(nominal());
  expectPass(e);
  // docs/model.md section 5: the control forces, PD at the 900 N command limit (the thesis:
  // "actuator 2 saturates") against H-inf's 237.4 N: 3.79 ("about five times smaller").
  EXPECT_NEAR(e.target.value, 900.0 / 237.4, 0.1) << e.target.note;
}

TEST(JointTargets, J11PdAngleLoopFollowsTheIdealDesignWithinTwoDecibels) {
  expectPass(targetJ11(nominal()));
}

}  // namespace
}  // namespace rigbench::sim

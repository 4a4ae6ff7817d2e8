#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/calibration/posePlan.h"

namespace rigbench {
namespace {

TEST(PosePlan, PosesSpanTheRangeWithADwellEachAndAWindowAtItsEnd) {
  PoseProcedureSettings s;  // M = 50 over [0.05, 0.8] rad
  const PosePlan plan = planPoses(s);
  ASSERT_EQ(plan.angles.size(), 50u);
  EXPECT_DOUBLE_EQ(plan.angles.front(), 0.05);
  EXPECT_DOUBLE_EQ(plan.angles.back(), 0.80);
  ASSERT_EQ(plan.viaTimes.size(), 101u);  // start + arrive and leave per pose
  EXPECT_DOUBLE_EQ(plan.viaAngles.front(), 0.0);
  // The first move, 0.05 rad from rest at 0, at 0.1 rad/s: 0.5 s; then 49 moves of 0.4 s.
  EXPECT_NEAR(plan.duration, 0.5 + 49 * 0.4 + 50 * 0.6, 1e-12);
  for (std::size_t k = 0; k < 50; ++k) {
    EXPECT_DOUBLE_EQ(plan.viaAngles[1 + 2 * k], plan.angles[k]);       // held from arrive ...
    EXPECT_DOUBLE_EQ(plan.viaAngles[2 + 2 * k], plan.angles[k]);       // ... to leave
    EXPECT_NEAR(plan.windowEnd[k] - plan.windowStart[k], 0.1, 1e-12);  // 100 samples at 1 kHz
    EXPECT_GT(plan.windowStart[k], plan.viaTimes[1 + 2 * k]);
    EXPECT_LT(plan.windowEnd[k], plan.viaTimes[2 + 2 * k]);
  }
}

TEST(PosePlan, AFarStartAndFewPosesGetMovesLongEnoughForTheBlends) {
  PoseProcedureSettings s;
  s.poses = 6;
  s.startAngle = 0.6;  // the arm rests far from the first pose
  const PosePlan plan = planPoses(s);
  // 0.55 rad at most 0.1 rad/s: 5.5 s; then 0.15 rad moves need 2.5 sqrt(0.15 / 4) = 0.48 s.
  EXPECT_NEAR(plan.viaTimes[1], 5.5, 1e-12);
  EXPECT_NEAR(plan.viaTimes[3] - plan.viaTimes[2], 2.5 * std::sqrt(0.15 / 4.0), 1e-12);
}

TEST(PosePlan, ADwellTooShortForTheAveragingIsRefusedWithTheNumbers) {
  PoseProcedureSettings s;
  s.dwellTime = 0.2;
  std::string error;
  EXPECT_FALSE(s.isValid(&error));
  EXPECT_NE(error.find("PoseProcedureSettings.dwellTime = 0.2"), std::string::npos) << error;
  EXPECT_NE(error.find("0.25 s"), std::string::npos) << error;
  s = PoseProcedureSettings{};
  s.lowAngle = -0.1;
  EXPECT_THROW(planPoses(s), std::invalid_argument);
}

TEST(PosePlan, DwellAveragesAreTheMeansOfTheLastSamplesOfEachWindow) {
  PoseProcedureSettings s;
  s.poses = 6;
  const PosePlan plan = planPoses(s);
  std::vector<double> t, a, b;
  for (int i = 0; i * 1e-3 < plan.duration; ++i) {
    t.push_back(i * 1e-3);
    // Alternating +-1 um about a level that is 1 mm per pose: the mean is the level exactly.
    int pose = 0;
    while (pose + 1 < 6 && t.back() > plan.viaTimes[2 + 2 * pose]) ++pose;
    const double sign = (i % 2 == 0) ? 1.0 : -1.0;
    a.push_back(1e-3 * pose + 1e-6 * sign);
    b.push_back(-2e-3 * pose - 1e-6 * sign);
  }
  const DwellAverages d = averageDwells(plan, t, a, b, 100);
  ASSERT_EQ(d.poses.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(d.poses[static_cast<std::size_t>(k)].rho1m, 1e-3 * k, 1e-12);
    EXPECT_NEAR(d.poses[static_cast<std::size_t>(k)].rho2m, -2e-3 * k, 1e-12);
    // +-1 um alternating, 100 samples: std sqrt(100/99) um.
    EXPECT_NEAR(d.spread1[static_cast<std::size_t>(k)], 1e-6 * std::sqrt(100.0 / 99.0), 1e-12);
  }
}

TEST(PosePlan, ARunThatEndedEarlyNamesThePoseWithoutSamples) {
  PoseProcedureSettings s;
  s.poses = 6;
  const PosePlan plan = planPoses(s);
  std::vector<double> t, a;
  for (int i = 0; i * 1e-3 < 2.9; ++i) {  // stops inside pose 3's window [2.85, 2.95) s
    t.push_back(i * 1e-3);
    a.push_back(0.0);
  }
  try {
    averageDwells(plan, t, a, a, 100);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pose 3 ("), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("samples, 100 needed"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rigbench

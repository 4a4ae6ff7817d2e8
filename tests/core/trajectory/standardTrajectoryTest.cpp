#include <cmath>

#include <gtest/gtest.h>

#include "core/allocation/forceAllocation.h"
#include "core/kinematics/jointKinematics.h"
#include "core/trajectory/standardTrajectory.h"

namespace rigbench {
namespace {

TEST(StandardTrajectory, GoesFromZeroToHalfARadianAndBackWithin2_5Seconds) {
  const LinearParabolicBlend s = standardTrajectory();
  EXPECT_EQ(s.sample(0.0).position, 0.0);
  EXPECT_NEAR(s.sample(1.125).position, 0.5, 1e-12);  // middle of the dwell
  EXPECT_EQ(s.sample(1.125).velocity, 0.0);
  EXPECT_NEAR(s.sample(2.25).position, 0.0, 1e-12);
  EXPECT_LE(s.duration(), 2.5);
  double highest = 0.0;
  for (double t = 0.0; t <= 2.5; t += 1e-3) highest = std::fmax(highest, s.sample(t).position);
  EXPECT_NEAR(highest, 0.5, 1e-12);
}

TEST(StandardTrajectory, BlendsAt10RadPerSecondSquaredAndMatchesTheDocumentedSpeed) {
  // First segment (Craig eq. 7.28): t1 = 1 - sqrt(1 - 2 (0.5) / 10), v = 0.5 / (1 - t1 / 2).
  const LinearParabolicBlend s = standardTrajectory();
  const double t1 = 1.0 - std::sqrt(1.0 - 2.0 * 0.5 / 10.0);
  EXPECT_NEAR(s.peakVelocity(), 0.5 / (1.0 - 0.5 * t1), 1e-12);
  EXPECT_NEAR(s.peakVelocity(), 0.513, 5e-4);
  double peakAcceleration = 0.0;
  for (double t = 0.0; t <= 2.5; t += 1e-4) {
    peakAcceleration = std::fmax(peakAcceleration, std::fabs(s.sample(t).acceleration));
  }
  EXPECT_EQ(peakAcceleration, 10.0);
}

TEST(StandardTrajectory, ActuatorSpeedsAndForcesStayWithinTheDocumentedBounds) {
  const JointGeometry g = JointGeometry::thesisTable31();
  const LinearParabolicBlend s = standardTrajectory();
  double speed = 0.0, force = 0.0;
  for (double t = 0.0; t <= 2.5; t += 1e-4) {
    const TrajectorySample x = s.sample(t);
    const Eigen::Vector2d J = jacobian(g, x.position);
    Eigen::Vector2d f;
    ASSERT_EQ(minimumTwoNorm(J, 0.71 * x.acceleration, &f), Status::Ok);
    speed = std::fmax(speed, (J * x.velocity).cwiseAbs().maxCoeff());
    force = std::fmax(force, f.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(speed, 0.024);
  EXPECT_GT(speed, 0.020);
  EXPECT_LT(force, 200.0);
  EXPECT_GT(force, 100.0);
}

}  // namespace
}  // namespace rigbench

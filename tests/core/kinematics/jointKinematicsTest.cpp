#include <cmath>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "core/kinematics/jointKinematics.h"

namespace rigbench {
namespace {

const JointGeometry kThesis = JointGeometry::thesisTable31();

// Independent construction of the joint (Fig. 3.3): axis at the origin, pivot 1 on the x axis at
// lambda1, pivot 2 at angle psi and distance lambda2, arm tip at r (cos gamma, sin gamma).
struct Points {
  Eigen::Vector2d pivot1, pivot2, tip;
};
Points construct(const JointGeometry& g, double gamma) {
  return {Eigen::Vector2d(g.lambda1(), 0.0),
          g.lambda2() * Eigen::Vector2d(std::cos(g.psi), std::sin(g.psi)),
          g.r * Eigen::Vector2d(std::cos(gamma), std::sin(gamma))};
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

TEST(InverseKinematics, LengthsAreTheDistancesFromPivotsToArmTip) {
  for (double gamma = -1.0; gamma <= 1.6; gamma += 0.01) {
    const Points p = construct(kThesis, gamma);
    const Eigen::Vector2d rho = inverseKinematics(kThesis, gamma);
    EXPECT_NEAR(rho(0), (p.tip - p.pivot1).norm(), 1e-15) << gamma;
    EXPECT_NEAR(rho(1), (p.tip - p.pivot2).norm(), 1e-15) << gamma;
  }
}

TEST(InverseKinematics, EachActuatorIsShortestAtItsSingularAngle) {
  // At gamma = 0 the arm points at pivot 1: rho1 = lambda1 - r = k1; likewise rho2 = k2 at psi.
  EXPECT_NEAR(inverseKinematics(kThesis, 0.0)(0), kThesis.k1, 1e-15);
  EXPECT_NEAR(inverseKinematics(kThesis, kThesis.psi)(1), kThesis.k2, 1e-15);
}

TEST(DirectKinematics, RoundTripIsBelow1e12RadOverTheWorkspaceX10) {
  double worst = 0.0;
  for (int k = 0; k <= 10000; ++k) {
    const double gamma = -0.2 + 1.0 * k / 10000.0;
    DirectKinematicsResult result;
    ASSERT_EQ(directKinematics(kThesis, inverseKinematics(kThesis, gamma), &result), Status::Ok);
    worst = std::fmax(worst, std::fabs(result.gamma - gamma));
  }
  EXPECT_LT(worst, 1e-12);
  std::ostringstream value;
  value << worst;
  RecordProperty("X10_worst_round_trip_rad", value.str());
}

TEST(DirectKinematics, RoundTripHoldsAroundTheWholeReportedRange) {
  // (psi - pi, pi): away from the two ends, where both arccos arguments approach -1.
  for (double gamma = kThesis.psi - M_PI + 0.01; gamma < M_PI - 0.01; gamma += 0.001) {
    DirectKinematicsResult result;
    ASSERT_EQ(directKinematics(kThesis, inverseKinematics(kThesis, gamma), &result), Status::Ok);
    EXPECT_NEAR(result.gamma, gamma, 1e-10) << gamma;
  }
}

TEST(DirectKinematics, UsesTheLongerActuatorsEquation) {
  DirectKinematicsResult result;
  // gamma = 0.6 is near pivot 2: rho1 > rho2, eq. 3.3.
  ASSERT_EQ(directKinematics(kThesis, inverseKinematics(kThesis, 0.6), &result), Status::Ok);
  EXPECT_EQ(result.sensorUsed, 1);
  // gamma = 0 is near pivot 1: rho1 < rho2, eq. 3.4.
  ASSERT_EQ(directKinematics(kThesis, inverseKinematics(kThesis, 0.0), &result), Status::Ok);
  EXPECT_EQ(result.sensorUsed, 2);
  ASSERT_EQ(directKinematics(kThesis, inverseKinematics(kThesis, -0.2), &result), Status::Ok);
  EXPECT_EQ(result.sensorUsed, 2);
}

TEST(DirectKinematics, RedundantSensorResolvesTheArccosSign) {
  // +-gamma give the same rho1; only rho2 tells them apart (and likewise psi -+ a for rho2).
  for (double gamma : {0.5, -0.5, 0.7, -0.7, 1.2, -1.2}) {
    DirectKinematicsResult result;
    ASSERT_EQ(directKinematics(kThesis, inverseKinematics(kThesis, gamma), &result), Status::Ok);
    EXPECT_NEAR(result.gamma, gamma, 1e-12) << gamma;
  }
  for (double a : {0.3, 0.9, 1.5}) {
    for (double gamma : {kThesis.psi - a, kThesis.psi + a}) {
      DirectKinematicsResult result;
      ASSERT_EQ(directKinematics(kThesis, inverseKinematics(kThesis, gamma), &result), Status::Ok);
      EXPECT_NEAR(result.gamma, gamma, 1e-12) << gamma;
    }
  }
}

TEST(DirectKinematics, SingularConfigurationsAreSolvedByTheOtherSensor) {
  DirectKinematicsResult result;
  ASSERT_EQ(directKinematics(kThesis, inverseKinematics(kThesis, 0.0), &result), Status::Ok);
  EXPECT_EQ(result.sensorUsed, 2);
  EXPECT_NEAR(result.gamma, 0.0, 1e-12);
  ASSERT_EQ(directKinematics(kThesis, inverseKinematics(kThesis, kThesis.psi), &result),
            Status::Ok);
  EXPECT_EQ(result.sensorUsed, 1);
  EXPECT_NEAR(result.gamma, kThesis.psi, 1e-12);
}

TEST(DirectKinematics, NoiseBelowTheSingularLengthOfTheRedundantSensorIsHarmless) {
  // At gamma = 0 rho1 is at its minimum k1; 10 um of noise makes it unreachable, but actuator 1
  // only picks the branch there.
  Eigen::Vector2d rho = inverseKinematics(kThesis, 0.0);
  rho(0) -= 1e-5;
  DirectKinematicsResult result;
  ASSERT_EQ(directKinematics(kThesis, rho, &result), Status::Ok);
  EXPECT_NEAR(result.gamma, 0.0, 1e-12);
}

TEST(DirectKinematics, NanOrInfiniteLengthsAreInvalidInputAndLeaveTheOutputUntouched) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& rho :
       {Eigen::Vector2d(nan, 0.23), Eigen::Vector2d(0.23, nan), Eigen::Vector2d(inf, 0.23),
        Eigen::Vector2d(0.23, -inf), Eigen::Vector2d(0.0, 0.23), Eigen::Vector2d(0.23, -0.1)}) {
    DirectKinematicsResult result{42.0, 7};
    EXPECT_EQ(directKinematics(kThesis, rho, &result), Status::InvalidInput) << rho.transpose();
    EXPECT_EQ(result.gamma, 42.0);
    EXPECT_EQ(result.sensorUsed, 7);
  }
  EXPECT_EQ(directKinematics(kThesis, Eigen::Vector2d(0.23, 0.23), nullptr), Status::InvalidInput);
}

TEST(DirectKinematics, LengthsNoAngleReachesAreInvalidInput) {
  // Longest possible rho1 is lambda1 + r; beyond it (as the longer sensor) nothing fits.
  const Eigen::Vector2d tooLong(kThesis.lambda1() + kThesis.r + 1e-4, 0.23);
  DirectKinematicsResult result;
  EXPECT_EQ(directKinematics(kThesis, tooLong, &result), Status::InvalidInput);
  // rho2 as the longer sensor, beyond lambda2 + r.
  EXPECT_EQ(directKinematics(kThesis, Eigen::Vector2d(0.23, kThesis.lambda2() + kThesis.r + 1e-4),
                             &result),
            Status::InvalidInput);
  // A reachable extreme, within rounding, is accepted: gamma = pi for actuator 1.
  const Eigen::Vector2d extreme = inverseKinematics(kThesis, M_PI);
  ASSERT_EQ(directKinematics(kThesis, extreme, &result), Status::Ok);
  EXPECT_NEAR(std::fabs(result.gamma), M_PI, 1e-7);
}

TEST(Jacobian, MatchesCentralDifferencesOfInverseKinematics) {
  const double h = 1e-6;
  for (double gamma = -0.2; gamma <= 0.8; gamma += 0.01) {
    const Eigen::Vector2d numeric =
        (inverseKinematics(kThesis, gamma + h) - inverseKinematics(kThesis, gamma - h)) / (2 * h);
    const Eigen::Vector2d J = jacobian(kThesis, gamma);
    EXPECT_NEAR(J(0), numeric(0), 1e-9) << gamma;
    EXPECT_NEAR(J(1), numeric(1), 1e-9) << gamma;
  }
}

TEST(Jacobian, EachActuatorIsSingularAtItsOwnAngleOnly) {
  const Eigen::Vector2d J0 = jacobian(kThesis, 0.0);
  EXPECT_EQ(J0(0), 0.0);
  EXPECT_GT(std::fabs(J0(1)), 0.01);
  const Eigen::Vector2d Jpsi = jacobian(kThesis, kThesis.psi);
  EXPECT_NEAR(Jpsi(1), 0.0, 1e-18);
  EXPECT_GT(std::fabs(Jpsi(0)), 0.01);
}

TEST(Jacobian, SignsInsideTheWorkspaceLengthenOneActuatorAndShortenTheOther) {
  // Turning towards pivot 2 (gamma up) lengthens actuator 1 and shortens actuator 2.
  for (double gamma = 0.05; gamma < kThesis.psi; gamma += 0.05) {
    const Eigen::Vector2d J = jacobian(kThesis, gamma);
    EXPECT_GT(J(0), 0.0);
    EXPECT_LT(J(1), 0.0);
  }
}

TEST(JointTorque, EqualsTheMomentOfTheActuatorForcesAboutTheAxis) {
  // Statics from vectors: pushing force f_i acts on the tip along (tip - pivot_i) / rho_i.
  const Eigen::Vector2d f(120.0, -45.0);
  for (double gamma = -0.2; gamma <= 0.8; gamma += 0.1) {
    const Points p = construct(kThesis, gamma);
    const Eigen::Vector2d u1 = (p.tip - p.pivot1).normalized();
    const Eigen::Vector2d u2 = (p.tip - p.pivot2).normalized();
    const double moment = cross(p.tip, f(0) * u1 + f(1) * u2);
    EXPECT_NEAR(jointTorque(jacobian(kThesis, gamma), f), moment, 1e-12) << gamma;
  }
}

TEST(JointVelocity, RecoversGammaDotFromConsistentActuatorVelocities) {
  for (double gamma = -0.2; gamma <= 0.8; gamma += 0.1) {
    const Eigen::Vector2d J = jacobian(kThesis, gamma);
    EXPECT_NEAR(jointVelocity(J, J * 0.37), 0.37, 1e-14) << gamma;
  }
  // Least squares: an inconsistent pair gives the minimiser of |J w - rhoDot|.
  const Eigen::Vector2d J = jacobian(kThesis, 0.3);
  const Eigen::Vector2d rhoDot(0.01, 0.003);
  const double w = jointVelocity(J, rhoDot);
  for (double dw : {-1e-4, 1e-4}) {
    EXPECT_LT((J * w - rhoDot).norm(), (J * (w + dw) - rhoDot).norm());
  }
  EXPECT_EQ(jointVelocity(Eigen::Vector2d::Zero(), rhoDot), 0.0);
}

TEST(MeasuredLengths, PushingForceCompressesTheLoadCellSoTheActuatorIsShorter) {
  const double ks = 37592.0 * 100.0;  // N/m, 37592 N/cm (impulse test)
  const Eigen::Vector2d lvdt(0.004, -0.002);
  const Eigen::Vector2d force(100.0, -50.0);
  const Eigen::Vector2d rho = measuredLengths(kThesis, lvdt, force, ks);
  EXPECT_NEAR(rho(0), kThesis.rho10 + 0.004 - 100.0 / ks, 1e-15);
  EXPECT_LT(rho(0), kThesis.rho10 + lvdt(0));  // pushing: shorter than the LVDT says
  EXPECT_NEAR(rho(1), kThesis.rho20 - 0.002 + 50.0 / ks, 1e-15);
  EXPECT_GT(rho(1), kThesis.rho20 + lvdt(1));  // pulling: longer
}

TEST(MeasuredLengths, PerCellStiffnessesAreAppliedToTheirOwnActuator) {
  const Eigen::Vector2d rho = measuredLengths(
      kThesis, Eigen::Vector2d::Zero(), Eigen::Vector2d(100.0, 100.0), Eigen::Vector2d(1e6, 2e6));
  EXPECT_NEAR(kThesis.rho10 - rho(0), 1e-4, 1e-15);
  EXPECT_NEAR(kThesis.rho20 - rho(1), 5e-5, 1e-15);
}

}  // namespace
}  // namespace rigbench

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/allocation/forceAllocation.h"
#include "core/kinematics/jointKinematics.h"

namespace rigbench {
namespace {

const JointGeometry kThesis = JointGeometry::thesisTable31();

std::vector<double> workspace() {
  std::vector<double> gammas;
  for (int k = 0; k <= 200; ++k) gammas.push_back(-0.2 + 1.0 * k / 200.0);
  return gammas;
}

const double kTorques[] = {-12.0, -4.91, -0.5, 0.0, 0.3, 2.0, 7.1, 15.0};

TEST(MinimumInfinityNorm, ForcesHaveEqualMagnitudeAndGiveTheTorqueOverTheWorkspaceX8) {
  double worstTorque = 0.0;
  for (double gamma : workspace()) {
    const Eigen::Vector2d J = jacobian(kThesis, gamma);
    for (double tau : kTorques) {
      Eigen::Vector2d f;
      ASSERT_EQ(minimumInfinityNorm(J, tau, &f), Status::Ok);
      EXPECT_EQ(std::fabs(f(0)), std::fabs(f(1))) << gamma << " " << tau;
      worstTorque = std::fmax(worstTorque, std::fabs(jointTorque(J, f) - tau));
    }
  }
  EXPECT_LT(worstTorque, 1e-12);
}

TEST(MinimumInfinityNorm, HasTheSmallestPeakForceOfAllExactSolutions) {
  // Every exact solution is f* + s n; scanning s never finds a smaller max |f_i|.
  for (double gamma : {-0.2, 0.1, 0.3165, 0.6, 0.8}) {
    const Eigen::Vector2d J = jacobian(kThesis, gamma);
    Eigen::Vector2d fInf, f2;
    ASSERT_EQ(minimumInfinityNorm(J, 5.0, &fInf), Status::Ok);
    ASSERT_EQ(minimumTwoNorm(J, 5.0, &f2), Status::Ok);
    const Eigen::Vector2d n = nullSpaceDirection(J);
    for (double s = -2000.0; s <= 2000.0; s += 0.5) {
      EXPECT_GE((f2 + s * n).cwiseAbs().maxCoeff(), fInf.cwiseAbs().maxCoeff() - 1e-9);
    }
  }
}

TEST(MinimumInfinityNorm, ZeroJacobianComponentCountsAsPositiveSign) {
  // At gamma = 0, j1 = 0 exactly: sgn(0) = +1 (eq. 4.30), so actuator 1 pushes as hard as 2.
  const Eigen::Vector2d J = jacobian(kThesis, 0.0);
  ASSERT_EQ(J(0), 0.0);
  Eigen::Vector2d f;
  ASSERT_EQ(minimumInfinityNorm(J, 3.0, &f), Status::Ok);
  EXPECT_DOUBLE_EQ(f(0), 3.0 / std::fabs(J(1)));
  EXPECT_DOUBLE_EQ(f(1), -3.0 / std::fabs(J(1)));
}

TEST(MinimumTwoNorm, ForcesGiveTheTorqueAndAreParallelToTheJacobianX9) {
  double worstTorque = 0.0;
  double worstParallel = 0.0;
  for (double gamma : workspace()) {
    const Eigen::Vector2d J = jacobian(kThesis, gamma);
    for (double tau : kTorques) {
      Eigen::Vector2d f;
      ASSERT_EQ(minimumTwoNorm(J, tau, &f), Status::Ok);
      worstTorque = std::fmax(worstTorque, std::fabs(jointTorque(J, f) - tau));
      // f x J / (|f| |J|): the sine of the angle between them.
      if (f.norm() > 0.0) {
        worstParallel =
            std::fmax(worstParallel, std::fabs(f(0) * J(1) - f(1) * J(0)) / (f.norm() * J.norm()));
      }
    }
  }
  EXPECT_LT(worstTorque, 1e-12);
  EXPECT_LT(worstParallel, 1e-15);
}

TEST(MinimumTwoNorm, HasTheSmallestEuclideanNormOfAllExactSolutions) {
  const Eigen::Vector2d J = jacobian(kThesis, 0.4);
  Eigen::Vector2d f;
  ASSERT_EQ(minimumTwoNorm(J, -6.0, &f), Status::Ok);
  const Eigen::Vector2d n = nullSpaceDirection(J);
  for (double s = -100.0; s <= 100.0; s += 0.25) {
    if (s != 0.0) {
      EXPECT_GT((f + s * n).norm(), f.norm());
    }
  }
}

TEST(MinimumTwoNorm, ActuatorAtItsSingularityCarriesNothing) {
  Eigen::Vector2d f;
  ASSERT_EQ(minimumTwoNorm(jacobian(kThesis, 0.0), 4.0, &f), Status::Ok);
  EXPECT_EQ(f(0), 0.0);
}

TEST(Allocation, SingularJacobianIsReportedAndLeavesTheOutputUntouched) {
  const Eigen::Vector2d f0(1.0, 2.0);
  for (const Eigen::Vector2d& J :
       {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1e-12, -1e-12), Eigen::Vector2d(0.0, 1e-10)}) {
    Eigen::Vector2d f = f0;
    EXPECT_EQ(minimumTwoNorm(J, 1.0, &f), Status::Singular);
    EXPECT_EQ(minimumInfinityNorm(J, 1.0, &f), Status::Singular);
    EXPECT_EQ(addPreload(J, 50.0, &f), Status::Singular);
    EXPECT_EQ(f, f0);
    VariableBandwidthResult out;
    EXPECT_EQ(variableBandwidth(J, f0, 200.0, &out), Status::Singular);
    EXPECT_EQ(nullSpaceDirection(J), Eigen::Vector2d::Zero());
  }
}

TEST(Allocation, NanInputsAreInvalidInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d J = jacobian(kThesis, 0.3);
  Eigen::Vector2d f(1.0, 2.0);
  EXPECT_EQ(minimumTwoNorm(J, nan, &f), Status::InvalidInput);
  EXPECT_EQ(minimumTwoNorm(Eigen::Vector2d(nan, 0.1), 1.0, &f), Status::InvalidInput);
  EXPECT_EQ(minimumInfinityNorm(J, inf, &f), Status::InvalidInput);
  EXPECT_EQ(minimumInfinityNorm(Eigen::Vector2d(0.1, inf), 1.0, &f), Status::InvalidInput);
  EXPECT_EQ(addPreload(J, nan, &f), Status::InvalidInput);
  EXPECT_EQ(f, Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(minimumTwoNorm(J, 1.0, nullptr), Status::InvalidInput);
  EXPECT_EQ(minimumInfinityNorm(J, 1.0, nullptr), Status::InvalidInput);
  EXPECT_EQ(addPreload(J, 1.0, nullptr), Status::InvalidInput);
  VariableBandwidthResult out;
  EXPECT_EQ(variableBandwidth(J, Eigen::Vector2d(nan, 0.0), 200.0, &out), Status::InvalidInput);
  EXPECT_EQ(variableBandwidth(J, f, nan, &out), Status::InvalidInput);
  EXPECT_EQ(variableBandwidth(J, f, -1.0, &out), Status::InvalidInput);
  EXPECT_EQ(variableBandwidth(J, f, 200.0, &out, 0.0), Status::InvalidInput);
  EXPECT_EQ(variableBandwidth(J, f, 200.0, nullptr), Status::InvalidInput);
}

TEST(NullSpaceDirection, IsAUnitVectorThatProducesNoTorque) {
  for (double gamma : workspace()) {
    const Eigen::Vector2d J = jacobian(kThesis, gamma);
    const Eigen::Vector2d n = nullSpaceDirection(J);
    EXPECT_NEAR(n.norm(), 1.0, 1e-15);
    EXPECT_NEAR(J.dot(n), 0.0, 1e-17);
  }
}

TEST(NullSpaceDirection, PositivePreloadPushesBothActuatorsInsideTheWorkspace) {
  for (double gamma = 0.01; gamma < kThesis.psi; gamma += 0.01) {
    const Eigen::Vector2d n = nullSpaceDirection(jacobian(kThesis, gamma));
    EXPECT_GT(n(0), 0.0) << gamma;
    EXPECT_GT(n(1), 0.0) << gamma;
  }
}

TEST(NullSpaceDirection, PreloadResultantPointsAlongTheArmTowardsTheAxis) {
  // Sum the actuator forces on the tip as vectors: with f = n the resultant is radial (no torque)
  // and points from the tip to the joint axis (it compresses the arm), for every angle.
  const Eigen::Vector2d pivot1(kThesis.lambda1(), 0.0);
  const Eigen::Vector2d pivot2 =
      kThesis.lambda2() * Eigen::Vector2d(std::cos(kThesis.psi), std::sin(kThesis.psi));
  for (double gamma = -3.0; gamma <= 3.0; gamma += 0.05) {
    const Eigen::Vector2d tip = kThesis.r * Eigen::Vector2d(std::cos(gamma), std::sin(gamma));
    const Eigen::Vector2d n = nullSpaceDirection(jacobian(kThesis, gamma));
    const Eigen::Vector2d resultant =
        n(0) * (tip - pivot1).normalized() + n(1) * (tip - pivot2).normalized();
    const Eigen::Vector2d radial = tip.normalized();
    EXPECT_NEAR(radial.x() * resultant.y() - radial.y() * resultant.x(), 0.0, 1e-14) << gamma;
    EXPECT_LT(radial.dot(resultant), 0.0) << gamma;
  }
}

TEST(AddPreload, KeepsTheTorqueAndAddsTheNullSpaceForce) {
  for (double gamma : workspace()) {
    const Eigen::Vector2d J = jacobian(kThesis, gamma);
    Eigen::Vector2d f;
    ASSERT_EQ(minimumTwoNorm(J, 3.0, &f), Status::Ok);
    const Eigen::Vector2d before = f;
    ASSERT_EQ(addPreload(J, 50.0, &f), Status::Ok);
    EXPECT_NEAR(jointTorque(J, f), 3.0, 1e-12);
    EXPECT_NEAR((f - before).norm(), 50.0, 1e-12);
    EXPECT_NEAR((f - before).dot(nullSpaceDirection(J)), 50.0, 1e-12);
  }
}

// Smallest |F| on a grid with min_i |fc_i + F n_i| >= Fa, by brute force.
double bruteForceNullForce(const Eigen::Vector2d& fc, const Eigen::Vector2d& n, double Fa,
                           double range, double step) {
  double best = std::numeric_limits<double>::infinity();
  for (double F = -range; F <= range; F += step) {
    if ((fc + F * n).cwiseAbs().minCoeff() >= Fa && std::fabs(F) < std::fabs(best)) best = F;
  }
  return best;
}

TEST(VariableBandwidth, KeepsEveryForceBeyondFaAndTheTorqueWithTheLeastNullForce) {
  std::mt19937 random(1992);
  std::uniform_real_distribution<double> force(-600.0, 600.0);
  std::uniform_real_distribution<double> angle(-0.2, 0.8);
  const double Fa = 200.0;
  int checkedByBruteForce = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double gamma = angle(random);
    const Eigen::Vector2d J = jacobian(kThesis, gamma);
    const Eigen::Vector2d fc(force(random), force(random));
    VariableBandwidthResult out;
    ASSERT_EQ(variableBandwidth(J, fc, Fa, &out), Status::Ok) << gamma;
    EXPECT_GE(out.force.cwiseAbs().minCoeff(), Fa * (1.0 - 1e-12)) << gamma;
    EXPECT_NEAR(jointTorque(J, out.force), jointTorque(J, fc), 1e-12);
    const Eigen::Vector2d n = nullSpaceDirection(J);
    EXPECT_LT((out.force - fc - out.nullForce * n).norm(), 1e-9);
    if (out.nullForce != 0.0) {
      ASSERT_GE(out.bindingActuator, 1);
      EXPECT_NEAR(std::fabs(out.force(out.bindingActuator - 1)), Fa, 1e-9);
    } else {
      EXPECT_GE(fc.cwiseAbs().minCoeff(), Fa);
    }
    // Nothing closer to 0 satisfies the constraint: a grid scan over twice the range finds no
    // admissible point nearer 0 by more than one grid step.
    if (trial < 150) {
      const double range = 2.0 * std::fabs(out.nullForce) + 100.0;
      const double step = range / 80000.0;
      const double scan = bruteForceNullForce(fc, n, Fa, range, step);
      EXPECT_LE(std::fabs(out.nullForce), std::fabs(scan) + 1e-9) << gamma;
      EXPECT_GE(std::fabs(out.nullForce), std::fabs(scan) - step - 1e-9) << gamma;
      ++checkedByBruteForce;
    }
  }
  EXPECT_EQ(checkedByBruteForce, 150);
}

TEST(VariableBandwidth, LeavesForcesAloneWhenBothAlreadyExceedFa) {
  const Eigen::Vector2d J = jacobian(kThesis, 0.3);
  VariableBandwidthResult out;
  ASSERT_EQ(variableBandwidth(J, Eigen::Vector2d(250.0, -300.0), 200.0, &out), Status::Ok);
  EXPECT_EQ(out.nullForce, 0.0);
  EXPECT_EQ(out.bindingActuator, 0);
  EXPECT_EQ(out.force, Eigen::Vector2d(250.0, -300.0));
}

TEST(VariableBandwidth, ZeroControllerForcesArePushedOutToFaWithTheTorqueStillZero) {
  // fc = 0 (no torque): both intervals contain 0; the answer pushes (tie broken positive) until
  // the smaller null-space component reaches Fa.
  const Eigen::Vector2d J = jacobian(kThesis, 0.3);
  const Eigen::Vector2d n = nullSpaceDirection(J);
  VariableBandwidthResult out;
  ASSERT_EQ(variableBandwidth(J, Eigen::Vector2d::Zero(), 200.0, &out), Status::Ok);
  EXPECT_NEAR(out.nullForce, 200.0 / n.cwiseAbs().minCoeff(), 1e-9);
  EXPECT_GT(out.force(0), 0.0);
  EXPECT_GT(out.force(1), 0.0);
  EXPECT_NEAR(jointTorque(J, out.force), 0.0, 1e-12);
}

TEST(VariableBandwidth, UnmovableActuatorBelowFaIsReportedSaturated) {
  // At gamma = 0, j1 = 0, so n = [1, 0]: actuator 2 cannot be moved by the null space.
  const Eigen::Vector2d J = jacobian(kThesis, 0.0);
  Eigen::Vector2d fc;
  ASSERT_EQ(minimumTwoNorm(J, 2.0, &fc), Status::Ok);
  ASSERT_LT(std::fabs(fc(1)), 200.0);
  VariableBandwidthResult out;
  EXPECT_EQ(variableBandwidth(J, fc, 200.0, &out), Status::Saturated);
  EXPECT_GE(std::fabs(out.force(0)), 200.0 * (1.0 - 1e-12));  // the movable one is satisfied
  EXPECT_EQ(out.force(1), fc(1));
  EXPECT_NEAR(jointTorque(J, out.force), 2.0, 1e-12);
}

TEST(VariableBandwidth, NullForceBeyondItsLimitIsClippedAndReportedSaturated) {
  const Eigen::Vector2d J = jacobian(kThesis, 0.3);
  VariableBandwidthResult out;
  EXPECT_EQ(variableBandwidth(J, Eigen::Vector2d::Zero(), 200.0, &out, 100.0), Status::Saturated);
  EXPECT_DOUBLE_EQ(std::fabs(out.nullForce), 100.0);
  EXPECT_NEAR(jointTorque(J, out.force), 0.0, 1e-12);
}

}  // namespace
}  // namespace rigbench

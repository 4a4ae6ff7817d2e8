#include <cmath>
#include <sstream>
#include <vector>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "core/calibration/kinematicCalibration.h"
#include "core/calibration/loopClosure.h"
#include "core/kinematics/jointKinematics.h"

namespace rigbench {
namespace {

using Jet = ceres::Jet<double, kKinematicParameterCount>;

KinematicParameterVector automaticPartials(const KinematicParameterVector& p,
                                           const MeasuredPose& pose, double* value) {
  Jet x[kKinematicParameterCount];
  for (int i = 0; i < kKinematicParameterCount; ++i) x[i] = Jet(p(i), i);
  Jet f;
  EXPECT_TRUE(loopClosureResidual(x, pose.rho1m, pose.rho2m, &f));
  *value = f.a;
  return f.v;
}

// A few geometries near Table 3.1 and a perturbed one, poses over the calibration's gamma > 0.
std::vector<JointGeometry> geometries() {
  JointGeometry a = JointGeometry::thesisTable31();
  JointGeometry b = a;
  b.k1 += 0.004;
  b.k2 -= 0.003;
  b.r += 0.002;
  b.rho10 -= 0.005;
  b.rho20 += 0.006;
  b.psi += 0.05;
  return {a, b};
}

TEST(LoopClosure, ResidualVanishesForExactPosesOfTheTrueGeometry) {
  for (const JointGeometry& g : geometries()) {
    for (const MeasuredPose& pose : exactPoses(g, spreadPoseAngles(25, 0.02, 1.2))) {
      LoopClosureEvaluation e;
      ASSERT_TRUE(evaluateLoopClosure(toParameterVector(g), pose, &e));
      EXPECT_NEAR(e.residual, 0.0, 1e-15);
    }
  }
}

TEST(LoopClosure, ResidualIsTheLawOfCosinesOfChainB) {
  // A pose with rho2 lengthened by d: F_B = rho2'^2 - rho2^2 (eq. 3.12 with gamma from chain A).
  const JointGeometry g = JointGeometry::thesisTable31();
  MeasuredPose pose = exactPoses(g, {0.3})[0];
  const double rho2 = g.rho20 + pose.rho2m;
  const double d = 1e-3;
  pose.rho2m += d;
  LoopClosureEvaluation e;
  ASSERT_TRUE(evaluateLoopClosure(toParameterVector(g), pose, &e));
  EXPECT_NEAR(e.residual, (rho2 + d) * (rho2 + d) - rho2 * rho2, 1e-15);
}

TEST(LoopClosure, AnalyticPartialsAgreeWithAutomaticDifferentiationTargetC5) {
  double worst = 0.0;
  for (const JointGeometry& g : geometries()) {
    const KinematicParameterVector p = toParameterVector(g);
    for (const MeasuredPose& exact : exactPoses(g, spreadPoseAngles(40, 0.05, 1.2))) {
      // Off the solution too (F_B != 0): the partials must hold everywhere, not only at F_B = 0.
      // rho1 only lengthens (a shorter one may be unreachable near gamma = 0).
      for (double offset : {0.0, 2e-4, -3e-4}) {
        const MeasuredPose pose{exact.rho1m + std::abs(offset), exact.rho2m + offset};
        LoopClosureEvaluation e;
        ASSERT_TRUE(evaluateLoopClosure(p, pose, &e));
        double value = 0.0;
        const KinematicParameterVector ad = automaticPartials(p, pose, &value);
        EXPECT_NEAR(e.residual, value, 1e-16);
        for (int i = 0; i < kKinematicParameterCount; ++i) {
          const double relative = std::abs(e.partials(i) - ad(i)) / std::abs(ad(i));
          worst = std::max(worst, relative);
          EXPECT_LE(relative, 1e-7) << kinematicParameterName(static_cast<KinematicParameter>(i))
                                    << " at rho1m " << pose.rho1m;
        }
        EXPECT_DOUBLE_EQ(e.lengthPartials(0), e.partials(3));
        EXPECT_DOUBLE_EQ(e.lengthPartials(1), e.partials(4));
      }
    }
  }
  std::ostringstream text;
  text << worst;
  RecordProperty("worstRelativeError", text.str());
}

TEST(LoopClosure, AnalyticPartialsAgreeWithCentralDifferences) {
  const JointGeometry g = JointGeometry::thesisTable31();
  const KinematicParameterVector p = toParameterVector(g);
  for (const MeasuredPose& pose : exactPoses(g, {0.1, 0.35, 0.6})) {
    LoopClosureEvaluation e;
    ASSERT_TRUE(evaluateLoopClosure(p, pose, &e));
    for (int i = 0; i < kKinematicParameterCount; ++i) {
      // Near gamma = 0 the curvature of sqrt(1 - c^2) is large: a small step, a looser bound.
      const double h = 1e-7;
      KinematicParameterVector up = p;
      KinematicParameterVector down = p;
      up(i) += h;
      down(i) -= h;
      LoopClosureEvaluation eu;
      LoopClosureEvaluation ed;
      ASSERT_TRUE(evaluateLoopClosure(up, pose, &eu));
      ASSERT_TRUE(evaluateLoopClosure(down, pose, &ed));
      const double numeric = (eu.residual - ed.residual) / (2.0 * h);
      EXPECT_NEAR(e.partials(i), numeric, 1e-6 * std::abs(numeric) + 1e-9);
    }
  }
}

TEST(LoopClosure, UnreachableRho1IsReportedNotEvaluated) {
  const JointGeometry g = JointGeometry::thesisTable31();
  // rho1 shorter than k1 = lambda1 - r, the shortest the chain can close.
  const MeasuredPose pose{g.k1 - g.rho10 - 1e-4, 0.0};
  LoopClosureEvaluation e;
  e.residual = 42.0;
  EXPECT_FALSE(evaluateLoopClosure(toParameterVector(g), pose, &e));
  EXPECT_EQ(e.residual, 42.0);
}

TEST(LoopClosure, ParameterNamesRoundTrip) {
  for (int i = 0; i < kKinematicParameterCount; ++i) {
    const auto p = static_cast<KinematicParameter>(i);
    KinematicParameter back = KinematicParameter::K1;
    ASSERT_TRUE(parseKinematicParameter(kinematicParameterName(p), &back));
    EXPECT_EQ(back, p);
  }
  EXPECT_FALSE(parseKinematicParameter("lambda2", nullptr));
  const JointGeometry g = JointGeometry::thesisTable31();
  const JointGeometry back = toJointGeometry(toParameterVector(g));
  EXPECT_EQ(back.k2, g.k2);
  EXPECT_EQ(back.psi, g.psi);
}

}  // namespace
}  // namespace rigbench

#include <cmath>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/kinematics/jointKinematics.h"
#include "core/trajectory/feasibility.h"
#include "core/trajectory/linearParabolicBlend.h"
#include "core/trajectory/standardTrajectory.h"
#include "core/trajectory/step.h"

namespace rigbench {
namespace {

using ::testing::HasSubstr;

const JointGeometry kThesis = JointGeometry::thesisTable31();
constexpr double kInertia = 0.71;  // kg m^2, eq. 5.1

// The rig's actuators (chapter 2): 73 mm stroke about the LVDT zero, 900 N / -700 N, and the
// 3.5 cm/s of the damping curves as the velocity limit (the values of resources/rig.toml).
ActuatorLimits rigLimits() {
  ActuatorLimits limits;
  limits.maxVelocity = 0.035;
  limits.maxPushForce = 900.0;
  limits.maxPullForce = -700.0;
  limits.minLength = Eigen::Vector2d(kThesis.rho10, kThesis.rho20).array() - 0.0365;
  limits.maxLength = Eigen::Vector2d(kThesis.rho10, kThesis.rho20).array() + 0.0365;
  return limits;
}

// gamma = start + rate t on [0, duration].
class Ramp final : public Trajectory {
 public:
  Ramp(double start, double rate, double duration)
      : start_(start), rate_(rate), duration_(duration) {}
  TrajectorySample sample(double t) const noexcept override {
    return {start_ + rate_ * t, rate_, 0.0};
  }
  double duration() const override { return duration_; }

 private:
  double start_, rate_, duration_;
};

TEST(ActuatorLimits, RigLimitsAreValidAndDefaultsAreNot) {
  std::string error;
  EXPECT_TRUE(rigLimits().isValid(&error)) << error;
  EXPECT_FALSE(ActuatorLimits().isValid(&error));
  EXPECT_THAT(error, HasSubstr("ActuatorLimits.maxVelocity = 0"));
  ActuatorLimits limits = rigLimits();
  limits.maxPullForce = 700.0;
  EXPECT_FALSE(limits.isValid(&error));
  EXPECT_THAT(error, HasSubstr("ActuatorLimits.maxPullForce = 700: must be finite and < 0"));
}

TEST(CheckFeasibility, StandardTrajectoryIsFeasibleOnTheRig) {
  const FeasibilityReport report =
      checkFeasibility(standardTrajectory(), kThesis, rigLimits(), kInertia, 1e-3);
  EXPECT_TRUE(report.feasible) << report.reason;
  EXPECT_EQ(report.reason, "");
}

TEST(CheckFeasibility, TooFastMoveIsRejectedAtTheFirstSampleOverTheVelocityLimit) {
  // Turning at 1 rad/s from 0.3 rad: actuator 1's speed J_1 gamma' grows with gamma and passes
  // 3.5 cm/s near 0.46 rad.
  const Ramp ramp(0.3, 1.0, 0.5);
  const double ts = 1e-3;
  int first = -1;
  for (int k = 0; k <= 500 && first < 0; ++k) {
    if (std::fabs(jacobian(kThesis, 0.3 + k * ts)(0)) > 0.035) first = k;
  }
  ASSERT_GT(first, 100);
  const FeasibilityReport report = checkFeasibility(ramp, kThesis, rigLimits(), kInertia, ts);
  EXPECT_FALSE(report.feasible);
  EXPECT_NEAR(report.time, first * ts, 1e-12);
  EXPECT_THAT(report.reason, HasSubstr("actuator 1 velocity"));
  EXPECT_THAT(report.reason, HasSubstr("exceeds the limit +-0.035 m/s"));
  EXPECT_THAT(report.reason, HasSubstr("t = 0.1"));
}

TEST(CheckFeasibility, ViolentAccelerationIsRejectedNamingTheForceLimit) {
  // 200 rad/s^2 from rest at 0.2 rad: tau = 142 N m, f = tau J / |J|^2 far beyond 900 N.
  const LinearParabolicBlend move({0.0, 0.2}, {0.2, 0.4}, 200.0);
  const FeasibilityReport report = checkFeasibility(move, kThesis, rigLimits(), kInertia, 1e-3);
  const Eigen::Vector2d J = jacobian(kThesis, 0.2);
  const double f1 = kInertia * 200.0 * J(0) / J.squaredNorm();
  ASSERT_GT(f1, 900.0);
  EXPECT_FALSE(report.feasible);
  EXPECT_EQ(report.time, 0.0);
  EXPECT_THAT(report.reason, HasSubstr("actuator 1 force 1"));
  EXPECT_THAT(report.reason, HasSubstr("exceeds the push limit 900 N"));
}

TEST(CheckFeasibility, AngleBeyondTheStrokeIsRejectedNamingTheLength) {
  const Step step(0.5, 0.2, 2.5, 1.0);
  const FeasibilityReport report = checkFeasibility(step, kThesis, rigLimits(), kInertia, 0.125);
  EXPECT_FALSE(report.feasible);
  EXPECT_EQ(report.time, 0.5);
  EXPECT_THAT(report.reason, HasSubstr("actuator 1 length"));
  EXPECT_THAT(report.reason, HasSubstr("exceeds the stroke limit 0.2574 m"));
}

TEST(CheckFeasibility, NearSingularConfigurationIsRejected) {
  // Pivots almost aligned (psi = 1e-4): at gamma = 0 both actuators are nearly singular.
  JointGeometry g = kThesis;
  g.psi = 1e-4;
  const Step still(0.0, 0.0, 0.0, 1.0);
  const FeasibilityReport report = checkFeasibility(still, g, rigLimits(), kInertia, 0.01);
  EXPECT_FALSE(report.feasible);
  EXPECT_EQ(report.time, 0.0);
  EXPECT_THAT(report.reason, HasSubstr("near-singular configuration at gamma = 0 rad"));
}

TEST(CheckFeasibility, InvalidArgumentsThrowNamingThem) {
  const Step still(0.0, 0.3, 0.3, 1.0);
  auto messageOf = [&](const JointGeometry& g, const ActuatorLimits& l, double inertia,
                       double ts) -> std::string {
    try {
      checkFeasibility(still, g, l, inertia, ts);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no exception)";
  };
  EXPECT_THAT(messageOf(kThesis, rigLimits(), 0.0, 1e-3), HasSubstr("inertia = 0"));
  EXPECT_THAT(messageOf(kThesis, rigLimits(), kInertia, -1.0), HasSubstr("sampleTime = -1"));
  EXPECT_THAT(messageOf(JointGeometry(), rigLimits(), kInertia, 1e-3),
              HasSubstr("JointGeometry.k1"));
  EXPECT_THAT(messageOf(kThesis, ActuatorLimits(), kInertia, 1e-3),
              HasSubstr("ActuatorLimits.maxVelocity"));
}

}  // namespace
}  // namespace rigbench

// Proves that the calls the control thread makes allocate nothing on the heap.
#include <gtest/gtest.h>

#include "core/allocation/forceAllocation.h"
#include "core/control/hInfLead.h"
#include "core/control/jointControlLaw.h"
#include "core/control/pdComputedTorque.h"
#include "core/control/robustPid.h"
#include "core/kinematics/jointKinematics.h"
#include "core/trajectory/standardTrajectory.h"

#include "support/allocationCounter.h"

namespace rigbench {
namespace {

SensorFrame frameAt(const JointGeometry& g, double gamma, double t) {
  SensorFrame f;
  f.time = t;
  const Eigen::Vector2d rho = inverseKinematics(g, gamma);
  f.lvdt = {rho(0) - g.rho10, rho(1) - g.rho20};
  f.force = {0.0, 0.0};
  return f;
}

class ControlTickAllocation : public ::testing::TestWithParam<ControllerKind> {};

TEST_P(ControlTickAllocation, FullJointTickAllocatesNothing) {
  JointControlLawConfig config;
  config.controller = GetParam();
  config.preloadN = 50.0;
  config.variableBandwidthFaN = 200.0;
  config.contactRegulation = true;
  const LinearParabolicBlend trajectory = standardTrajectory();
  JointControlLaw law(config, trajectory);
  law.reset(frameAt(config.geometry, 0.0, 0.0));
  JointControlOutput out;
  test::AllocationCounter guard;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 1e-3;
    const Status s = law.step(frameAt(config.geometry, 0.2 * t, t), &out);
    ASSERT_TRUE(s == Status::Ok || s == Status::Saturated) << toString(s);
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

INSTANTIATE_TEST_SUITE_P(EveryController, ControlTickAllocation,
                         ::testing::Values(ControllerKind::Pd, ControllerKind::RobustPid,
                                           ControllerKind::HInfLead));

TEST(ControlTickAllocation, KinematicsAndAllocationAllocateNothing) {
  const JointGeometry g = JointGeometry::thesisTable31();
  test::AllocationCounter guard;
  double sink = 0.0;
  for (double gamma = -0.2; gamma < 0.6; gamma += 0.01) {
    const Eigen::Vector2d rho = inverseKinematics(g, gamma);
    DirectKinematicsResult dk;
    ASSERT_EQ(directKinematics(g, rho, &dk), Status::Ok);
    const Eigen::Vector2d j = jacobian(g, gamma);
    Eigen::Vector2d f;
    if (minimumInfinityNorm(j, 5.0, &f) == Status::Ok) sink += f(0);
    VariableBandwidthResult vb;
    if (minimumTwoNorm(j, 5.0, &f) == Status::Ok &&
        variableBandwidth(j, f, 200.0, &vb) == Status::Ok) {
      sink += vb.force(1);
    }
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace rigbench

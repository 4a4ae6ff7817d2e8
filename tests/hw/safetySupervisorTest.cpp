// The safety supervisor on its own: limits validation, the latch, acknowledge, the emergency stop,
// the control-law failure trip and the frozen-sensor rule.
#include <cmath>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "hw/idealJointRig.h"
#include "hw/safetySupervisor.h"

namespace rigbench::hw {
namespace {

using test::IdealJointRig;

SensorFrame frame(std::uint64_t sequence, double lvdt1 = 0.002, double lvdt2 = 0.018) {
  SensorFrame f;
  f.sequence = sequence;
  f.time = static_cast<double>(sequence) * 1e-3;
  f.lvdt = {lvdt1, lvdt2};
  f.force = {0.0, 0.0};
  return f;
}

JointControlOutput output(double f1 = 0.0, double f2 = 0.0) {
  JointControlOutput out;
  out.command.force = {f1, f2};
  return out;
}

TEST(SupervisorLimits, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(SupervisorLimits{}.isValid(&error)) << error;
  EXPECT_TRUE(error.empty());
}

TEST(SupervisorLimits, EveryBrokenRuleIsNamedWithItsValue) {
  SupervisorLimits l;
  l.maxForce = -1.0;
  l.minAngle = 1.0;  // above maxAngle 0.85
  l.frozenSamples = 1;
  l.watchdogTimeout = 0.0;
  l.lvdtFullScale = 0.01;  // inside the stroke
  std::string error;
  EXPECT_FALSE(l.isValid(&error));
  for (const char* expected :
       {"SupervisorLimits.maxForce = -1", "SupervisorLimits.minAngle = 1: must be < maxAngle",
        "SupervisorLimits.frozenSamples = 1", "SupervisorLimits.watchdogTimeout = 0",
        "SupervisorLimits.lvdtFullScale = 0.01"}) {
    EXPECT_NE(error.find(expected), std::string::npos) << expected << " not in: " << error;
  }
  IdealJointRig rig;
  EXPECT_THROW(SafetySupervisor(l, rig), std::invalid_argument);
}

TEST(SafetySupervisor, AFailedControlLawTripsWithItsStatus) {
  IdealJointRig rig;
  SafetySupervisor s(SupervisorLimits{}, rig);
  s.beginRun(0.0);
  const Trip t = s.check(frame(0), output(), Status::Singular, 0.0, 0);
  EXPECT_EQ(t.what, TripReason::ControlLawFailure);
  EXPECT_STREQ(t.signal, "singular configuration");
  EXPECT_EQ(rig.safeStateCalls(), 1);
}

TEST(SafetySupervisor, ASaturatedControlLawIsNotATrip) {
  IdealJointRig rig;
  SafetySupervisor s(SupervisorLimits{}, rig);
  s.beginRun(0.0);
  EXPECT_FALSE(s.check(frame(0), output(), Status::Saturated, 0.0, 0).tripped());
  EXPECT_EQ(rig.safeStateCalls(), 0);
}

TEST(SafetySupervisor, TheFirstTripIsLatchedAndKeptAfterAcknowledge) {
  IdealJointRig rig;
  SafetySupervisor s(SupervisorLimits{}, rig);
  s.beginRun(0.0);
  const Trip first = s.check(frame(0), output(2000.0, 0.0), Status::Ok, 0.0, 0);
  ASSERT_EQ(first.what, TripReason::ForceLimit);
  // A later, different violation does not overwrite the record while latched.
  const Trip second = s.check(frame(1, 0.5), output(), Status::Ok, 1e-3, 1);
  EXPECT_EQ(second.what, TripReason::ForceLimit);
  EXPECT_EQ(second.tick, 0u);
  EXPECT_EQ(s.tripCount(), 1u);
  EXPECT_TRUE(s.tripped());
  EXPECT_EQ(s.arm(), Status::Error);
  EXPECT_FALSE(rig.armed());

  s.acknowledge();
  EXPECT_FALSE(s.tripped());
  EXPECT_EQ(s.lastTrip().what, TripReason::ForceLimit);
  EXPECT_EQ(s.arm(), Status::Ok);
  EXPECT_TRUE(rig.armed());
}

TEST(SafetySupervisor, EmergencyStopFromAnotherThreadTripsTheNextCheck) {
  IdealJointRig rig;
  SafetySupervisor s(SupervisorLimits{}, rig);
  s.beginRun(0.0);
  std::thread operatorThread([&s] { s.emergencyStop(); });
  operatorThread.join();
  EXPECT_TRUE(s.emergencyStopRequested());
  EXPECT_EQ(s.arm(), Status::Error);
  const Trip t = s.check(frame(0), output(), Status::Ok, 0.25, 250);
  EXPECT_EQ(t.what, TripReason::EmergencyStop);
  EXPECT_DOUBLE_EQ(t.time, 0.25);
  EXPECT_EQ(t.tick, 250u);
  EXPECT_GE(rig.safeStateCalls(), 1);
}

TEST(SafetySupervisor, AnEmergencyStopWithoutFramesTripsThroughTheWatchdogPath) {
  IdealJointRig rig;
  SafetySupervisor s(SupervisorLimits{}, rig);
  s.beginRun(0.0);
  s.emergencyStop();
  EXPECT_EQ(s.noFreshFrame(0.001, 1).what, TripReason::EmergencyStop);
}

TEST(SafetySupervisor, AFrameIsFreshOnlyWithANewerSequence) {
  IdealJointRig rig;
  SafetySupervisor s(SupervisorLimits{}, rig);
  s.beginRun(0.0);
  EXPECT_TRUE(s.isFresh(frame(7)));
  ASSERT_FALSE(s.check(frame(7), output(), Status::Ok, 0.0, 0).tripped());
  EXPECT_FALSE(s.isFresh(frame(7)));
  EXPECT_FALSE(s.isFresh(frame(6)));
  EXPECT_TRUE(s.isFresh(frame(8)));
}

TEST(SafetySupervisor, TheWatchdogTripsOnlyAfterItsTimeout) {
  SupervisorLimits l;
  l.watchdogTimeout = 0.01;
  IdealJointRig rig;
  SafetySupervisor s(l, rig);
  s.beginRun(0.0);
  ASSERT_FALSE(s.check(frame(0), output(), Status::Ok, 0.0, 0).tripped());
  EXPECT_FALSE(s.noFreshFrame(0.009, 9).tripped());
  EXPECT_FALSE(s.noFreshFrame(0.010, 10).tripped());
  const Trip t = s.noFreshFrame(0.0105, 11);
  EXPECT_EQ(t.what, TripReason::CommunicationLost);
  EXPECT_DOUBLE_EQ(t.value, 0.0105);
  EXPECT_DOUBLE_EQ(t.limit, 0.01);
}

TEST(SafetySupervisor, AStillLoadCellIsFrozenOnlyOnceItsCommandMoves) {
  SupervisorLimits l;
  l.frozenSamples = 5;  // frozenForceMotion 2 N
  IdealJointRig rig;
  SafetySupervisor s(l, rig);
  s.beginRun(0.0);
  // A rig at rest: same readings, same commands, for many samples.
  for (std::uint64_t k = 0; k < 50; ++k) {
    ASSERT_FALSE(s.check(frame(k), output(), Status::Ok, 1e-3 * k, k).tripped()) << k;
  }
  // Force command 1 ramps by 1 N per tick from tick 50; load cell 1 keeps reading 0.
  Trip t;
  for (std::uint64_t k = 50; k < 70 && !t.tripped(); ++k) {
    t = s.check(frame(k), output(static_cast<double>(k), 0.0), Status::Ok, 1e-3 * k, k);
  }
  EXPECT_EQ(t.what, TripReason::SensorFrozen);
  EXPECT_STREQ(t.signal, "load-cell force");
  EXPECT_EQ(t.actuator, 1);
  // The command written before tick k is k - 1 (>= 50 > 2 N): evidence from tick 51, 5 samples.
  EXPECT_EQ(t.tick, 55u);
  EXPECT_DOUBLE_EQ(t.value, 5.0);
}

TEST(SafetySupervisor, AStillLvdtIsFrozenOnlyWhereTheOtherLvdtSaysItShouldMove) {
  SupervisorLimits l;
  l.frozenSamples = 10;
  for (const double j1 : {0.0, 0.02}) {  // J_1 = 0: actuator 1 singular (gamma = 0)
    IdealJointRig rig;
    SafetySupervisor s(l, rig);
    s.beginRun(0.0);
    JointControlOutput out = output();
    out.jacobian = Eigen::Vector2d(j1, -0.04);
    Trip t;
    // LVDT 1 still, LVDT 2 moving 1e-5 m per tick: actuator 1 should move j1 / 0.04 of that.
    for (std::uint64_t k = 0; k < 100 && !t.tripped(); ++k) {
      t = s.check(frame(k, 0.002, 0.018 - 1e-5 * static_cast<double>(k)), out, Status::Ok, 1e-3 * k,
                  k);
    }
    if (j1 == 0.0) {
      EXPECT_FALSE(t.tripped()) << describe(t);
    } else {
      EXPECT_EQ(t.what, TripReason::SensorFrozen);
      EXPECT_EQ(t.actuator, 1);
      // Evidence once 0.5 x 1e-5 x k > 3.56e-5 m (k >= 8), then 10 counted samples.
      EXPECT_EQ(t.tick, 17u);
    }
  }
}

TEST(SafetySupervisor, InfiniteValveCurrentIsASensorFaultButNanMeansNotMeasured) {
  IdealJointRig rig;
  SafetySupervisor s(SupervisorLimits{}, rig);
  s.beginRun(0.0);
  SensorFrame f = frame(0);
  f.valveCurrent = {kNotMeasured, kNotMeasured};
  EXPECT_FALSE(s.check(f, output(), Status::Ok, 0.0, 0).tripped());
  f = frame(1);
  f.valveCurrent = {0.1, INFINITY};
  const Trip t = s.check(f, output(), Status::Ok, 1e-3, 1);
  EXPECT_EQ(t.what, TripReason::SensorNotFinite);
  EXPECT_STREQ(t.signal, "valve current");
  EXPECT_EQ(t.actuator, 2);
}

TEST(SafetySupervisor, DescribeNamesWhatWhenValueAndLimit) {
  Trip t;
  t.what = TripReason::VelocityLimit;
  t.signal = "joint velocity";
  t.value = 0.5;
  t.limit = 0.3;
  t.time = 0.612;
  t.tick = 612;
  EXPECT_EQ(describe(t),
            "velocity_limit: joint velocity = 0.5 (limit 0.3) at t = 0.612 s, tick 612");
  EXPECT_EQ(describe(Trip{}), "not tripped");
}

}  // namespace
}  // namespace rigbench::hw

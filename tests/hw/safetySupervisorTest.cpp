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

TEST(SafetySupervisor, AFailedRecordingTripsTheNextTickWithItsOwnReasonUntilAcknowledged) {
  IdealJointRig rig;
  SafetySupervisor s(SupervisorLimits{}, rig);
  s.beginRun(0.0);
  EXPECT_FALSE(s.check(frame(0), output(), Status::Ok, 0.0, 0).tripped());
  s.recordingFailed();  // from the thread that watches the recorder
  const Trip t = s.check(frame(1), output(), Status::Ok, 1e-3, 1);
  EXPECT_EQ(t.what, TripReason::RecordingFailed);
  EXPECT_STREQ(t.name(), "recording_failed");
  EXPECT_STREQ(t.signal, "recorder");
  EXPECT_EQ(t.tick, 1u);
  EXPECT_EQ(rig.safeStateCalls(), 1);
  EXPECT_EQ(s.arm(), Status::Error);
  s.acknowledge();
  EXPECT_EQ(s.arm(), Status::Ok);
  s.beginRun(0.0);
  EXPECT_FALSE(s.check(frame(2), output(), Status::Ok, 2e-3, 2).tripped());
}

TEST(SafetySupervisor, AFailedRecordingTripsEvenWhenNoFrameArrives) {
  IdealJointRig rig;
  SafetySupervisor s(SupervisorLimits{}, rig);
  s.beginRun(0.0);
  s.recordingFailed();
  EXPECT_EQ(s.noFreshFrame(0.001, 1).what, TripReason::RecordingFailed);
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
  l.linkStartupGrace = 0.005;  // over before the silence (the grace has its own test)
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

JointControlOutput currents(double i1, double i2) {
  JointControlOutput out;
  out.command.mode = CommandMode::ValveCurrent;
  out.command.valveCurrent = {i1, i2};
  return out;
}

TEST(SafetySupervisor, InValveCurrentModeAStillLoadCellIsFrozenOnceTheCommandedCurrentMoves) {
  SupervisorLimits l;
  l.frozenSamples = 5;  // frozenCurrentMotion 2 mA
  IdealJointRig rig;
  SafetySupervisor s(l, rig);
  s.beginRun(0.0);
  // The force command stays 0 in this mode: without the current as evidence nothing would trip.
  for (std::uint64_t k = 0; k < 50; ++k) {
    ASSERT_FALSE(s.check(frame(k), currents(0.0, 0.0), Status::Ok, 1e-3 * k, k).tripped()) << k;
  }
  // Current 2 steps by 1 mA per tick from tick 50 (a PRBS would jump by 2 amplitudes).
  Trip t;
  for (std::uint64_t k = 50; k < 80 && !t.tripped(); ++k) {
    const double i = 1e-3 * static_cast<double>(k - 49);
    t = s.check(frame(k), currents(0.0, i), Status::Ok, 1e-3 * k, k);
  }
  EXPECT_EQ(t.what, TripReason::SensorFrozen);
  EXPECT_STREQ(t.signal, "load-cell force");
  EXPECT_EQ(t.actuator, 2);
  // Written before tick k: (k - 50) mA, beyond 2 mA from tick 53; five samples: tick 57.
  EXPECT_EQ(t.tick, 57u);
}

TEST(SafetySupervisor, AValveCurrentHeldFromTheStartOfARunIsNoEvidenceOfMotion) {
  SupervisorLimits l;
  l.frozenSamples = 5;
  IdealJointRig rig;
  SafetySupervisor s(l, rig);
  s.beginRun(0.0);
  // The trim current from the first tick, load cells still: a locked piston at rest.
  for (std::uint64_t k = 0; k < 300; ++k) {
    ASSERT_FALSE(s.check(frame(k), currents(-0.1673, -0.1673), Status::Ok, 1e-3 * k, k).tripped())
        << k;
  }
}

TEST(SafetySupervisor, ACommandedValveCurrentBeyondTheLimitTripsAndTheStrokeIsStillWatched) {
  SupervisorLimits l;
  l.maxValveCurrent = 0.1;
  IdealJointRig rig;
  {
    SafetySupervisor s(l, rig);
    s.beginRun(0.0);
    const Trip t = s.check(frame(1), currents(0.0, -0.15), Status::Ok, 1e-3, 1);
    EXPECT_EQ(t.what, TripReason::ValveCurrentLimit);
    EXPECT_STREQ(t.signal, "valve current command");
    EXPECT_EQ(t.actuator, 2);
    EXPECT_DOUBLE_EQ(t.value, -0.15);
    EXPECT_DOUBLE_EQ(t.limit, 0.1);
  }
  {
    SafetySupervisor s(l, rig);
    s.beginRun(0.0);
    const Trip t = s.check(frame(1, 0.036), currents(0.05, 0.0), Status::Ok, 1e-3, 1);
    EXPECT_EQ(t.what, TripReason::StrokeLimit);
  }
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

// ---------------------------------------------------------------------------------------------
// Limit cycles and lost tracking, on synthetic ticks at 1 kHz. The frozen-sensor rule is off here
// (the synthetic load cells do not follow the commands).

SupervisorLimits dynamicLimits() {
  SupervisorLimits l;
  l.frozenSamples = 0;
  return l;
}

/// Feeds `seconds` of ticks at 1 kHz; `at(t)` gives the control law's output at run time t.
/// @return the first trip (tripped() false if none).
template <typename Output>
Trip feed(SafetySupervisor& s, double seconds, Output at) {
  s.acknowledge();  // a trip of the previous feed
  s.beginRun(0.0);
  const auto ticks = static_cast<std::uint64_t>(std::llround(seconds * 1e3));
  for (std::uint64_t k = 0; k <= ticks; ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    const Trip trip = s.check(frame(k + 1), at(t), Status::Ok, t, k);
    if (trip.tripped()) return trip;
  }
  return Trip{};
}

JointControlOutput tracking(double desired, double angle, bool saturated = false) {
  JointControlOutput out = output(saturated ? 900.0 : 100.0, saturated ? -700.0 : -100.0);
  out.desired.position = desired;
  out.angle = angle;
  out.saturated = saturated;
  return out;
}

TEST(SupervisorLimits, TheLimitCycleDetectorsAreValidatedAndMayBeSwitchedOff) {
  SupervisorLimits l;
  l.maxSaturationTime = 0.0;
  l.oscillationCornerHz = -5.0;
  l.oscillationAmplitude = std::nan("");
  l.oscillationSwings = 33;
  l.oscillationTime = INFINITY;
  l.maxTrackingError = -0.1;
  l.trackingErrorTime = 0.0;
  l.linkStartupGrace = 0.0;
  std::string error;
  EXPECT_FALSE(l.isValid(&error));
  for (const char* expected :
       {"SupervisorLimits.maxSaturationTime = 0: must be > 0 (inf: off)",
        "SupervisorLimits.oscillationCornerHz = -5: must be finite and > 0",
        "SupervisorLimits.oscillationAmplitude = nan: must be > 0 (inf: off)",
        "SupervisorLimits.oscillationSwings = 33: must lie in [2, 32]",
        "SupervisorLimits.oscillationTime = inf: must be finite and > 0",
        "SupervisorLimits.maxTrackingError = -0.1: must be > 0 (inf: off)",
        "SupervisorLimits.trackingErrorTime = 0: must be finite and > 0",
        "SupervisorLimits.linkStartupGrace = 0: must be finite and > 0"}) {
    EXPECT_NE(error.find(expected), std::string::npos) << expected << " not in: " << error;
  }
  SupervisorLimits off;
  off.maxSaturationTime = off.oscillationAmplitude = off.maxTrackingError = INFINITY;
  EXPECT_TRUE(off.isValid(&error)) << error;
}

TEST(SafetySupervisor, ContinuousSaturationTripsAfterMaxSaturationTime) {
  IdealJointRig rig;
  SupervisorLimits l = dynamicLimits();
  l.maxSaturationTime = 0.5;
  SafetySupervisor s(l, rig);
  // Saturated from t = 0.2 s on: the clock passes 0.5 s at t = 0.7 s (within one tick).
  const Trip t = feed(s, 2.0, [](double time) { return tracking(0.0, 0.0, time >= 0.2); });
  ASSERT_EQ(t.what, TripReason::ForceSaturation) << describe(t);
  EXPECT_STREQ(t.name(), "force_saturation");
  EXPECT_NEAR(t.time, 0.7, 1.5e-3);
  EXPECT_EQ(t.limit, 0.5);
  EXPECT_GT(t.value, 0.5);
  EXPECT_EQ(t.actuator, 1);  // |900| > |-700|
  EXPECT_EQ(rig.safeStateCalls(), 1);
}

TEST(SafetySupervisor, SaturationHalfOfTheTimeOrInShortBurstsNeverTrips) {
  IdealJointRig rig;
  SafetySupervisor s(dynamicLimits(), rig);
  // Every other tick for 5 s: the clock goes up and down by one tick.
  EXPECT_FALSE(feed(s, 5.0, [](double t) {
                 return tracking(0.0, 0.0, std::lround(t * 1e3) % 2 == 0);
               }).tripped());
  // 0.4 s bursts (below 0.5 s) every second.
  EXPECT_FALSE(
      feed(s, 5.0, [](double t) { return tracking(0.0, 0.0, std::fmod(t, 1.0) < 0.4); }).tripped());
}

TEST(SafetySupervisor, ALimitCycleOfTheTrackingErrorTripsAtItsEighthSwing) {
  IdealJointRig rig;
  SafetySupervisor s(dynamicLimits(), rig);  // 5 Hz high-pass, +-5 mrad, 8 swings in 0.5 s
  // A 20 Hz, 20 mrad limit cycle from t = 1 s (high-passed: 19.4 mrad, 14 deg ahead). The
  // high-passed error first leaves the band at about t = 1.001 s and swings to the other side
  // every half period (25 ms) after that: the 8th swing, and the trip, come near
  // t = 1.001 + 8 x 0.025 = 1.201 s.
  const Trip t = feed(s, 3.0, [](double time) {
    const double e =
        time >= 1.0 ? 0.02 * std::sin(2.0 * 3.141592653589793 * 20.0 * (time - 1.0)) : 0.0;
    return tracking(0.3, 0.3 - e);
  });
  ASSERT_EQ(t.what, TripReason::Oscillation) << describe(t);
  EXPECT_STREQ(t.name(), "oscillation");
  EXPECT_GT(t.time, 1.19);
  EXPECT_LT(t.time, 1.21);
  // The peak of the high-passed error: its steady 19.4 mrad, a little more in the first cycles
  // (the start transient of the high-pass).
  EXPECT_GT(t.value, 0.0194);
  EXPECT_LT(t.value, 0.022);
  EXPECT_EQ(t.limit, 0.005);
}

TEST(SafetySupervisor, ASlowTrackingErrorAStepAndSmallNoiseAreNoOscillation) {
  IdealJointRig rig;
  SafetySupervisor s(dynamicLimits(), rig);
  constexpr double kTwoPi = 2.0 * 3.141592653589793;
  // 30 mrad at 0.5 Hz (a lagging move): the 5 Hz high-pass leaves 3 mrad, inside the band.
  EXPECT_FALSE(feed(s, 6.0, [=](double t) {
                 return tracking(0.3, 0.3 - 0.03 * std::sin(kTwoPi * 0.5 * t));
               }).tripped());
  // A 0.2 rad step of the desired angle with a damped response (two overshoots): at most three
  // swings.
  EXPECT_FALSE(feed(s, 3.0, [=](double t) {
                 const double u = t - 1.0;
                 const double angle =
                     u < 0.0 ? 0.2 : 0.4 - 0.2 * std::exp(-4.0 * u) * std::cos(kTwoPi * 2.0 * u);
                 return tracking(u < 0.0 ? 0.2 : 0.4, angle);
               }).tripped());
  // 1 mrad of 100 Hz noise: inside the band, however often it changes sign.
  EXPECT_FALSE(feed(s, 2.0, [=](double t) {
                 return tracking(0.3, 0.3 + 0.001 * std::sin(kTwoPi * 100 * t));
               }).tripped());
  // 12 mrad at 4 Hz (slower than the detector's band): attenuated to 7.6 mrad, 8 swings take
  // 0.875 s > 0.5 s.
  EXPECT_FALSE(feed(s, 4.0, [=](double t) {
                 return tracking(0.3, 0.3 + 0.012 * std::sin(kTwoPi * 4 * t));
               }).tripped());
}

TEST(SafetySupervisor, ATrackingErrorBeyondItsLimitForTrackingErrorTimeTrips) {
  IdealJointRig rig;
  SafetySupervisor s(dynamicLimits(), rig);  // 0.1 rad for 0.2 s
  // 0.15 rad behind from t = 1 s (a stalled arm): trips at t = 1.2 s.
  const Trip t = feed(s, 3.0, [](double time) { return tracking(0.4, time >= 1.0 ? 0.25 : 0.4); });
  ASSERT_EQ(t.what, TripReason::TrackingError) << describe(t);
  EXPECT_STREQ(t.name(), "tracking_error");
  EXPECT_NEAR(t.time, 1.2, 1.5e-3);
  EXPECT_NEAR(t.value, 0.15, 1e-12);
  EXPECT_EQ(t.limit, 0.1);
  // 0.15 s beyond the limit, then back: no trip.
  EXPECT_FALSE(feed(s, 3.0, [](double time) {
                 return tracking(0.4, time >= 1.0 && time < 1.15 ? 0.28 : 0.4 - 0.001 * time);
               }).tripped());
}

TEST(SafetySupervisor, AfterContactTheTrackingChecksAreSuspended) {
  IdealJointRig rig;
  SafetySupervisor s(dynamicLimits(), rig);
  // The arm blocked by an obstacle 0.3 rad short of the desired angle, contact detected.
  EXPECT_FALSE(feed(s, 2.0, [](double) {
                 JointControlOutput out = tracking(0.5, 0.2);
                 out.contact = true;
                 return out;
               }).tripped());
}

TEST(SafetySupervisor, TheWatchdogAllowsTheLinkStartupGraceAtTheStartOfARun) {
  IdealJointRig rig;
  SupervisorLimits l;
  l.watchdogTimeout = 0.05;
  l.linkStartupGrace = 0.25;
  SafetySupervisor s(l, rig);
  s.beginRun(0.0);
  // No frame for 0.2 s at the start (beyond the 50 ms watchdog, within the grace): no trip.
  EXPECT_FALSE(s.noFreshFrame(0.2, 200).tripped());
  EXPECT_FALSE(s.check(frame(1), output(), Status::Ok, 0.2, 200).tripped());
  EXPECT_FALSE(s.noFreshFrame(0.24, 240).tripped());
  // After the grace the watchdog is 50 ms again.
  EXPECT_FALSE(s.check(frame(2), output(), Status::Ok, 0.3, 300).tripped());
  const Trip t = s.noFreshFrame(0.351, 351);
  EXPECT_EQ(t.what, TripReason::CommunicationLost);
  EXPECT_EQ(t.limit, 0.05);
  // No frame at all: the longest silence allowed at the start is the grace itself.
  SafetySupervisor fresh(l, rig);
  fresh.beginRun(0.0);
  EXPECT_FALSE(fresh.noFreshFrame(0.249, 249).tripped());
  const Trip g = fresh.noFreshFrame(0.2501, 250);
  EXPECT_EQ(g.what, TripReason::CommunicationLost);
  EXPECT_DOUBLE_EQ(g.value, 0.2501);
}

}  // namespace
}  // namespace rigbench::hw

// The control loop with the ideal test rig: tracking, every supervisor limit and sensor fault,
// emergency stop, abort and pause from other threads, telemetry drops, real-time statistics.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/trajectory/sinusoid.h"
#include "core/trajectory/standardTrajectory.h"
#include "hw/controlLoop.h"
#include "hw/idealJointRig.h"

namespace rigbench::hw {
namespace {

using test::Channel;
using test::Fault;
using test::IdealJointRig;
using test::IdealJointRigConfig;

ControlLoopConfig lockstepConfig(double duration = 2.5) {
  ControlLoopConfig c;
  c.duration = duration;
  c.asFastAsPossible = true;
  c.realtimePriority = false;
  c.lockMemory = false;
  return c;
}

ControlLoopConfig wallClockConfig(double duration) {
  ControlLoopConfig c;
  c.duration = duration;
  c.realtimePriority = false;  // the jitter test below asks for SCHED_FIFO; the others need not
  c.lockMemory = false;
  return c;
}

/// Everything one run needs, wired together.
struct Bench {
  explicit Bench(const SupervisorLimits& limits = {},
                 const ControlLoopConfig& loopConfig = lockstepConfig(),
                 const IdealJointRigConfig& rigConfig = lockstepRig(),
                 std::unique_ptr<Trajectory> traj = nullptr)
      : rig(rigConfig),
        trajectory(traj ? std::move(traj)
                        : std::make_unique<LinearParabolicBlend>(standardTrajectory())),
        law(JointControlLawConfig{}, *trajectory),
        supervisor(limits, rig),
        log(&telemetry.addConsumer("log", 1 << 14)),
        loop(std::make_unique<ControlLoop>(loopConfig, law, supervisor, rig, telemetry)) {}

  static IdealJointRigConfig lockstepRig() { return IdealJointRigConfig{}; }
  static IdealJointRigConfig wallClockRig() {
    IdealJointRigConfig c;
    c.lockstep = false;
    return c;
  }

  std::vector<TelemetrySample> drain() {
    std::vector<TelemetrySample> out;
    TelemetrySample s;
    while (log->tryPop(&s, 1)) out.push_back(s);
    return out;
  }

  IdealJointRig rig;
  std::unique_ptr<Trajectory> trajectory;
  JointControlLaw law;
  SafetySupervisor supervisor;
  Telemetry telemetry;
  Telemetry::Ring* log;
  std::unique_ptr<ControlLoop> loop;
};

/// The trip was recorded, the rig went to its safe state and no command followed it.
void expectSafelyTripped(const ExperimentResult& r, const Bench& b, TripReason reason) {
  EXPECT_EQ(r.outcome, RunOutcome::Tripped);
  EXPECT_EQ(r.trip.what, reason) << describe(r.trip);
  EXPECT_TRUE(b.supervisor.tripped());
  EXPECT_EQ(b.supervisor.lastTrip().what, reason);
  EXPECT_GE(b.rig.safeStateCalls(), 1);
  EXPECT_EQ(b.rig.writesAfterSafeState(), 0u);
  EXPECT_FALSE(b.rig.armed());
  EXPECT_EQ(r.ticks, r.trip.tick + 1);
}

// --- tracking ---------------------------------------------------------------------------------

TEST(ControlLoop, PdOnTheStandardTrajectoryTracksAndCompletes) {
  Bench b;
  const ExperimentResult r = b.loop->run();
  ASSERT_EQ(r.outcome, RunOutcome::Completed) << describe(r.trip);
  EXPECT_FALSE(r.trip.tripped());
  EXPECT_EQ(r.ticks, 2500u);  // 2.5 s at 1 kHz
  EXPECT_DOUBLE_EQ(r.runTime, 2.5);
  EXPECT_EQ(r.skippedPeriods, 0u);
  EXPECT_EQ(r.jitter.samples, 0u);  // as fast as possible: no wall clock
  ASSERT_EQ(r.drops.size(), 1u);
  EXPECT_EQ(r.drops[0].name, "log");
  EXPECT_EQ(r.drops[0].drops, 0u);
  EXPECT_EQ(b.rig.safeStateCalls(), 0);
  EXPECT_FALSE(b.rig.armed());

  const std::vector<TelemetrySample> samples = b.drain();
  ASSERT_EQ(samples.size(), 2500u);
  double sumSquares = 0.0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    EXPECT_EQ(samples[k].tick, k);
    EXPECT_DOUBLE_EQ(samples[k].time, static_cast<double>(k) * 1e-3);
    const double e = samples[k].desiredAngle - samples[k].angle;
    sumSquares += e * e;
  }
  const double rms = std::sqrt(sumSquares / static_cast<double>(samples.size()));
  // An exact plant and exact inertia: only the velocity filter's lag leaves an error. Ask for
  // an RMS error below 1 % of the 0.5 rad move.
  EXPECT_LT(rms, 0.005);
  // The trajectory ends at rest at 0 rad; the joint has settled there.
  EXPECT_NEAR(b.rig.angle(), 0.0, 2e-3);
  // The measured angle is the rig's true angle (exact kinematics from the sensors).
  EXPECT_NEAR(samples.back().angle, b.rig.angle(), 1e-3);
}

// --- one test per supervisor limit ------------------------------------------------------------

TEST(ControlLoopLimits, ForceCommandAboveTheLimitTrips) {
  SupervisorLimits limits;
  limits.maxForce = 50.0;  // the standard trajectory needs more than 100 N at its blends
  limits.forceFullScale = 2000.0;
  Bench b(limits);
  const ExperimentResult r = b.loop->run();
  expectSafelyTripped(r, b, TripReason::ForceLimit);
  EXPECT_STREQ(r.trip.signal, "force command");
  EXPECT_DOUBLE_EQ(r.trip.limit, 50.0);
  EXPECT_GT(std::fabs(r.trip.value), 50.0);
  // The rig never received the offending command: every force it saw was within the limit.
  EXPECT_LE(std::fabs(b.rig.lastFrame().force[0]), 50.0);
  EXPECT_LE(std::fabs(b.rig.lastFrame().force[1]), 50.0);
}

TEST(ControlLoopLimits, SensedForceAboveTheLimitTrips) {
  Bench b;  // maxForce 1000 N, full scale 2000 N
  b.rig.inject(Fault::Value, Channel::Force2, 400, 1500.0);
  const ExperimentResult r = b.loop->run();
  expectSafelyTripped(r, b, TripReason::ForceLimit);
  EXPECT_STREQ(r.trip.signal, "load-cell force");
  EXPECT_EQ(r.trip.actuator, 2);
  EXPECT_EQ(r.trip.tick, 400u);
  EXPECT_DOUBLE_EQ(r.trip.value, 1500.0);
  EXPECT_DOUBLE_EQ(r.trip.limit, 1000.0);
  EXPECT_DOUBLE_EQ(r.trip.time, 0.4);
}

TEST(ControlLoopLimits, ValveCurrentAboveTheLimitTrips) {
  IdealJointRigConfig rigConfig;
  rigConfig.valveCurrentPerNewton = 0.0013;  // K_a of Fig. 2.4
  SupervisorLimits limits;
  limits.maxValveCurrent = 0.05;  // about 38 N
  Bench b(limits, lockstepConfig(), rigConfig);
  const ExperimentResult r = b.loop->run();
  expectSafelyTripped(r, b, TripReason::ValveCurrentLimit);
  EXPECT_STREQ(r.trip.signal, "valve current");
  EXPECT_DOUBLE_EQ(r.trip.limit, 0.05);
  EXPECT_GT(std::fabs(r.trip.value), 0.05);
  const double reported =
      b.rig.lastFrame().valveCurrent[static_cast<std::size_t>(r.trip.actuator - 1)];
  EXPECT_DOUBLE_EQ(r.trip.value, reported);
}

TEST(ControlLoopLimits, LvdtOutsideTheStrokeTrips) {
  // A 0.25 rad sine about 0: going negative lengthens actuator 2 (eq. 3.2), whose LVDT passes
  // 25 mm near -0.2 rad.
  SupervisorLimits limits;
  limits.maxLvdt = 0.025;
  limits.minAngle = -0.5;
  Bench b(limits, lockstepConfig(), Bench::lockstepRig(),
          std::make_unique<Sinusoid>(0.0, 0.25, 1.0, M_PI, 2.0));
  const JointGeometry g = JointGeometry::thesisTable31();
  const double lvdtAtStart = inverseKinematics(g, 0.0)(1) - g.rho20;
  ASSERT_LT(lvdtAtStart, 0.025);  // starts inside the stroke
  const ExperimentResult r = b.loop->run();
  expectSafelyTripped(r, b, TripReason::StrokeLimit);
  EXPECT_STREQ(r.trip.signal, "lvdt");
  EXPECT_EQ(r.trip.actuator, 2);
  EXPECT_DOUBLE_EQ(r.trip.limit, 0.025);
  EXPECT_GT(r.trip.value, 0.025);
  EXPECT_DOUBLE_EQ(r.trip.value, b.rig.lastFrame().lvdt[1]);
  EXPECT_GT(r.trip.tick, 0u);
}

TEST(ControlLoopLimits, JointAngleOutsideItsRangeTrips) {
  SupervisorLimits limits;
  limits.maxAngle = 0.3;  // the standard trajectory rises to 0.5 rad
  Bench b(limits);
  const ExperimentResult r = b.loop->run();
  expectSafelyTripped(r, b, TripReason::AngleLimit);
  EXPECT_STREQ(r.trip.signal, "joint angle");
  EXPECT_DOUBLE_EQ(r.trip.limit, 0.3);
  EXPECT_GT(r.trip.value, 0.3);
  EXPECT_LT(r.trip.value, 0.3 + 0.6e-3);  // caught within one tick at about 0.51 rad/s
  EXPECT_NEAR(r.trip.value, b.rig.angle(), 1e-3);
}

TEST(ControlLoopLimits, JointVelocityAboveTheLimitTrips) {
  SupervisorLimits limits;
  limits.maxVelocity = 0.3;  // the standard trajectory's line speed is 0.513 rad/s
  Bench b(limits);
  const ExperimentResult r = b.loop->run();
  expectSafelyTripped(r, b, TripReason::VelocityLimit);
  EXPECT_STREQ(r.trip.signal, "joint velocity");
  EXPECT_DOUBLE_EQ(r.trip.limit, 0.3);
  EXPECT_GT(std::fabs(r.trip.value), 0.3);
  EXPECT_LT(r.trip.time, 1.0);  // during the rise
}

TEST(ControlLoopLimits, VanishedRigTripsTheWatchdog) {
  SupervisorLimits limits;
  limits.watchdogTimeout = 0.02;
  Bench b(limits);
  b.rig.inject(Fault::Vanished, Channel::Lvdt1, 300);
  const ExperimentResult r = b.loop->run();
  expectSafelyTripped(r, b, TripReason::CommunicationLost);
  EXPECT_STREQ(r.trip.signal, "frame");
  EXPECT_DOUBLE_EQ(r.trip.limit, 0.02);
  // Last fresh frame at tick 299; the trip comes at the first tick past 20 ms of silence.
  EXPECT_GT(r.trip.value, 0.02);
  EXPECT_LE(r.trip.value, 0.02 + 1.5e-3);
  EXPECT_EQ(r.staleFrames, r.ticks - 300);
  EXPECT_EQ(b.rig.writes(), 300u);
}

TEST(ControlLoopTelemetry, ATickWithoutAFreshFrameIsPublishedAsAGapNotAsZerosAndCounted) {
  SupervisorLimits limits;
  limits.watchdogTimeout = 0.02;
  Bench b(limits);
  b.rig.inject(Fault::Vanished, Channel::Lvdt1, 300);
  const ExperimentResult r = b.loop->run();
  ASSERT_EQ(r.outcome, RunOutcome::Tripped);
  const std::vector<TelemetrySample> samples = b.drain();
  // Every tick is published (the stale ones used to be left out: the record fell short of the
  // ticks, and a consumer could not tell a gap from a lost sample).
  ASSERT_EQ(samples.size(), r.ticks);
  ASSERT_GT(r.staleFrames, 0u);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const TelemetrySample& s = samples[k];
    EXPECT_EQ(s.tick, k);
    EXPECT_TRUE(std::isnan(s.wakeLatency));  // as fast as possible: no wall clock
    if (k < 300) {
      EXPECT_TRUE(s.fresh) << k;
      EXPECT_EQ(s.staleTicks, 0u) << k;
      continue;
    }
    EXPECT_FALSE(s.fresh) << k;
    EXPECT_EQ(s.staleTicks, k - 299) << k;
    EXPECT_DOUBLE_EQ(s.time, static_cast<double>(k) * 1e-3);
    for (double v : {s.angle, s.velocity, s.desiredAngle, s.torque, s.forceCommand[0],
                     s.forceCommand[1], s.sensedForce[0], s.lvdt[1]}) {
      EXPECT_TRUE(std::isnan(v)) << "tick " << k << ": " << v;
    }
  }
  EXPECT_EQ(samples.back().staleTicks, r.staleFrames);
}

// --- one test per sensor fault ----------------------------------------------------------------

TEST(ControlLoopSensorFaults, NanLvdtTrips) {
  Bench b;
  b.rig.inject(Fault::NotFinite, Channel::Lvdt2, 700);
  const ExperimentResult r = b.loop->run();
  expectSafelyTripped(r, b, TripReason::SensorNotFinite);
  EXPECT_STREQ(r.trip.signal, "lvdt");
  EXPECT_EQ(r.trip.actuator, 2);
  EXPECT_EQ(r.trip.tick, 700u);
  EXPECT_TRUE(std::isnan(r.trip.value));
}

TEST(ControlLoopSensorFaults, NanForceTrips) {
  Bench b;
  b.rig.inject(Fault::NotFinite, Channel::Force1, 10);
  const ExperimentResult r = b.loop->run();
  expectSafelyTripped(r, b, TripReason::SensorNotFinite);
  EXPECT_STREQ(r.trip.signal, "load-cell force");
  EXPECT_EQ(r.trip.actuator, 1);
  EXPECT_EQ(r.trip.tick, 10u);
}

TEST(ControlLoopSensorFaults, OutOfRangeLvdtTrips) {
  Bench b;  // LVDT full scale 40 mm
  b.rig.inject(Fault::Value, Channel::Lvdt1, 250, 0.05);
  const ExperimentResult r = b.loop->run();
  expectSafelyTripped(r, b, TripReason::SensorOutOfRange);
  EXPECT_STREQ(r.trip.signal, "lvdt");
  EXPECT_EQ(r.trip.actuator, 1);
  EXPECT_EQ(r.trip.tick, 250u);
  EXPECT_DOUBLE_EQ(r.trip.value, 0.05);
  EXPECT_DOUBLE_EQ(r.trip.limit, 0.04);
}

TEST(ControlLoopSensorFaults, OutOfRangeForceTrips) {
  Bench b;  // force full scale 2000 N
  b.rig.inject(Fault::Value, Channel::Force1, 250, -2500.0);
  const ExperimentResult r = b.loop->run();
  expectSafelyTripped(r, b, TripReason::SensorOutOfRange);
  EXPECT_STREQ(r.trip.signal, "load-cell force");
  EXPECT_DOUBLE_EQ(r.trip.value, -2500.0);
  EXPECT_DOUBLE_EQ(r.trip.limit, 2000.0);
}

TEST(ControlLoopSensorFaults, FrozenLvdtWhileTheOtherShowsMotionTrips) {
  SupervisorLimits limits;
  limits.frozenSamples = 20;
  Bench b(limits);
  b.rig.inject(Fault::Frozen, Channel::Lvdt1, 300);  // mid-rise: the joint moves at 0.51 rad/s
  const ExperimentResult r = b.loop->run();
  expectSafelyTripped(r, b, TripReason::SensorFrozen);
  EXPECT_STREQ(r.trip.signal, "lvdt");
  EXPECT_EQ(r.trip.actuator, 1);
  EXPECT_DOUBLE_EQ(r.trip.value, 20.0);
  EXPECT_DOUBLE_EQ(r.trip.limit, 20.0);
  // Frames from 300 on repeat frame 300's value. Near 0.15 rad actuator 1 moves about a third of
  // actuator 2 (J_1 / J_2), 6e-6 m per tick, so the evidence (2 counts, 3.56e-5 m) shows after
  // about 6 ticks, and 20 counted samples later the sensor is declared frozen.
  EXPECT_GT(r.trip.tick, 320u);
  EXPECT_LT(r.trip.tick, 335u);
}

TEST(ControlLoopSensorFaults, FrozenForceWhileItsCommandMovesTrips) {
  SupervisorLimits limits;
  limits.frozenSamples = 10;
  Bench b(limits);
  b.rig.inject(Fault::Frozen, Channel::Force2, 100);
  const ExperimentResult r = b.loop->run();
  expectSafelyTripped(r, b, TripReason::SensorFrozen);
  EXPECT_STREQ(r.trip.signal, "load-cell force");
  EXPECT_EQ(r.trip.actuator, 2);
  EXPECT_DOUBLE_EQ(r.trip.value, 10.0);
}

TEST(ControlLoopSensorFaults, QuantisedSensorsAtTheSingularityAreNotFrozen) {
  // 12-bit sensors (model sheet): near gamma = 0 LVDT 1 is insensitive (J_1 = 0) and stays on
  // one count while the controller still changes its commands; the default limits allow it.
  IdealJointRigConfig rigConfig;
  rigConfig.lvdtResolution = 1.78e-5;
  rigConfig.forceResolution = 0.37;
  Bench b({}, lockstepConfig(4.0), rigConfig);
  const ExperimentResult r = b.loop->run();
  EXPECT_EQ(r.outcome, RunOutcome::Completed) << describe(r.trip);
  EXPECT_NEAR(b.rig.angle(), 0.0, 0.01);
}

// --- latch and re-arm -------------------------------------------------------------------------

TEST(ControlLoop, ReArmIsRefusedUntilTheTripIsAcknowledged) {
  Bench b;
  b.rig.inject(Fault::NotFinite, Channel::Lvdt1, 100);
  ASSERT_EQ(b.loop->run().outcome, RunOutcome::Tripped);
  const int armCalls = b.rig.armCalls();

  b.rig.restart(0.0);
  const ExperimentResult refused = b.loop->run();
  EXPECT_EQ(refused.outcome, RunOutcome::Refused);
  EXPECT_EQ(refused.ticks, 0u);
  EXPECT_NE(refused.warning.find("sensor_not_finite"), std::string::npos) << refused.warning;
  EXPECT_EQ(b.supervisor.arm(), Status::Error);
  EXPECT_EQ(b.rig.armCalls(), armCalls);  // the rig was never asked
  EXPECT_FALSE(b.rig.armed());

  b.supervisor.acknowledge();
  b.drain();
  const ExperimentResult again = b.loop->run();
  EXPECT_EQ(again.outcome, RunOutcome::Completed) << describe(again.trip);
  EXPECT_EQ(b.supervisor.lastTrip().what, TripReason::SensorNotFinite);  // the record is kept
  EXPECT_EQ(b.supervisor.tripCount(), 1u);
}

TEST(ControlLoop, RefusedArmByTheBackendEndsTheRunRefused) {
  Bench b;
  b.rig.refuseArm(true);
  const ExperimentResult r = b.loop->run();
  EXPECT_EQ(r.outcome, RunOutcome::Refused);
  EXPECT_NE(r.warning.find("ideal"), std::string::npos) << r.warning;
  EXPECT_FALSE(b.telemetry.sealed());
}

// --- other threads ----------------------------------------------------------------------------

/// Waits until the loop has run n ticks (the loop may not have started yet); gives up after 20 s.
void waitForTicks(const ControlLoop& loop, std::uint64_t n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (loop.ticks() < n && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

TEST(ControlLoopThreads, EmergencyStopFromAnotherThreadTrips) {
  Bench b({}, wallClockConfig(30.0), Bench::wallClockRig());
  std::thread operatorThread([&b] {
    waitForTicks(*b.loop, 50);
    b.supervisor.emergencyStop();
  });
  const ExperimentResult r = b.loop->run();
  operatorThread.join();
  expectSafelyTripped(r, b, TripReason::EmergencyStop);
  EXPECT_STREQ(r.trip.signal, "operator");
  EXPECT_GE(r.ticks, 50u);
  EXPECT_LT(r.runTime, 30.0);
  EXPECT_EQ(b.supervisor.arm(), Status::Error);  // still engaged
  b.supervisor.acknowledge();
  EXPECT_EQ(b.supervisor.arm(), Status::Ok);
}

TEST(ControlLoopThreads, AbortFromAnotherThreadEndsTheRunAborted) {
  Bench b({}, wallClockConfig(30.0), Bench::wallClockRig());
  std::thread operatorThread([&b] {
    waitForTicks(*b.loop, 50);
    b.loop->abort();
  });
  const ExperimentResult r = b.loop->run();
  operatorThread.join();
  EXPECT_EQ(r.outcome, RunOutcome::Aborted);
  EXPECT_FALSE(r.trip.tripped());
  EXPECT_FALSE(b.supervisor.tripped());
  EXPECT_GE(r.ticks, 50u);
  EXPECT_EQ(b.rig.safeStateCalls(), 1);
  EXPECT_FALSE(b.rig.armed());
  EXPECT_EQ(b.supervisor.arm(), Status::Ok);  // an abort is not a trip: no acknowledge needed
}

TEST(ControlLoopThreads, PauseFromAnotherThreadStopsTheRunTimeAndHoldsTheJoint) {
  Bench b({}, wallClockConfig(0.4), Bench::wallClockRig());
  double pausedRunTime = -1.0, laterRunTime = -2.0;
  std::thread operatorThread([&] {
    waitForTicks(*b.loop, 150);  // on the rise
    b.loop->pause(true);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    pausedRunTime = b.loop->runTime();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    laterRunTime = b.loop->runTime();
    b.loop->pause(false);
  });
  const ExperimentResult r = b.loop->run();
  operatorThread.join();
  ASSERT_EQ(r.outcome, RunOutcome::Completed) << describe(r.trip);
  EXPECT_DOUBLE_EQ(pausedRunTime, laterRunTime);
  EXPECT_GT(pausedRunTime, 0.1);
  EXPECT_GT(r.pausedTicks, 50u);
  EXPECT_DOUBLE_EQ(r.runTime, 0.4);
  EXPECT_GE(r.pausedPeriods, r.pausedTicks);
  EXPECT_EQ(r.ticks + r.skippedPeriods, 400u + r.pausedPeriods);

  // While paused the desired angle stood still and the joint held it.
  const std::vector<TelemetrySample> samples = b.drain();
  double desired = std::nan("");
  std::uint64_t paused = 0;
  for (const TelemetrySample& s : samples) {
    if (!s.paused) continue;
    if (std::isnan(desired)) desired = s.desiredAngle;
    EXPECT_EQ(s.desiredAngle, desired);
    ++paused;
  }
  EXPECT_EQ(paused, r.pausedTicks);
  EXPECT_NEAR(samples.back().angle, samples.back().desiredAngle, 0.01);
}

TEST(ControlLoopThreads, AGainChangeFromAnotherThreadTakesEffectAtATickBoundary) {
  Bench b({}, wallClockConfig(0.4), Bench::wallClockRig());
  RetuneChannel channel(b.law.config());
  b.loop->attachRetuneChannel(&channel);
  JointControlLawConfig next = b.law.config();
  next.pd.gains.kp = 400.0;
  next.pd.gains.kd = 28.0;
  std::uint64_t id = 0;
  std::thread operatorThread([&] {
    waitForTicks(*b.loop, 100);
    id = channel.offer(next, nullptr);
  });
  const ExperimentResult r = b.loop->run();
  operatorThread.join();
  ASSERT_EQ(r.outcome, RunOutcome::Completed) << describe(r.trip);
  RetuneRecord record;
  ASSERT_TRUE(channel.collectApplied(&record));
  EXPECT_EQ(record.id, id);
  EXPECT_GE(record.tick, 100u);
  EXPECT_LT(record.tick, r.ticks);
  EXPECT_DOUBLE_EQ(b.law.config().pd.gains.kp, 400.0);
  // The tick that took the change computed its torque with the new gains: at that sample
  // tau = I^ (gamma_des'' + Kp e + Kd e') with the samples' own values.
  for (const TelemetrySample& s : b.drain()) {
    if (s.tick != record.tick) continue;
    const double tau = 0.71 * (s.desiredAcceleration + 400.0 * (s.desiredAngle - s.angle) +
                               28.0 * (s.desiredVelocity - s.velocity));
    EXPECT_NEAR(s.torque, tau, 1e-9);
  }
}

// --- telemetry and real time ------------------------------------------------------------------

TEST(ControlLoopTelemetry, AStalledConsumerDropsAndCountsWhileTheLoopKeepsItsPeriod) {
  Bench b({}, wallClockConfig(0.3), Bench::wallClockRig());
  b.telemetry.addConsumer("stalled", 16);  // never read
  const ExperimentResult r = b.loop->run();
  ASSERT_EQ(r.outcome, RunOutcome::Completed) << describe(r.trip);
  EXPECT_EQ(r.ticks + r.skippedPeriods, 300u);  // every period accounted for
  ASSERT_EQ(r.drops.size(), 2u);
  EXPECT_EQ(r.drops[0].name, "log");
  EXPECT_EQ(r.drops[0].drops, 0u);
  EXPECT_EQ(r.drops[1].name, "stalled");
  EXPECT_EQ(r.drops[1].drops, r.ticks - 16);
  EXPECT_EQ(b.drain().size(), r.ticks);  // the other consumer got every sample
}

TEST(ControlLoopTelemetry, RegisteringAConsumerDuringARunIsRefused) {
  Bench b({}, wallClockConfig(10.0), Bench::wallClockRig());
  b.loop->start();
  EXPECT_THROW(b.telemetry.addConsumer("late", 16), std::logic_error);
  b.loop->abort();
  EXPECT_EQ(b.loop->wait().outcome, RunOutcome::Aborted);
  EXPECT_NO_THROW(b.telemetry.addConsumer("late", 16));
}

TEST(ControlLoopRealTime, HalfASecondAt1kHzReportsJitterStatistics) {
  ControlLoopConfig config = wallClockConfig(0.5);
  config.realtimePriority = true;  // granted or not, the run goes on (with a warning)
  config.lockMemory = true;
  Bench b({}, config, Bench::wallClockRig());
  const std::string warning = b.loop->start();
  const ExperimentResult r = b.loop->wait();
  ASSERT_EQ(r.outcome, RunOutcome::Completed) << describe(r.trip);
  EXPECT_EQ(warning, r.warning);
  EXPECT_EQ(r.warning.empty(), r.realtimeScheduling && r.memoryLocked);
  EXPECT_EQ(r.ticks + r.skippedPeriods, 500u);
  EXPECT_EQ(r.jitter.samples, r.ticks);
  EXPECT_LE(r.jitter.p50, r.jitter.p99);
  EXPECT_LE(r.jitter.p99, r.jitter.p999);
  EXPECT_LE(r.jitter.p999, r.jitter.max);
  EXPECT_GE(r.jitter.p50, 0.0);
  EXPECT_GE(r.skippedPeriods, r.overruns);
  EXPECT_EQ(r.overrunLog.size(), std::min<std::uint64_t>(r.overruns, config.overrunLogCapacity));
  for (const OverrunRecord& o : r.overrunLog) {
    EXPECT_GE(o.missedPeriods, 1u);
    EXPECT_GE(o.lateness, 1e-3 * static_cast<double>(o.missedPeriods));
  }
  // Every sample carries its tick's wake-up latency, so a consumer can show the jitter live:
  // the largest of them is the loop's own maximum.
  double largest = 0.0;
  for (const TelemetrySample& s : b.drain()) {
    ASSERT_TRUE(std::isfinite(s.wakeLatency) && s.wakeLatency >= 0.0) << "tick " << s.tick;
    largest = std::max(largest, s.wakeLatency);
  }
  EXPECT_NEAR(largest, r.jitter.max, 1e-9);
  RecordProperty("p50_us", std::to_string(r.jitter.p50 * 1e6));
  RecordProperty("p999_us", std::to_string(r.jitter.p999 * 1e6));
  std::printf("jitter p50 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us, overruns %llu, %s\n",
              r.jitter.p50 * 1e6, r.jitter.p99 * 1e6, r.jitter.p999 * 1e6, r.jitter.max * 1e6,
              static_cast<unsigned long long>(r.overruns),
              r.warning.empty() ? "SCHED_FIFO + mlockall" : r.warning.c_str());
}

TEST(ControlLoopRealTime, AStalledTickSkipsWholePeriodsAndTimeStampsTheOverrun) {
  Bench b({}, wallClockConfig(0.2), Bench::wallClockRig());
  b.rig.stallOnce(50, std::chrono::microseconds(3500));  // tick 50 takes 3.5 periods
  const ExperimentResult r = b.loop->run();
  ASSERT_EQ(r.outcome, RunOutcome::Completed) << describe(r.trip);
  EXPECT_EQ(r.ticks + r.skippedPeriods, 200u);
  EXPECT_GE(r.skippedPeriods, 2u);
  ASSERT_GE(r.overruns, 1u);
  bool found = false;
  for (const OverrunRecord& o : r.overrunLog) {
    if (o.tick != 51) continue;  // the tick after the stall woke late
    found = true;
    EXPECT_GE(o.missedPeriods, 2u);
    EXPECT_GE(o.lateness, 2.5e-3);
    EXPECT_GT(o.time, 0.05);
  }
  EXPECT_TRUE(found);
  // The deadlines kept their phase: the run still took 200 periods of run time.
  EXPECT_DOUBLE_EQ(r.runTime, 0.2);
}

// A stall in the last ticks makes the wake-up skip past the end of the run: that wake-up runs no
// tick, so it is not a jitter sample either (the counting rule jitter.samples = ticks holds).
TEST(ControlLoopRealTime, AnOverrunThatEndsTheRunIsNotCountedAsAJitterSample) {
  Bench b({}, wallClockConfig(0.1), Bench::wallClockRig());
  b.rig.stallOnce(97, std::chrono::microseconds(5000));  // 5 periods late, 2 were left
  const ExperimentResult r = b.loop->run();
  ASSERT_EQ(r.outcome, RunOutcome::Completed) << describe(r.trip);
  EXPECT_EQ(r.ticks + r.skippedPeriods, 100u);
  EXPECT_GE(r.overruns, 1u);
  EXPECT_EQ(r.jitter.samples, r.ticks);
  EXPECT_DOUBLE_EQ(r.runTime, 0.1);
}

// --- configuration ----------------------------------------------------------------------------

TEST(ControlLoopConfig, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(ControlLoopConfig{}.isValid(&error)) << error;
}

TEST(ControlLoopConfig, RatesAbove5kHzAreRejectedWithTheValue) {
  ControlLoopConfig c;
  c.rateHz = 6000.0;
  c.priority = 0;
  std::string error;
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_NE(error.find("ControlLoopConfig.rateHz = 6000"), std::string::npos) << error;
  EXPECT_NE(error.find("ControlLoopConfig.priority = 0"), std::string::npos) << error;
}

TEST(ControlLoopConfig, AsFastAsPossibleNeedsALockstepBackend) {
  IdealJointRig rig(Bench::wallClockRig());
  const LinearParabolicBlend trajectory = standardTrajectory();
  JointControlLaw law(JointControlLawConfig{}, trajectory);
  SafetySupervisor supervisor(SupervisorLimits{}, rig);
  Telemetry telemetry;
  try {
    ControlLoop loop(lockstepConfig(), law, supervisor, rig, telemetry);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("asFastAsPossible"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ideal"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rigbench::hw

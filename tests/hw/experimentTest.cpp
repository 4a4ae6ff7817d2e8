// Experiments: validation, lossless JSON round trip, clear errors for bad files, and a run.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "hw/experiment.h"
#include "hw/idealJointRig.h"

namespace rigbench::hw {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string errorOf(const std::string& json) {
  try {
    experimentFromJson(json);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

/// Every field away from its default, with values that print with many digits.
Experiment unusualExperiment() {
  Experiment e;
  e.name = "robustness run \"I^ = 0.36\"";
  e.backend = "ideal";
  e.forceLoop = "lead_lag";
  JointControlLawConfig& c = e.law;
  c.geometry.k1 = 0.2230000000000001;
  c.geometry.k2 = 0.1 + 0.2;
  c.geometry.r = 1.0 / 15.0;
  c.geometry.rho10 = 0.22091;
  c.geometry.rho20 = 0.22043;
  c.geometry.psi = 0.6331;
  c.velocity.sampleTime = 1.0 / 3000.0;
  c.velocity.lowPassPole = 0.9390999;
  c.velocity.loadCellStiffness = Eigen::Vector2d(3.7592e6, 3.7e6 / 3.0);
  c.controller = ControllerKind::HInfLead;
  c.pd.gains.kp = 600.123456789;
  c.pd.gains.kd = 35.0 / 3.0;
  c.pd.inertiaEstimate = 0.36;
  c.pd.feedforward = false;
  c.pid.gains = {100.0 / 7.0, 18.85, 0.1};
  c.pid.inertiaEstimate = 0.2;
  c.pid.sampleTime = 1.0 / 3000.0;
  c.pid.feedforward = false;
  c.pid.integralTorqueLimit = 12.5;
  c.pid.torqueLimit = 40.0 / 3.0;
  c.hinf.spec.omegaA = 14.999999;
  c.hinf.inertiaEstimate = 0.71 / 3.0;
  c.hinf.sampleTime = 1.0 / 3000.0;
  c.hinf.feedforward = false;
  c.allocation = AllocationKind::MinimumTwoNorm;
  c.preloadN = 50.0 / 3.0;
  c.variableBandwidthFaN = 200.0 / 7.0;
  c.contactRegulation = true;
  c.contact.forceStepThreshold = 9.5;
  c.contact.actuator = 1;
  c.contactTorque = -4.91 / 3.0;
  c.maxPushForce = 850.5;
  c.maxPullForce = -650.25;
  e.trajectory.kind = TrajectoryKind::Chirp;
  e.trajectory.offset = 0.25 / 3.0;
  e.trajectory.amplitude = 0.1 / 7.0;
  e.trajectory.f0Hz = 0.3;
  e.trajectory.f1Hz = 9.0 / 7.0;
  e.trajectory.logarithmic = true;
  e.trajectory.duration = 2.0 / 3.0;
  ControlLoopConfig& l = e.loop;
  l.rateHz = 3000.0;
  l.duration = 10.0 / 3.0;
  l.asFastAsPossible = true;
  l.realtimePriority = false;
  l.priority = 42;
  l.lockMemory = false;
  l.cpu = 1;
  l.overrunLogCapacity = 77;
  l.jitterBinWidth = 2.5e-7;
  l.jitterBins = 12345;
  SupervisorLimits& s = e.limits;
  s.maxForce = 950.0 / 3.0;
  s.maxValveCurrent = 0.9;
  s.minLvdt = -0.03 / 7.0;
  s.maxLvdt = 0.0333;
  s.minAngle = -0.3;
  s.maxAngle = 0.7 + 1e-12;
  s.maxVelocity = 2.0 / 3.0;
  s.lvdtFullScale = 0.0365;
  s.forceFullScale = 1999.5;
  s.frozenSamples = 33;
  s.frozenLvdtMotion = 1e-4 / 3.0;
  s.frozenForceMotion = 2.0 / 3.0;
  s.watchdogTimeout = 0.03 / 7.0;
  s.linkStartupGrace = 0.4 / 3.0;
  s.maxSaturationTime = 0.7 / 3.0;
  s.oscillationCornerHz = 7.0 / 3.0;
  s.oscillationAmplitude = std::numeric_limits<double>::infinity();  // off
  s.oscillationSwings = 13;
  s.oscillationTime = 0.13 / 3.0;
  s.maxTrackingError = 0.2 / 3.0;
  s.trackingErrorTime = 0.17 / 3.0;
  e.checks.plantInertia = 0.7 / 3.0;
  e.checks.maxCrossoverFraction = 0.5 / 3.0;
  e.checks.settleMargin = 0.1 / 3.0;
  e.overrideDesignCheck = true;
  s.frozenCurrentMotion = 0.003 / 7.0;
  DirectCommand& d = e.direct;
  d.enabled = true;
  d.mode = CommandMode::ValveCurrent;
  d.hold = {-0.1673 / 3.0, 0.01 / 7.0};
  d.actuator = 1;
  d.levels = {-0.01 / 3.0, 0.0, 0.005};
  d.levelHoldS = 0.3 / 7.0;
  d.prbsAmplitude = 0.02 / 3.0;
  d.prbsStartS = 0.2 / 3.0;
  d.prbsDuration = 2.0 / 3.0;
  d.prbsBitPeriod = 1.0 / 3000.0;
  d.prbsRegister = 11;
  d.prbsSeed = 77;
  d.limit = 0.6;
  return e;
}

void expectSame(const Experiment& a, const Experiment& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.backend, b.backend);
  EXPECT_EQ(a.forceLoop, b.forceLoop);
  const JointControlLawConfig &x = a.law, &y = b.law;
  EXPECT_EQ(x.geometry.k1, y.geometry.k1);
  EXPECT_EQ(x.geometry.k2, y.geometry.k2);
  EXPECT_EQ(x.geometry.r, y.geometry.r);
  EXPECT_EQ(x.geometry.rho10, y.geometry.rho10);
  EXPECT_EQ(x.geometry.rho20, y.geometry.rho20);
  EXPECT_EQ(x.geometry.psi, y.geometry.psi);
  EXPECT_EQ(x.velocity.sampleTime, y.velocity.sampleTime);
  EXPECT_EQ(x.velocity.lowPassPole, y.velocity.lowPassPole);
  EXPECT_EQ(x.velocity.loadCellStiffness, y.velocity.loadCellStiffness);
  EXPECT_EQ(x.controller, y.controller);
  EXPECT_EQ(x.pd.gains.kp, y.pd.gains.kp);
  EXPECT_EQ(x.pd.gains.kd, y.pd.gains.kd);
  EXPECT_EQ(x.pd.inertiaEstimate, y.pd.inertiaEstimate);
  EXPECT_EQ(x.pd.feedforward, y.pd.feedforward);
  EXPECT_EQ(x.pid.gains.kp, y.pid.gains.kp);
  EXPECT_EQ(x.pid.gains.kd, y.pid.gains.kd);
  EXPECT_EQ(x.pid.gains.ki, y.pid.gains.ki);
  EXPECT_EQ(x.pid.inertiaEstimate, y.pid.inertiaEstimate);
  EXPECT_EQ(x.pid.sampleTime, y.pid.sampleTime);
  EXPECT_EQ(x.pid.feedforward, y.pid.feedforward);
  EXPECT_EQ(x.pid.integralTorqueLimit, y.pid.integralTorqueLimit);
  EXPECT_EQ(x.pid.torqueLimit, y.pid.torqueLimit);
  EXPECT_EQ(x.hinf.spec.omegaA, y.hinf.spec.omegaA);
  EXPECT_EQ(x.hinf.inertiaEstimate, y.hinf.inertiaEstimate);
  EXPECT_EQ(x.hinf.sampleTime, y.hinf.sampleTime);
  EXPECT_EQ(x.hinf.feedforward, y.hinf.feedforward);
  EXPECT_EQ(x.allocation, y.allocation);
  EXPECT_EQ(x.preloadN, y.preloadN);
  EXPECT_EQ(x.variableBandwidthFaN, y.variableBandwidthFaN);
  EXPECT_EQ(x.contactRegulation, y.contactRegulation);
  EXPECT_EQ(x.contact.forceStepThreshold, y.contact.forceStepThreshold);
  EXPECT_EQ(x.contact.actuator, y.contact.actuator);
  EXPECT_EQ(x.contactTorque, y.contactTorque);
  EXPECT_EQ(x.maxPushForce, y.maxPushForce);
  EXPECT_EQ(x.maxPullForce, y.maxPullForce);
  const TrajectorySpec &p = a.trajectory, &q = b.trajectory;
  EXPECT_EQ(p.kind, q.kind);
  EXPECT_EQ(p.times, q.times);
  EXPECT_EQ(p.positions, q.positions);
  EXPECT_EQ(p.acceleration, q.acceleration);
  EXPECT_EQ(p.stepTime, q.stepTime);
  EXPECT_EQ(p.from, q.from);
  EXPECT_EQ(p.to, q.to);
  EXPECT_EQ(p.offset, q.offset);
  EXPECT_EQ(p.amplitude, q.amplitude);
  EXPECT_EQ(p.frequencyHz, q.frequencyHz);
  EXPECT_EQ(p.phase, q.phase);
  EXPECT_EQ(p.f0Hz, q.f0Hz);
  EXPECT_EQ(p.f1Hz, q.f1Hz);
  EXPECT_EQ(p.logarithmic, q.logarithmic);
  EXPECT_EQ(p.bitPeriod, q.bitPeriod);
  EXPECT_EQ(p.registerLength, q.registerLength);
  EXPECT_EQ(p.seed, q.seed);
  EXPECT_EQ(p.duration, q.duration);
  const ControlLoopConfig &l = a.loop, &m = b.loop;
  EXPECT_EQ(l.rateHz, m.rateHz);
  EXPECT_EQ(l.duration, m.duration);
  EXPECT_EQ(l.asFastAsPossible, m.asFastAsPossible);
  EXPECT_EQ(l.realtimePriority, m.realtimePriority);
  EXPECT_EQ(l.priority, m.priority);
  EXPECT_EQ(l.lockMemory, m.lockMemory);
  EXPECT_EQ(l.cpu, m.cpu);
  EXPECT_EQ(l.overrunLogCapacity, m.overrunLogCapacity);
  EXPECT_EQ(l.jitterBinWidth, m.jitterBinWidth);
  EXPECT_EQ(l.jitterBins, m.jitterBins);
  const SupervisorLimits &s = a.limits, &t = b.limits;
  EXPECT_EQ(s.maxForce, t.maxForce);
  EXPECT_EQ(s.maxValveCurrent, t.maxValveCurrent);
  EXPECT_EQ(s.minLvdt, t.minLvdt);
  EXPECT_EQ(s.maxLvdt, t.maxLvdt);
  EXPECT_EQ(s.minAngle, t.minAngle);
  EXPECT_EQ(s.maxAngle, t.maxAngle);
  EXPECT_EQ(s.maxVelocity, t.maxVelocity);
  EXPECT_EQ(s.lvdtFullScale, t.lvdtFullScale);
  EXPECT_EQ(s.forceFullScale, t.forceFullScale);
  EXPECT_EQ(s.frozenSamples, t.frozenSamples);
  EXPECT_EQ(s.frozenLvdtMotion, t.frozenLvdtMotion);
  EXPECT_EQ(s.frozenForceMotion, t.frozenForceMotion);
  EXPECT_EQ(s.watchdogTimeout, t.watchdogTimeout);
  EXPECT_EQ(s.linkStartupGrace, t.linkStartupGrace);
  EXPECT_EQ(s.maxSaturationTime, t.maxSaturationTime);
  EXPECT_EQ(s.oscillationCornerHz, t.oscillationCornerHz);
  EXPECT_EQ(s.oscillationAmplitude, t.oscillationAmplitude);
  EXPECT_EQ(s.oscillationSwings, t.oscillationSwings);
  EXPECT_EQ(s.oscillationTime, t.oscillationTime);
  EXPECT_EQ(s.maxTrackingError, t.maxTrackingError);
  EXPECT_EQ(s.trackingErrorTime, t.trackingErrorTime);
  EXPECT_EQ(a.checks.plantInertia, b.checks.plantInertia);
  EXPECT_EQ(a.checks.maxCrossoverFraction, b.checks.maxCrossoverFraction);
  EXPECT_EQ(a.checks.settleMargin, b.checks.settleMargin);
  EXPECT_EQ(a.overrideDesignCheck, b.overrideDesignCheck);
  EXPECT_EQ(s.frozenCurrentMotion, t.frozenCurrentMotion);
  const DirectCommand &d = a.direct, &g = b.direct;
  EXPECT_EQ(d.enabled, g.enabled);
  EXPECT_EQ(d.mode, g.mode);
  EXPECT_EQ(d.hold, g.hold);
  EXPECT_EQ(d.actuator, g.actuator);
  EXPECT_EQ(d.levels, g.levels);
  EXPECT_EQ(d.levelHoldS, g.levelHoldS);
  EXPECT_EQ(d.prbsAmplitude, g.prbsAmplitude);
  EXPECT_EQ(d.prbsStartS, g.prbsStartS);
  EXPECT_EQ(d.prbsDuration, g.prbsDuration);
  EXPECT_EQ(d.prbsBitPeriod, g.prbsBitPeriod);
  EXPECT_EQ(d.prbsRegister, g.prbsRegister);
  EXPECT_EQ(d.prbsSeed, g.prbsSeed);
  EXPECT_EQ(d.limit, g.limit);
}

TEST(Experiment, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(Experiment{}.isValid(&error)) << error;
}

TEST(Experiment, TheUnusualExperimentIsValid) {
  std::string error;
  EXPECT_TRUE(unusualExperiment().isValid(&error)) << error;
}

TEST(Experiment, JsonRoundTripIsLosslessForEveryField) {
  const Experiment original = unusualExperiment();
  const Experiment back = experimentFromJson(toJson(original));
  expectSame(original, back);
  EXPECT_EQ(toJson(back), toJson(original));
}

TEST(Experiment, AnOrdinaryRunsJsonHasNoDirectCommandAndADirectOnesLimitIsTheSupervisors) {
  Experiment e;
  EXPECT_EQ(toJson(e).find("\"direct\""), std::string::npos);
  EXPECT_FALSE(experimentFromJson(toJson(e)).direct.enabled);
  e.direct.enabled = true;
  e.direct.limit = 2.0;  // the supervisor's maxValveCurrent is 1 A
  std::string error;
  EXPECT_FALSE(e.isValid(&error));
  EXPECT_NE(error.find("direct.limit"), std::string::npos) << error;
  EXPECT_NE(error.find("limits.maxValveCurrent"), std::string::npos) << error;
  e.direct.limit = 0.1;
  e.direct.levels = {0.01, 0.02};
  e.direct.levelHoldS = 2.0;  // 4 s of levels in a run of the default length
  e.loop.duration = 3.0;
  EXPECT_FALSE(e.isValid(&error));
  EXPECT_NE(error.find("the direct command's 4"), std::string::npos) << error;
}

TEST(Experiment, EveryTrajectoryKindRoundTrips) {
  Experiment e;
  e.trajectory.kind = TrajectoryKind::ViaPoints;
  e.trajectory.times = {0.0, 0.7, 1.0 / 3.0 + 1.0};
  e.trajectory.positions = {0.0, 0.4, 0.1 + 0.2};
  e.trajectory.acceleration = 9.75;
  expectSame(e, experimentFromJson(toJson(e)));

  e.trajectory = TrajectorySpec{};
  e.trajectory.kind = TrajectoryKind::Step;
  e.trajectory.stepTime = 0.1;
  e.trajectory.from = 0.05;
  e.trajectory.to = 0.3 / 7.0;
  e.trajectory.duration = 1.25;
  expectSame(e, experimentFromJson(toJson(e)));

  e.trajectory = TrajectorySpec{};
  e.trajectory.kind = TrajectoryKind::Sinusoid;
  e.trajectory.offset = 0.2;
  e.trajectory.amplitude = 0.1;
  e.trajectory.frequencyHz = 1.0 / 3.0;
  e.trajectory.phase = -0.5;
  e.trajectory.duration = 3.0;
  expectSame(e, experimentFromJson(toJson(e)));

  e.trajectory = TrajectorySpec{};
  e.trajectory.kind = TrajectoryKind::Prbs;
  e.trajectory.offset = 0.2;
  e.trajectory.amplitude = 0.01;
  e.trajectory.bitPeriod = 0.015;
  e.trajectory.registerLength = 20;
  e.trajectory.seed = 0xFFFFFu;
  e.trajectory.duration = 4.0;
  expectSame(e, experimentFromJson(toJson(e)));
}

TEST(Experiment, InfiniteValuesAreWrittenAsStringsAndReadBack) {
  Experiment e;
  ASSERT_TRUE(std::isinf(e.law.pid.torqueLimit));  // the default: no torque limit
  const std::string text = toJson(e);
  EXPECT_TRUE(contains(text, "\"torqueLimit\": \"inf\"")) << text;
  EXPECT_TRUE(std::isinf(experimentFromJson(text).law.pid.torqueLimit));
}

TEST(Experiment, LeftOutKeysKeepTheirDefaults) {
  const Experiment e = experimentFromJson(R"({"schema": "rigbench-experiment/1",
      "duration": 1.5, "law": {"controller": {"kind": "pid"}}})");
  EXPECT_EQ(e.law.controller, ControllerKind::RobustPid);
  EXPECT_EQ(e.loop.duration, 1.5);
  Experiment expected;
  expected.law.controller = ControllerKind::RobustPid;
  expected.loop.duration = 1.5;
  expectSame(e, expected);
}

TEST(Experiment, AnUnknownKeyIsNamedWithItsPath) {
  const std::string error = errorOf(
      R"({"schema": "rigbench-experiment/1", "law": {"controller": {"pd": {"kpp": 600}}}})");
  EXPECT_EQ(error, "experiment.law.controller.pd: unknown key 'kpp'");
}

TEST(Experiment, AParameterOfAnotherTrajectoryKindIsAnUnknownKey) {
  const std::string error = errorOf(
      R"({"schema": "rigbench-experiment/1", "trajectory": {"kind": "step", "amplitude": 1}})");
  EXPECT_EQ(error, "experiment.trajectory: unknown key 'amplitude'");
}

TEST(Experiment, AWrongTypeIsNamedWithItsPath) {
  EXPECT_EQ(errorOf(R"({"schema": "rigbench-experiment/1", "loop": {"rateHz": "fast"}})"),
            "experiment.loop.rateHz: expected a number (or \"inf\", \"-inf\"), got \"fast\"");
  EXPECT_EQ(errorOf(R"({"schema": "rigbench-experiment/1", "loop": {"priority": 8.5}})"),
            "experiment.loop.priority: expected an integer, got number");
  EXPECT_EQ(errorOf(R"({"schema": "rigbench-experiment/1", "limits": []})"),
            "experiment.limits: expected an object, got array");
  EXPECT_EQ(errorOf(R"({"schema": "rigbench-experiment/1", "loop": {"jitterBins": -3}})"),
            "experiment.loop.jitterBins: integer -3 out of range");
}

TEST(Experiment, AnUnknownNameListsTheKnownOnes) {
  const std::string error =
      errorOf(R"({"schema": "rigbench-experiment/1", "law": {"controller": {"kind": "lqr"}}})");
  EXPECT_EQ(error, "experiment.law.controller.kind: unknown name 'lqr' (one of pd, pid, hinf)");
}

TEST(Experiment, AWrongSchemaOrMalformedJsonIsRejected) {
  EXPECT_TRUE(contains(errorOf(R"({"schema": "rigbench-experiment/9"})"),
                       "experiment.schema: 'rigbench-experiment/9' is not supported"));
  EXPECT_TRUE(contains(errorOf(R"({})"), "experiment.schema: '' is not supported"));
  EXPECT_TRUE(contains(errorOf("{\"schema\": "), "experiment: malformed JSON"));
}

TEST(Experiment, ASampleTimeOtherThanTheLoopPeriodIsInvalid) {
  Experiment e;
  e.loop.rateHz = 2000.0;  // the law's sample times stay at 1 ms
  std::string error;
  EXPECT_FALSE(e.isValid(&error));
  EXPECT_TRUE(contains(error,
                       "Experiment.law.velocity.sampleTime = 0.001: must equal the loop "
                       "period"))
      << error;
  EXPECT_TRUE(contains(error, "law.pid.sampleTime")) << error;
  EXPECT_TRUE(contains(error, "law.hinf.sampleTime")) << error;
}

TEST(Experiment, InvalidPartsAreNamed) {
  Experiment e;
  e.forceLoop = "digital";
  e.limits.maxForce = 0.0;
  e.trajectory.kind = TrajectoryKind::Sinusoid;  // duration 1, amplitude 0: valid
  e.trajectory.duration = -1.0;
  e.name.clear();
  std::string error;
  EXPECT_FALSE(e.isValid(&error));
  for (const char* part : {"Experiment.name",
                           "'digital' must be one of open_loop, proportional, "
                           "lead_lag",
                           "SupervisorLimits.maxForce = 0", "TrajectorySpec(sinusoid)"}) {
    EXPECT_TRUE(contains(error, part)) << part << " not in: " << error;
  }
}

TEST(Experiment, ARunShorterThanItsMoveIsRefusedNamingBothTimes) {
  Experiment e;  // the standard trajectory: 2.25 s
  e.loop.duration = 1.0;
  std::string error;
  EXPECT_FALSE(e.isValid(&error));
  EXPECT_TRUE(contains(error,
                       "Experiment.duration = 1: the run is shorter than its move: the trajectory "
                       "(standard) lasts 2.25 s, and the run must last at least that plus the "
                       "settle margin checks.settleMargin = 0.25 s, 2.5 s"))
      << error;
  e.loop.duration = 2.5;
  EXPECT_TRUE(e.isValid(&error)) << error;
  // A sinusoid of 3 s needs 3.25 s; a smaller settle margin is the experiment's own choice.
  e.trajectory.kind = TrajectoryKind::Sinusoid;
  e.trajectory.duration = 3.0;
  e.loop.duration = 3.0;
  EXPECT_FALSE(e.isValid(&error));
  EXPECT_TRUE(contains(error, "lasts 3 s")) << error;
  e.checks.settleMargin = 0.0;
  EXPECT_TRUE(e.isValid(&error)) << error;
}

TEST(Experiment, RunsOnItsBackendToAResult) {
  Experiment e;
  e.backend = "ideal";
  e.loop.asFastAsPossible = true;
  e.loop.realtimePriority = false;
  e.loop.lockMemory = false;
  e.loop.duration = 2.5;  // the standard trajectory's 2.25 s and the 0.25 s settle margin
  test::IdealJointRig rig;
  Telemetry telemetry;
  telemetry.addConsumer("recorder", 4096);
  const ExperimentResult r = runExperiment(e, rig, telemetry);
  EXPECT_EQ(r.outcome, RunOutcome::Completed);
  EXPECT_EQ(r.ticks, 2500u);
  ASSERT_EQ(r.drops.size(), 1u);
  EXPECT_EQ(r.drops[0].drops, 0u);
  const std::string report = toJson(r);
  EXPECT_TRUE(contains(report, "\"outcome\": \"completed\"")) << report;
  EXPECT_TRUE(contains(report, "\"trip\": null")) << report;
}

TEST(Experiment, ATrippedResultReportsItsTripInJson) {
  Experiment e;
  e.backend = "ideal";
  e.loop.asFastAsPossible = true;
  e.loop.realtimePriority = false;
  e.loop.lockMemory = false;
  e.limits.maxAngle = 0.2;
  test::IdealJointRig rig;
  Telemetry telemetry;
  const ExperimentResult r = runExperiment(e, rig, telemetry);
  ASSERT_EQ(r.outcome, RunOutcome::Tripped);
  const std::string report = toJson(r);
  EXPECT_TRUE(contains(report, "\"what\": \"angle_limit\"")) << report;
  EXPECT_TRUE(contains(report, "\"limit\": 0.2")) << report;
}

TEST(Experiment, AnotherBackendIsRefused) {
  Experiment e;  // backend "sim"
  test::IdealJointRig rig;
  Telemetry telemetry;
  try {
    runExperiment(e, rig, telemetry);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& ex) {
    EXPECT_STREQ(ex.what(), "Experiment.backend = 'sim': the rig given is 'ideal'");
  }
}

}  // namespace
}  // namespace rigbench::hw

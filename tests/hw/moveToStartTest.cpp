// The start of a run: the measured angle at the first fresh frame must lie within
// loop.startTolerance (0.01 rad) of the trajectory's start, or nothing is commanded and the run
// is refused naming both angles. On the emulator an arm at rest at 0.4 rad was once driven
// straight to the standard trajectory's 0 rad with both actuators saturated.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/trajectory/standardTrajectory.h"
#include "hw/controlLoop.h"
#include "hw/experiment.h"
#include "hw/idealJointRig.h"
#include "hw/startRamp.h"
#include "sim/jointConfig.h"
#include "sim/jointExperiments.h"
#include "sim/simulatedRig.h"

namespace rigbench::hw {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

ControlLoopConfig lockstep() {
  ControlLoopConfig c;
  c.asFastAsPossible = true;
  c.realtimePriority = false;
  c.lockMemory = false;
  c.duration = 2.5;
  return c;
}

TEST(MoveToStart, AnArmAwayFromTheStartIsRefusedWithNothingCommanded) {
  test::IdealJointRigConfig rigConfig;
  rigConfig.initialAngle = 0.4;
  test::IdealJointRig rig(rigConfig);
  const LinearParabolicBlend trajectory = standardTrajectory();  // starts at 0 rad
  JointControlLaw law(JointControlLawConfig{}, trajectory);
  SafetySupervisor supervisor(SupervisorLimits{}, rig);
  Telemetry telemetry;
  ControlLoop loop(lockstep(), law, supervisor, rig, telemetry);
  const ExperimentResult r = loop.run();
  EXPECT_EQ(r.outcome, RunOutcome::Refused);
  EXPECT_FALSE(r.trip.tripped());  // a refusal, not a trip: nothing to acknowledge
  EXPECT_EQ(rig.writes(), 0u);
  EXPECT_GE(rig.safeStateCalls(), 1);
  EXPECT_NEAR(rig.angle(), 0.4, 1e-12);  // never moved
  EXPECT_TRUE(contains(r.warning, "refused at the start: the arm is at 0.4")) << r.warning;
  EXPECT_TRUE(contains(r.warning, "the trajectory starts at 0 rad")) << r.warning;
  EXPECT_TRUE(contains(r.warning, "start tolerance loop.startTolerance = 0.01 rad")) << r.warning;
  EXPECT_FALSE(supervisor.tripped());
}

TEST(MoveToStart, AnArmWithinTheToleranceRuns) {
  test::IdealJointRigConfig rigConfig;
  rigConfig.initialAngle = 0.008;  // inside 0.01 rad
  test::IdealJointRig rig(rigConfig);
  const LinearParabolicBlend trajectory = standardTrajectory();
  JointControlLaw law(JointControlLawConfig{}, trajectory);
  SafetySupervisor supervisor(SupervisorLimits{}, rig);
  Telemetry telemetry;
  ControlLoop loop(lockstep(), law, supervisor, rig, telemetry);
  const ExperimentResult r = loop.run();
  EXPECT_EQ(r.outcome, RunOutcome::Completed) << r.warning << describe(r.trip);
  EXPECT_EQ(r.ticks, 2500u);
}

TEST(MoveToStart, TheSimulatedRigAtRestAt0p4RadIsRefusedForTheStandardTrajectory) {
  const sim::JointSimulatorConfig config = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  Experiment e;
  e.backend = "sim";
  e.law = sim::standardControlLaw(config, ControllerKind::Pd);
  e.loop.rateHz = 1.0 / config.controlPeriod;
  e.loop.asFastAsPossible = true;
  sim::SimulatedRig rig(config, 0.4);
  Telemetry telemetry;
  Telemetry::Ring& ring = telemetry.addConsumer("check", 1 << 12);
  const ExperimentResult r = runExperiment(e, rig, telemetry);
  EXPECT_EQ(r.outcome, RunOutcome::Refused) << describe(r.trip);
  // 0.3998 rad as the 12-bit LVDTs measure it.
  EXPECT_TRUE(contains(r.warning, "refused at the start: the arm is at 0.399")) << r.warning;
  // Nothing published, so no force was ever commanded.
  TelemetrySample s;
  EXPECT_FALSE(ring.tryPop(&s, 1));
  // The same rig with the tolerance switched off is driven at full force: the old behaviour.
  e.loop.startTolerance = std::numeric_limits<double>::infinity();
  sim::SimulatedRig free(config, 0.4);
  Telemetry t2;
  Telemetry::Ring& ring2 = t2.addConsumer("check", 1 << 13);
  runExperiment(e, free, t2);
  double peak = 0.0;
  while (ring2.tryPop(&s, 1)) {
    peak = std::max({peak, std::fabs(s.forceCommand[0]), std::fabs(s.forceCommand[1])});
  }
  EXPECT_GT(peak, 600.0);  // at (or near) the clip limits
}

TEST(MoveToStart, TheStartToleranceIsValidatedAndStoredWithTheExperiment) {
  ControlLoopConfig c;
  c.startTolerance = 0.0;
  std::string error;
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_TRUE(contains(error, "ControlLoopConfig.startTolerance = 0: must be > 0 (inf: off)"))
      << error;
  Experiment e;
  e.loop.startTolerance = 0.02;
  EXPECT_EQ(experimentFromJson(toJson(e)).loop.startTolerance, 0.02);
}

TEST(MoveToStart, WithTheOptionTheSimulatedRigAt0p4RadIsMovedSlowlyAndTheRunExtended) {
  const sim::JointSimulatorConfig config = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  Experiment e;
  e.backend = "sim";
  e.law = sim::standardControlLaw(config, ControllerKind::Pd);
  e.loop.rateHz = 1.0 / config.controlPeriod;
  e.loop.asFastAsPossible = true;
  e.loop.moveToStart = true;  // at up to 0.1 rad/s
  sim::SimulatedRig rig(config, 0.4);
  Telemetry telemetry;
  Telemetry::Ring& ring = telemetry.addConsumer("check", 1 << 15);
  const ExperimentResult r = runExperiment(e, rig, telemetry);
  ASSERT_EQ(r.outcome, RunOutcome::Completed) << describe(r.trip) << r.warning;
  // 0.4 rad along a half cosine at a peak of 0.1 rad/s: pi 0.4 / (2 x 0.1) = 6.28 s more.
  const double ramp = 3.14159265358979323846 * 0.4 / (2.0 * 0.1);
  EXPECT_NEAR(r.runTime, 2.5 + ramp, 0.01);
  EXPECT_TRUE(contains(r.warning, "moved to the start first: 0.39")) << r.warning;
  TelemetrySample s;
  double peakForce = 0.0, peakDesiredVelocity = 0.0, peakVelocity = 0.0;
  while (ring.tryPop(&s, 1)) {
    if (s.time >= ramp) break;  // the move to the start only
    peakForce = std::max({peakForce, std::fabs(s.forceCommand[0]), std::fabs(s.forceCommand[1])});
    peakDesiredVelocity = std::max(peakDesiredVelocity, std::fabs(s.desiredVelocity));
    peakVelocity = std::max(peakVelocity, std::fabs(s.velocity));
  }
  EXPECT_LE(peakDesiredVelocity, 0.1 + 1e-12);
  EXPECT_LT(peakVelocity, 0.12);  // the estimate follows it, with some noise
  EXPECT_LT(peakForce, 0.3 * 700.0) << "far below the clip limits (-700 / 900 N)";
  std::printf("[ move to start ] peak |force| %.1f N, peak |velocity| %.4f rad/s over %.2f s\n",
              peakForce, peakVelocity, ramp);
}

TEST(StartRamp, AHalfCosineFromTheArmToTheStartAtThePeakVelocityThenTheTrajectoryShifted) {
  const LinearParabolicBlend standard = standardTrajectory();  // 0 rad at t = 0
  StartRamp ramp(standard, 0.1);
  EXPECT_EQ(ramp.rampDuration(), 0.0);
  EXPECT_EQ(ramp.sample(1.0).position, standard.sample(1.0).position);
  ramp.begin(0.4);
  const double T = 3.14159265358979323846 * 0.4 / 0.2;  // pi |delta| / (2 v)
  EXPECT_NEAR(ramp.rampDuration(), T, 1e-12);
  EXPECT_NEAR(ramp.sample(0.0).position, 0.4, 1e-12);
  EXPECT_NEAR(ramp.sample(T / 2).position, 0.2, 1e-12);
  EXPECT_NEAR(ramp.sample(T / 2).velocity, -0.1, 1e-12);  // the peak, at the middle
  EXPECT_NEAR(ramp.sample(T - 1e-9).position, 0.0, 1e-9);
  EXPECT_EQ(ramp.sample(T + 1.0).position, standard.sample(1.0).position);
  EXPECT_NEAR(ramp.duration(), standard.duration() + T, 1e-12);
  EXPECT_THROW(StartRamp(standard, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::hw

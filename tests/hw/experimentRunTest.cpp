// hw::ExperimentRun, the one assembly of an experiment (runExperiment and app::RunSession are
// built on it): arm refuses before anything is built, start needs an arm, the run goes on while
// the owner polls, and an emergency stop of an armed run disarms it.
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "hw/experiment.h"
#include "hw/experimentRun.h"
#include "hw/idealJointRig.h"

namespace rigbench::hw {
namespace {

Experiment lockstep() {
  Experiment e;
  e.backend = "ideal";
  e.loop.asFastAsPossible = true;
  e.loop.realtimePriority = false;
  e.loop.lockMemory = false;
  e.loop.duration = 2.5;  // the standard trajectory's 2.25 s and the 0.25 s settle margin
  return e;
}

Experiment directRun(CommandMode mode) {
  Experiment e = lockstep();
  e.trajectory.kind = TrajectoryKind::Step;  // hold the angle where the arm rests
  e.trajectory.duration = 0.1;
  e.loop.duration = 0.5;
  e.direct.enabled = true;
  e.direct.mode = mode;
  e.direct.limit = mode == CommandMode::Force ? 100.0 : 0.1;
  return e;
}

TEST(ExperimentRun, ADirectCommandRunWritesItsLevelsInsteadOfTheControlLaw) {
  Experiment e = directRun(CommandMode::Force);
  e.direct.hold = {0.0, -1.0};
  e.direct.actuator = 0;
  e.direct.levels = {1.0, 2.0, 3.0, 250.0};  // the last beyond the limit: clamped to 100 N
  e.direct.levelHoldS = 0.1;
  test::IdealJointRig rig;  // its load cells read exactly the force written
  Telemetry telemetry;
  const ExperimentResult r = runExperiment(e, rig, telemetry);
  EXPECT_EQ(r.outcome, RunOutcome::Completed) << r.warning;
  EXPECT_EQ(rig.lastFrame().force[0], 100.0);
  EXPECT_EQ(rig.lastFrame().force[1], -1.0);
}

// In a force-mode run the rig's analog force loops set the valve currents: the telemetry's
// commanded valve current is unknown (NaN), never a made-up 0.
TEST(ExperimentRun, AForceModeRunPublishesNoCommandedValveCurrent) {
  Experiment e = directRun(CommandMode::Force);
  e.direct.levels = {1.0, 2.0};
  e.direct.levelHoldS = 0.1;
  test::IdealJointRig rig;
  Telemetry telemetry;
  Telemetry::Ring& ring = telemetry.addConsumer("test", 1024);
  const ExperimentResult r = runExperiment(e, rig, telemetry);
  ASSERT_EQ(r.outcome, RunOutcome::Completed) << r.warning;
  TelemetrySample s;
  std::size_t n = 0;
  while (ring.tryPop(&s, 1)) {
    EXPECT_TRUE(std::isnan(s.valveCurrentCommand[0])) << "tick " << s.tick;
    EXPECT_TRUE(std::isnan(s.valveCurrentCommand[1])) << "tick " << s.tick;
    ++n;
  }
  EXPECT_GT(n, 400u);
}

TEST(ExperimentRun, AValveCurrentRunOnABackendThatCannotIsRefusedSayingWhatItLacks) {
  test::IdealJointRig rig;
  Telemetry telemetry;
  ExperimentRun run(directRun(CommandMode::ValveCurrent), rig, telemetry);
  EXPECT_FALSE(run.arm());
  EXPECT_EQ(run.refusal(),
            "arm refused: the run commands valve currents directly, and the 'ideal' backend "
            "cannot command a valve current directly (it drives force set-points only)");
  EXPECT_EQ(rig.armCalls(), 0);
}

TEST(ExperimentRun, ARefusedDesignBuildsNothingAndCannotBeStarted) {
  Experiment e = lockstep();
  e.law.controller = ControllerKind::Pd;
  e.law.pd.gains.kp = 1e8;  // crossover about 1e4 rad/s, beyond pi/T at 1 kHz: unstable
  test::IdealJointRig rig;
  Telemetry telemetry;
  ExperimentRun run(e, rig, telemetry);
  EXPECT_THROW(run.start(), std::logic_error);  // nothing armed
  EXPECT_FALSE(run.arm());
  EXPECT_FALSE(run.armed());
  EXPECT_EQ(run.refusal().rfind("arm refused: the design check failed: PD", 0), 0u)
      << run.refusal();
  EXPECT_FALSE(run.moveToStartWouldHelp());
  EXPECT_THROW(run.start(), std::logic_error);
}

TEST(ExperimentRun, RunsWhileTheOwnerPollsAndEndsAsRunExperimentDoes) {
  test::IdealJointRig rig;
  Telemetry telemetry;
  ExperimentRun run(lockstep(), rig, telemetry);
  ASSERT_TRUE(run.arm()) << run.refusal();
  EXPECT_EQ(run.ticks(), 0u);
  run.start();
  EXPECT_TRUE(run.started());
  while (!run.ended()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const ExperimentResult polled = run.wait();
  EXPECT_EQ(polled.outcome, RunOutcome::Completed);
  EXPECT_EQ(polled.ticks, 2500u);  // 2.5 s at 1 kHz

  test::IdealJointRig again;
  Telemetry other;
  const ExperimentResult blocking = runExperiment(lockstep(), again, other);
  EXPECT_EQ(blocking.outcome, polled.outcome);
  EXPECT_EQ(blocking.ticks, polled.ticks);
}

TEST(ExperimentRun, AnEmergencyStopOfAnArmedRunDisarmsItAndAStartedOneTrips) {
  test::IdealJointRig rig;
  Telemetry telemetry;
  ExperimentRun armed(lockstep(), rig, telemetry);
  ASSERT_TRUE(armed.arm());
  armed.emergencyStop();
  EXPECT_FALSE(armed.armed());
  EXPECT_THROW(armed.start(), std::logic_error);

  // A lockstep run of 2.5 s can end before the stop on a loaded machine (seen under parallel
  // ctest): give it 600 s of simulated time, which the stop cuts short by orders of magnitude.
  Experiment longRun = lockstep();
  longRun.loop.duration = 600.0;
  test::IdealJointRig rig2;
  Telemetry telemetry2;
  ExperimentRun running(longRun, rig2, telemetry2);
  ASSERT_TRUE(running.arm());
  running.start();
  running.emergencyStop();
  const ExperimentResult r = running.wait();
  EXPECT_EQ(r.outcome, RunOutcome::Tripped);
  EXPECT_EQ(r.trip.what, TripReason::EmergencyStop);
  EXPECT_LT(r.ticks, 600000u);
}

}  // namespace
}  // namespace rigbench::hw

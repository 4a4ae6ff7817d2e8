// The same experiment through the runtime (hw::runExperiment: ControlLoop, ControlTick,
// SafetySupervisor, Telemetry) on the simulated backend (sim::SimulatedRig, lockstep, as fast as
// possible) and through the offline simulator (sim::runClosedLoop: the same JointControlLaw and
// JointSimulator stepped in a plain loop, as sim/jointExperiments.cpp runs the J targets) gives
// the same trajectory, tick by tick.
//
// Tolerance: 1e-12 of each channel's peak magnitude over the run (at least 1e-12 absolute), in
// every channel. Both paths run the same code on the same configuration and the same sensor-noise
// seed, so the only difference is the clock handed to the control law: the runtime gives it
// k * (1 / rateHz), the offline loop the simulator's time 5 k * 2e-4 s (plant steps x plant
// period), which differ in the last bit at some ticks. Measured on this machine (printed below):
// desired angle up to 2.3e-16 rad (one rounding of the clock), torque up to 1e-13 N m, force
// commands up to 2.5e-12 N out of a few hundred newtons (about 1e-14 relative); the sensors
// (LVDTs, load cells) and so the measured angle were bit-identical: a 1e-12 N difference moves
// nothing across a 12-bit count. The step case starts at a whole time and was bit-identical in
// every channel.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <gtest/gtest.h>

#include "hw/experiment.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"
#include "sim/jointExperiments.h"
#include "sim/replay.h"
#include "sim/simulatedRig.h"

namespace rigbench::hw {
namespace {

constexpr double kRelativeTolerance = 1e-12;

struct Case {
  const char* label;
  ControllerKind controller;
  TrajectorySpec trajectory;
  double initialAngle;
  double duration;
  double variableBandwidthFaN;
};

TrajectorySpec standard() { return TrajectorySpec{}; }

TrajectorySpec step(double at, double from, double to, double duration) {
  TrajectorySpec s;
  s.kind = TrajectoryKind::Step;
  s.stepTime = at;
  s.from = from;
  s.to = to;
  s.duration = duration;
  return s;
}

/// Largest absolute difference of one channel over the run, and the channel's peak magnitude.
struct Worst {
  double value = 0.0;
  double peak = 0.0;
  std::size_t tick = 0;
  void update(double a, double b, std::size_t k) {
    const double d = std::isnan(a) && std::isnan(b) ? 0.0 : std::abs(a - b);
    peak = std::max(peak, std::abs(b));
    if (!(d <= value)) {
      value = d;
      tick = k;
    }
  }
  double tolerance() const { return kRelativeTolerance * std::max(1.0, peak); }
};

void expectSameTrajectory(const Case& c) {
  SCOPED_TRACE(c.label);
  const sim::JointSimulatorConfig config = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  ASSERT_GT(config.sensors.lvdtNoise, 0.0)
      << "the comparison should include the seeded sensor noise";

  Experiment e;
  e.name = c.label;
  e.backend = "sim";
  e.law = sim::standardControlLaw(config, c.controller);
  e.law.variableBandwidthFaN = c.variableBandwidthFaN;
  e.trajectory = c.trajectory;
  e.loop.rateHz = 1.0 / config.controlPeriod;
  e.loop.duration = c.duration;
  e.loop.asFastAsPossible = true;

  // Runtime path.
  sim::SimulatedRig rig(config, c.initialAngle);
  Telemetry telemetry;
  Telemetry::Ring& ring = telemetry.addConsumer("comparison", 1 << 13);
  const ExperimentResult result = runExperiment(e, rig, telemetry);
  ASSERT_EQ(result.outcome, RunOutcome::Completed) << describe(result.trip);

  // Offline path: the same law and trajectory, stepped in a plain loop.
  const std::unique_ptr<Trajectory> trajectory = makeTrajectory(c.trajectory);
  const auto samples = static_cast<std::size_t>(std::lround(c.duration / config.controlPeriod));
  const sim::RigLogSamples offline =
      sim::runClosedLoop(config, e.law, *trajectory, samples, c.initialAngle);

  ASSERT_EQ(result.ticks, samples);
  Worst angle, desired, torque, command, lvdt, force;
  TelemetrySample s;
  std::size_t k = 0;
  for (; ring.tryPop(&s, 1); ++k) {
    ASSERT_LT(k, offline.size());
    ASSERT_EQ(s.tick, k);
    desired.update(s.desiredAngle, offline.gammaDes[k], k);
    angle.update(s.angle, offline.gamma[k], k);
    torque.update(s.torque, offline.tauCmd[k], k);
    command.update(s.forceCommand[0], offline.f1Cmd[k], k);
    command.update(s.forceCommand[1], offline.f2Cmd[k], k);
    lvdt.update(s.lvdt[0], offline.lvdt1[k], k);
    lvdt.update(s.lvdt[1], offline.lvdt2[k], k);
    force.update(s.sensedForce[0], offline.fs1[k], k);
    force.update(s.sensedForce[1], offline.fs2[k], k);
  }
  EXPECT_EQ(k, samples);
  std::printf(
      "[ lockstep ] %-34s max |difference|: angle %.3g rad, desired %.3g rad, torque "
      "%.3g N m, commands %.3g N, LVDTs %.3g m, load cells %.3g N\n",
      c.label, angle.value, desired.value, torque.value, command.value, lvdt.value, force.value);
  EXPECT_LE(angle.value, angle.tolerance()) << "at tick " << angle.tick;
  EXPECT_LE(desired.value, desired.tolerance()) << "at tick " << desired.tick;
  EXPECT_LE(torque.value, torque.tolerance()) << "at tick " << torque.tick;
  EXPECT_LE(command.value, command.tolerance()) << "at tick " << command.tick;
  EXPECT_LE(lvdt.value, lvdt.tolerance()) << "at tick " << lvdt.tick;
  EXPECT_LE(force.value, force.tolerance()) << "at tick " << force.tick;
  // The run moved the joint: the comparison is not of two resting rigs.
  const auto [lo, hi] = std::minmax_element(offline.gammaTrue.begin(), offline.gammaTrue.end());
  EXPECT_GT(*hi - *lo, 0.1);
}

TEST(LockstepMatchesOffline, PdOnTheStandardTrajectory) {
  expectSameTrajectory({"pd, standard trajectory", ControllerKind::Pd, standard(), 0.0, 2.5, 0.0});
}

TEST(LockstepMatchesOffline, RobustPidOnTheStandardTrajectory) {
  expectSameTrajectory(
      {"pid, standard trajectory", ControllerKind::RobustPid, standard(), 0.0, 2.5, 0.0});
}

TEST(LockstepMatchesOffline, HInfLeadOnTheStandardTrajectory) {
  expectSameTrajectory(
      {"hinf, standard trajectory", ControllerKind::HInfLead, standard(), 0.0, 2.5, 0.0});
}

TEST(LockstepMatchesOffline, PidWithVariableBandwidthOnAStepFromRestAwayFromZero) {
  expectSameTrajectory({"pid + Fa 200 N, step 0.2 -> 0.4 rad", ControllerKind::RobustPid,
                        step(1.0, 0.2, 0.4, 2.75), 0.2, 3.0, 200.0});
}

}  // namespace
}  // namespace rigbench::hw

// The link's start-up grace (SupervisorLimits::linkStartupGrace): a wall-clock run whose rig
// sends its first frame 80 ms late (beyond the 50 ms watchdog; the first emulator run tripped on
// a 51 ms gap at its start) completes with the 0.25 s grace, and trips communication_lost
// without it.
#include <chrono>

#include <gtest/gtest.h>

#include "core/trajectory/step.h"
#include "hw/controlLoop.h"
#include "hw/idealJointRig.h"

namespace rigbench::hw {
namespace {

/// The ideal rig on the wall clock, silent (read() fails) for the first `silence` after arm().
class LateStartRig final : public RigInterface {
 public:
  explicit LateStartRig(std::chrono::milliseconds silence) : rig_(config()), silence_(silence) {}
  Status read(SensorFrame* out) noexcept override {
    if (std::chrono::steady_clock::now() - armedAt_ < silence_) return Status::Error;
    return rig_.read(out);
  }
  Status write(const CommandFrame& c) noexcept override { return rig_.write(c); }
  Status arm() override {
    armedAt_ = std::chrono::steady_clock::now();
    return rig_.arm();
  }
  Status disarm() noexcept override { return rig_.disarm(); }
  void safeState() noexcept override { rig_.safeState(); }
  const char* name() const override { return "late"; }
  bool lockstep() const override { return false; }

 private:
  static test::IdealJointRigConfig config() {
    test::IdealJointRigConfig c;
    c.lockstep = false;
    return c;
  }
  test::IdealJointRig rig_;
  std::chrono::milliseconds silence_;
  std::chrono::steady_clock::time_point armedAt_;
};

ExperimentResult runWith(const SupervisorLimits& limits) {
  LateStartRig rig(std::chrono::milliseconds(80));
  const Step hold(0.0, 0.0, 0.0, 0.4);  // hold 0 rad for 0.4 s
  JointControlLaw law(JointControlLawConfig{}, hold);
  SafetySupervisor supervisor(limits, rig);
  Telemetry telemetry;
  ControlLoopConfig c;
  c.duration = 0.4;
  c.realtimePriority = false;
  c.lockMemory = false;
  ControlLoop loop(c, law, supervisor, rig, telemetry);
  return loop.run();
}

TEST(LinkStartupGrace, AFirstFrame80MsLateDoesNotTripWithTheGrace) {
  const ExperimentResult r = runWith(SupervisorLimits{});  // watchdog 50 ms, grace 0.25 s
  EXPECT_EQ(r.outcome, RunOutcome::Completed) << describe(r.trip);
  EXPECT_GE(r.staleFrames, 60u);  // the silent start: about 80 ticks without a frame
}

TEST(LinkStartupGrace, WithoutItTheSameStartTripsTheWatchdog) {
  SupervisorLimits l;
  l.linkStartupGrace = l.watchdogTimeout;  // no grace beyond the watchdog
  const ExperimentResult r = runWith(l);
  ASSERT_EQ(r.outcome, RunOutcome::Tripped);
  EXPECT_EQ(r.trip.what, TripReason::CommunicationLost) << describe(r.trip);
  EXPECT_GT(r.trip.time, 0.05);
  EXPECT_LT(r.trip.time, 0.08);
}

}  // namespace
}  // namespace rigbench::hw

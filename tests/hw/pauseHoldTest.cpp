// A pause holds (issue 12): while paused the trajectory's clock stands still and the control law
// aims at the angle of that instant with zero desired velocity and acceleration
// (JointControlLaw::hold, set by ControlTick from the loop's pause flag). Before, the law kept
// the frozen sample's desired velocity, and PD settled about 0.03 rad past the pause angle.
//
// The test drives ControlTick, the control thread's own path, on the simulated joint in lockstep
// (the full nonlinear actuators with their lead-lag force loops and the seeded sensor noise):
// the standard trajectory, paused at 0.6 s (mid-rise, about 0.5 rad/s) for 1.5 s, then resumed.
// Tolerance: over the last second of the pause the measured angle stays within 5 mrad of the
// pause angle for PD, the robust PID and the H-inf lead (the rig's 12-bit LVDTs resolve about
// 0.3 mrad; a PD computed-torque loop holds against the actuators' friction and hydraulic damping
// with a small static error, the PID integrates it away).
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "core/control/jointControlLaw.h"
#include "core/trajectory/standardTrajectory.h"
#include "hw/controlTick.h"
#include "hw/safetySupervisor.h"
#include "hw/telemetry.h"
#include "sim/jointConfig.h"
#include "sim/simulatedRig.h"

namespace rigbench::hw {
namespace {

struct HoldResult {
  double pauseAngle = 0.0;     ///< desired angle at the pause [rad]
  double worstError = 0.0;     ///< max |angle - pause angle| over the last second of the pause
  double desiredSpread = 0.0;  ///< max |desired - pause angle| over the whole pause
  double endError = 0.0;       ///< |angle - desired| at the end of the run
};

HoldResult runWithPause(ControllerKind kind) {
  const sim::JointSimulatorConfig plant = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  sim::SimulatedRig rig(plant, 0.0);
  const LinearParabolicBlend trajectory = standardTrajectory();
  JointControlLawConfig config;
  config.controller = kind;
  JointControlLaw law(config, trajectory);
  SafetySupervisor supervisor(SupervisorLimits{}, rig);
  Telemetry telemetry;
  Telemetry::Ring& ring = telemetry.addConsumer("test", 1 << 10);
  ControlTick tick(law, supervisor, rig, telemetry);
  EXPECT_EQ(supervisor.arm(), Status::Ok);
  tick.begin(0.0);

  constexpr double kPeriod = 1e-3;
  constexpr std::uint64_t kPauseAt = 600, kPauseTicks = 1500, kTotalRunTicks = 3000;
  HoldResult r;
  std::uint64_t runTicks = 0;
  for (std::uint64_t k = 0; runTicks < kTotalRunTicks; ++k) {
    const bool paused = k >= kPauseAt && k < kPauseAt + kPauseTicks;
    const Trip trip = tick.step(static_cast<double>(runTicks) * kPeriod, k * kPeriod, k, paused);
    EXPECT_FALSE(trip.tripped()) << toString(trip.what) << " at tick " << k;
    if (trip.tripped()) break;
    TelemetrySample out;
    EXPECT_TRUE(ring.tryPop(&out, 1)) << "no sample at tick " << k;
    if (k == kPauseAt) r.pauseAngle = out.desiredAngle;
    if (paused) {
      r.desiredSpread = std::max(r.desiredSpread, std::abs(out.desiredAngle - r.pauseAngle));
      EXPECT_EQ(out.desiredVelocity, 0.0);
      EXPECT_EQ(out.desiredAcceleration, 0.0);
      if (k >= kPauseAt + kPauseTicks - 1000) {
        r.worstError = std::max(r.worstError, std::abs(out.angle - r.pauseAngle));
      }
    } else {
      ++runTicks;
    }
    r.endError = std::abs(out.angle - out.desiredAngle);
  }
  return r;
}

class PauseHold : public ::testing::TestWithParam<ControllerKind> {};

TEST_P(PauseHold, ThePausedArmStaysWithinFiveMilliradiansOfThePauseAngle) {
  const HoldResult r = runWithPause(GetParam());
  // Mid-rise of the standard trajectory (0 -> 0.5 rad): a pause angle well inside the move.
  EXPECT_GT(r.pauseAngle, 0.05);
  EXPECT_LT(r.pauseAngle, 0.45);
  EXPECT_EQ(r.desiredSpread, 0.0);  // the desired angle stands still while paused
  EXPECT_LT(r.worstError, 5e-3) << "pause angle " << r.pauseAngle;
  EXPECT_LT(r.endError, 0.02);  // resumed and finished the move
}

INSTANTIATE_TEST_SUITE_P(EveryController, PauseHold,
                         ::testing::Values(ControllerKind::Pd, ControllerKind::RobustPid,
                                           ControllerKind::HInfLead));

}  // namespace
}  // namespace rigbench::hw

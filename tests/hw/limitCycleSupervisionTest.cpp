// The supervisor's limit-cycle detectors (sustained saturation, oscillation, tracking error) end
// to end: the runtime (hw::runExperiment) on the simulated rig (sim::SimulatedRig, the full
// nonlinear joint model, lockstep). A design far beyond what the sample rate supports
// (PD with Kp = 1e8, which ran 8 s at the +-700/900 N clip limits and ended "completed" before
// these detectors) trips; the thesis designs on the standard trajectory never do.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "hw/experiment.h"
#include "sim/jointConfig.h"
#include "sim/jointExperiments.h"
#include "sim/simulatedRig.h"

namespace rigbench::hw {
namespace {

Experiment simulated(const sim::JointSimulatorConfig& config, ControllerKind controller,
                     double duration) {
  Experiment e;
  e.backend = "sim";
  e.law = sim::standardControlLaw(config, controller);
  e.loop.rateHz = 1.0 / config.controlPeriod;
  e.loop.duration = duration;
  e.loop.asFastAsPossible = true;
  return e;
}

struct Observed {
  ExperimentResult result;
  double maxError = 0.0;  ///< [rad] largest |gamma_des - gamma|
  double saturatedShare = 0.0;
};

Observed run(const Experiment& e, const sim::JointSimulatorConfig& config) {
  sim::SimulatedRig rig(config, 0.0);
  Telemetry telemetry;
  Telemetry::Ring& ring = telemetry.addConsumer("check", 1 << 14);
  Observed o;
  o.result = runExperiment(e, rig, telemetry);
  TelemetrySample s;
  std::size_t n = 0, saturated = 0;
  while (ring.tryPop(&s, 1)) {
    o.maxError = std::max(o.maxError, std::fabs(s.desiredAngle - s.angle));
    saturated += s.saturated ? 1u : 0u;
    ++n;
  }
  o.saturatedShare = n > 0 ? static_cast<double>(saturated) / static_cast<double>(n) : 0.0;
  return o;
}

TEST(LimitCycleSupervision, PdWithKp1e8TripsOnSaturationOrOscillationWithinASecond) {
  const sim::JointSimulatorConfig config = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  Experiment e = simulated(config, ControllerKind::Pd, 8.0);
  e.law.pd.gains.kp = 1e8;
  e.overrideDesignCheck = true;  // the design check refuses it; the supervisor is tested here
  const Observed o = run(e, config);
  ASSERT_EQ(o.result.outcome, RunOutcome::Tripped) << "the limit cycle ran to the end";
  const TripReason why = o.result.trip.what;
  EXPECT_TRUE(why == TripReason::ForceSaturation || why == TripReason::Oscillation)
      << describe(o.result.trip);
  // Saturated from the first ticks on: the 0.5 s saturation clock (or 8 swings) ends it early.
  EXPECT_LT(o.result.trip.time, 1.0) << describe(o.result.trip);
  std::printf("[ Kp = 1e8 ] %s; %.0f %% of the ticks saturated\n", describe(o.result.trip).c_str(),
              100.0 * o.saturatedShare);
}

class ThesisDesigns : public ::testing::TestWithParam<ControllerKind> {};

TEST_P(ThesisDesigns, NeverTripTheLimitCycleDetectorsOnTheStandardTrajectory) {
  const sim::JointSimulatorConfig config = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  const Experiment e = simulated(config, GetParam(), 2.5);
  const Observed o = run(e, config);
  EXPECT_EQ(o.result.outcome, RunOutcome::Completed) << describe(o.result.trip);
  // With room to spare: the tracking error stays well inside its limit, and the commands are
  // (almost) never clipped.
  EXPECT_LT(o.maxError, 0.5 * e.limits.maxTrackingError);
  EXPECT_LT(o.saturatedShare, 0.05);
  std::printf("[ %s ] max |tracking error| %.4f rad, %.1f %% of the ticks saturated\n",
              toString(GetParam()), o.maxError, 100.0 * o.saturatedShare);
}

INSTANTIATE_TEST_SUITE_P(PdPidHInf, ThesisDesigns,
                         ::testing::Values(ControllerKind::Pd, ControllerKind::RobustPid,
                                           ControllerKind::HInfLead),
                         [](const ::testing::TestParamInfo<ControllerKind>& p) {
                           return std::string(toString(p.param));
                         });

}  // namespace
}  // namespace rigbench::hw

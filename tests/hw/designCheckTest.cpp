// The design check before arming (hw/designCheck.h, hw::preRunCheck): the thesis designs pass at
// 1 kHz, the PID loop at I^ = 0.07 (below the 0.0789 of targets X7) and PD with Kp = 1e8 (its
// crossover far beyond pi/T) are refused with a sentence that has the numbers, and an explicit
// override runs and says so.
#include <string>

#include <gtest/gtest.h>

#include "hw/designCheck.h"
#include "hw/experiment.h"
#include "hw/idealJointRig.h"

namespace rigbench::hw {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

Experiment onTheIdealRig(ControllerKind controller) {
  Experiment e;
  e.backend = "ideal";
  e.law.controller = controller;
  e.loop.asFastAsPossible = true;
  e.loop.realtimePriority = false;
  e.loop.lockMemory = false;
  return e;
}

TEST(DesignCheck, TheThesisDesignsPassAtOneKilohertz) {
  for (ControllerKind kind :
       {ControllerKind::Pd, ControllerKind::RobustPid, ControllerKind::HInfLead}) {
    JointControlLawConfig law;
    law.controller = kind;
    const SampledLoopCheck c = checkDesign(law, 1000.0);
    EXPECT_TRUE(c.passed()) << c.reason;
    EXPECT_TRUE(contains(c.reason, "is stable")) << c.reason;
    EXPECT_TRUE(contains(c.reason, "I = 0.71 kg m^2")) << c.reason;
  }
}

TEST(DesignCheck, PidAtAnInertiaEstimateOf0p07IsRefusedAsUnstable) {
  JointControlLawConfig law;
  law.controller = ControllerKind::RobustPid;
  law.pid.inertiaEstimate = 0.07;
  const SampledLoopCheck c = checkDesign(law, 1000.0);
  EXPECT_FALSE(c.stable);
  EXPECT_FALSE(c.passed());
  EXPECT_TRUE(contains(c.reason, "robust PID")) << c.reason;
  EXPECT_TRUE(contains(c.reason, "I^ = 0.07 kg m^2")) << c.reason;
  EXPECT_TRUE(contains(c.reason, "unstable")) << c.reason;
  EXPECT_TRUE(contains(c.reason, "outside the unit circle")) << c.reason;
}

TEST(DesignCheck, Kp1e8IsRefusedForItsCrossoverBeyondPiOverT) {
  JointControlLawConfig law;
  law.pd.gains.kp = 1e8;
  const SampledLoopCheck c = checkDesign(law, 1000.0);
  EXPECT_FALSE(c.passed());
  // About sqrt(Kp) = 1e4 rad/s against pi/T = 3142 rad/s.
  EXPECT_GT(c.designCrossoverRadPerS / c.nyquistRadPerS, 3.0);
  EXPECT_TRUE(contains(c.reason, "Kp = 1e+08")) << c.reason;
  EXPECT_TRUE(contains(c.reason, "x pi/T, beyond the 0.2 x pi/T = 628 rad/s")) << c.reason;
}

TEST(DesignCheck, InvalidRulesAreNamed) {
  RunChecks checks;
  checks.plantInertia = -1.0;
  checks.maxCrossoverFraction = 0.0;
  checks.settleMargin = -0.5;
  std::string error;
  EXPECT_FALSE(checks.isValid(&error));
  for (const char* part : {"RunChecks.plantInertia = -1", "RunChecks.maxCrossoverFraction = 0",
                           "RunChecks.settleMargin = -0.5"}) {
    EXPECT_TRUE(contains(error, part)) << part << " not in: " << error;
  }
}

TEST(PreRunCheck, ARefusedDesignIsNotArmedAndTheResultSaysWhy) {
  Experiment e = onTheIdealRig(ControllerKind::RobustPid);
  e.law.pid.inertiaEstimate = 0.07;
  test::IdealJointRig rig;
  Telemetry telemetry;
  const ExperimentResult r = runExperiment(e, rig, telemetry);
  EXPECT_EQ(r.outcome, RunOutcome::Refused);
  EXPECT_EQ(r.ticks, 0u);
  EXPECT_FALSE(rig.armed());
  EXPECT_TRUE(contains(r.warning, "arm refused: the design check failed: robust PID")) << r.warning;
  EXPECT_TRUE(contains(r.warning, "--override-design-check")) << r.warning;
}

TEST(PreRunCheck, AnOverriddenDesignRunsAndTheOverrideIsInTheResultAndTheStoredExperiment) {
  Experiment e = onTheIdealRig(ControllerKind::Pd);
  e.law.pd.gains.kp = 1e8;
  e.overrideDesignCheck = true;
  e.limits.maxSaturationTime = INFINITY;  // let it run: the ideal rig's actuators do not clip
  e.loop.duration = 2.5;
  const PreRunVerdict v = preRunCheck(e);
  EXPECT_FALSE(v.refused);
  EXPECT_TRUE(v.overridden);
  test::IdealJointRig rig;
  Telemetry telemetry;
  const ExperimentResult r = runExperiment(e, rig, telemetry);
  EXPECT_NE(r.outcome, RunOutcome::Refused);
  EXPECT_TRUE(contains(r.warning, "design check overridden by the operator: PD")) << r.warning;
  EXPECT_TRUE(contains(toJson(e), "\"overrideDesignCheck\": true"));
  EXPECT_TRUE(experimentFromJson(toJson(e)).overrideDesignCheck);
}

TEST(PreRunCheck, APassingDesignIsNeitherRefusedNorOverridden) {
  const PreRunVerdict v = preRunCheck(onTheIdealRig(ControllerKind::HInfLead));
  EXPECT_FALSE(v.refused);
  EXPECT_FALSE(v.overridden);
  EXPECT_TRUE(v.design.passed()) << v.reason;
}

}  // namespace
}  // namespace rigbench::hw

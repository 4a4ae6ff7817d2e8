// The experiments of sim/actuatorExperiments.h and the actuator reproduction targets A1-A18 of
// targets.md (standard conditions: piston locked, proportional K_f = 2.44 unless stated). Targets
// the model reaches are asserted in their bands; the documented misses (docs/model.md, section 3)
// are asserted as the miss and its stated cause, so a change that alters either shows up here.
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/actuatorConfig.h"
#include "sim/actuatorExperiments.h"
#include "sim/linearBlocks.h"

namespace rigbench::sim {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = 3.14159265358979323846;

// Each test runs only its own experiment (ctest runs every test in its own process).
class ActuatorTargets : public ::testing::Test {
 protected:
  ActuatorConfig config_ = loadActuatorConfig(defaultRigFile());
};

// Frequency (Hz) where the linear part of the proportional loop, G(z) D(z) with the zero-order
// hold's half-sample delay and the locked load cell with the linear damping term behind its 40 Hz
// velocity filter, first reaches -180 degrees.
double linearPhaseCrossoverHz(const ActuatorConfig& c) {
  const ValveFilter g = makeValveFilter(c.valve);
  const FluidFilter d = makeFluidFilter(c.fluid);
  const MechanicsConfig& m = c.mechanics;
  double previous = 0.0;
  for (double f = 1.0; f < 1000.0; f += 0.5) {
    const std::complex<double> z = std::polar(1.0, 2.0 * kPi * f * c.samplePeriod);
    const std::complex<double> s(0.0, 2.0 * kPi * f);
    const std::complex<double> damping =
        c.damping.linear * s / (1.0 + s / (2.0 * kPi * c.damping.velocityFilterHz));
    const std::complex<double> cell =
        m.sensorStiffness / (m.mass * s * s + m.sensorDamping * s + m.sensorStiffness + damping);
    const std::complex<double> hold = std::polar(1.0, -kPi * f * c.samplePeriod);
    const std::complex<double> loop = g.response(z) * d.response(z) * cell * hold;
    // Unwrapped phase: the first time it drops below -180 degrees (jumps to +180).
    const double phase = std::arg(loop);
    if (previous < -0.5 * kPi && phase > 0.5 * kPi) return f;
    previous = phase;
  }
  return 0.0;
}

TEST(ActuatorExperiments, SimulateRecordsEveryPeriodOfTheStimulus) {
  const ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  const Record r = simulate(
      c, ForceLoop::Proportional, [](double t) { return t < 0.01 ? 0.0 : 50.0; }, 0.02);
  ASSERT_EQ(r.time.size(), 100u);
  EXPECT_NEAR(r.time.back(), 0.02, 1e-12);
  EXPECT_EQ(r.command.front(), 0.0);
  EXPECT_EQ(r.command.back(), 50.0);
  EXPECT_GT(r.force.back(), 25.0);  // the loop has responded to the 50 N step
}

TEST_F(ActuatorTargets, A1LargestPushForceIsAbout900N) {
  const double f = staticForce(config_, 2.0 * config_.controller.currentLimit);
  EXPECT_GE(f, 810.0);
  EXPECT_LE(f, 990.0);
}

TEST_F(ActuatorTargets, A2LargestPullForceIsAboutMinus700N) {
  const double f = staticForce(config_, -2.0 * config_.controller.currentLimit);
  EXPECT_GE(f, -800.0);
  EXPECT_LE(f, -600.0);
}

TEST_F(ActuatorTargets, A3OpenLoopBandwidthIsAbout20Hz) {
  const double bw = bandwidth(config_, ForceLoop::OpenLoop, 0.02, 3.0);
  EXPECT_GE(bw, 15.0);
  EXPECT_LE(bw, 25.0);
}

TEST_F(ActuatorTargets, A4A5A6BandwidthsFallWithAmplitudeButSitAboveTheirBandsAsDocumented) {
  const double amplitudes[] = {20.0, 30.0, 120.0, 220.0, 510.0};
  double previous = 1e9;
  for (double a : amplitudes) {
    const double bw = bandwidth(config_, ForceLoop::Proportional, a, 3.0);
    EXPECT_LE(bw, 1.01 * previous) << a << " N";  // A6, to the bisection resolution
    previous = bw;
    if (a == 120.0) {
      EXPECT_GT(bw, 130.0);  // A4: documented miss, above 80-130 Hz
    }
  }
  EXPECT_GT(bandwidth(config_, ForceLoop::Proportional, 20.0, 6.0), 240.0);  // A5: documented miss
}

TEST_F(ActuatorTargets, A7A8LimitCycleSitsAtTheLinearPhaseCrossoverNotAt95Hz) {
  const LimitCycleOnset onset = limitCycleOnset(config_);
  // A limit cycle exists above the nominal gain (A7 is a documented near miss: 4.4 is the band's
  // top) ...
  EXPECT_GT(onset.kf, 2.44);
  EXPECT_LT(onset.kf, 6.0);
  // ... at the documented cause of the A8 miss: where the published linear blocks reach -180 deg.
  const double crossover = linearPhaseCrossoverHz(config_);
  EXPECT_GT(crossover, 150.0);
  EXPECT_NEAR(onset.frequencyHz, crossover, 0.15 * crossover);
}

TEST_F(ActuatorTargets, A9NoLimitCycleAtTheNominalGain) {
  EXPECT_FALSE(freeOscillation(config_, 2.44).sustained);
}

TEST_F(ActuatorTargets, A10ToA13LeadLagStepAsDocumented) {
  const StepMetrics step = forceStep(config_, ForceLoop::LeadLag, 200.0);
  // A10, documented near miss: the lead-lag's DC gain 7.5 (against K_f = 2.44) shrinks the
  // proportional loop's static error, but not to 8 N.
  const StepMetrics proportional = forceStep(config_, ForceLoop::Proportional, 200.0, 0.3);
  EXPECT_GT(step.steadyStateError, 0.0);
  EXPECT_LT(step.steadyStateError, 0.5 * proportional.steadyStateError);
  // A11, documented miss caused by current saturation: the direct term exceeds the limit.
  const ControllerConfig& c = config_.controller;
  EXPECT_GT(c.ka * makeLeadLag(c).d * 200.0, c.currentLimit);
  EXPECT_LT(step.riseTime, 0.006);
  // A12, A13 in band.
  EXPECT_GE(step.overshoot, 0.10);
  EXPECT_LE(step.overshoot, 0.22);
  EXPECT_GE(step.settlingTime, 0.05);
  EXPECT_LE(step.settlingTime, 0.15);
}

TEST_F(ActuatorTargets, A14LeadLagResidualAtZeroCommandIsBelow1N) {
  EXPECT_LT(zeroCommandResidual(config_), 1.0);
}

TEST_F(ActuatorTargets, A15ProportionalLowFrequencyErrorIs5To25N) {
  const double error = lowFrequencyError(config_, 100.0, 0.5);
  EXPECT_GE(error, 5.0);
  EXPECT_LE(error, 25.0);
}

TEST_F(ActuatorTargets, A16SinusoidsShowLittleDistortion) {
  EXPECT_LT(sineDistortion(config_, 500.0, 20.0), 0.10);
  EXPECT_LT(sineDistortion(config_, 200.0, 63.0), 0.10);
}

TEST_F(ActuatorTargets, A17DampingCurvesReproduceFigure29) {
  const DampingCheck d = checkDampingCurves(config_);
  EXPECT_GE(d.topCurveAt35, 900.0);
  EXPECT_LE(d.topCurveAt35, 1300.0);
  EXPECT_TRUE(d.monotoneInVelocity);
  EXPECT_TRUE(d.decreasingInOpening);
}

TEST_F(ActuatorTargets, A18HysteresisMinorLoopsCloseInsideTheMajorLoop) {
  const HysteresisCheck h = checkHysteresis(config_);
  EXPECT_GT(h.loopWidth, 0.0);
  EXPECT_TRUE(h.minorLoopsInside);
  EXPECT_TRUE(h.minorLoopsClose);
}

TEST_F(ActuatorTargets, ReportListsEveryTargetInOrderAndExplainsEveryMiss) {
  const std::vector<TargetResult> all = runActuatorTargets(config_);
  ASSERT_EQ(all.size(), 18u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const TargetResult& r = all[i];
    EXPECT_EQ(r.id, "A" + std::to_string(i + 1));
    if (r.id != "A17" && r.id != "A18") {
      EXPECT_EQ(r.pass, r.value >= r.low && r.value <= r.high) << r.id;
    }
    if (!r.pass) {
      EXPECT_THAT(r.note, HasSubstr("MISS:")) << r.id;
    }
  }
  // The documented misses (docs/model.md, section 3) and nothing else.
  for (const TargetResult& r : all) {
    const bool documentedMiss = r.id == "A4" || r.id == "A5" || r.id == "A7" || r.id == "A8" ||
                                r.id == "A10" || r.id == "A11";
    EXPECT_EQ(r.pass, !documentedMiss) << r.id << " = " << r.value << "; " << r.note;
  }
}

}  // namespace
}  // namespace rigbench::sim

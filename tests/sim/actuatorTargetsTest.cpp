// The actuator reproduction targets A1-A18 of targets.md (standard conditions: piston locked,
// proportional K_f = 2.44 unless stated). Targets the model reaches are asserted in their bands;
// the documented misses (docs/model.md, "Targets the model misses") are asserted as the miss and
// its stated cause, so a change that alters either shows up here.
#include <cmath>
#include <complex>
#include <map>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/actuatorConfig.h"
#include "sim/actuatorExperiments.h"
#include "sim/linearBlocks.h"

namespace rigbench::sim {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = 3.14159265358979323846;

class ActuatorTargets : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    config_ = new ActuatorConfig(loadActuatorConfig(defaultRigFile()));
    results_ = new std::map<std::string, TargetResult>();
    for (const TargetResult& r : runActuatorTargets(*config_)) (*results_)[r.id] = r;
  }
  static void TearDownTestSuite() {
    delete results_;
    delete config_;
  }
  static const TargetResult& target(const std::string& id) { return results_->at(id); }
  static void expectInBand(const std::string& id) {
    const TargetResult& r = target(id);
    EXPECT_TRUE(r.pass) << id << " " << r.what << " = " << r.value << " not in [" << r.low << ", "
                        << r.high << "]; " << r.note;
  }

  static ActuatorConfig* config_;
  static std::map<std::string, TargetResult>* results_;
};
ActuatorConfig* ActuatorTargets::config_ = nullptr;
std::map<std::string, TargetResult>* ActuatorTargets::results_ = nullptr;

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

TEST_F(ActuatorTargets, A1LargestPushForceIsAbout900N) { expectInBand("A1"); }
TEST_F(ActuatorTargets, A2LargestPullForceIsAboutMinus700N) { expectInBand("A2"); }
TEST_F(ActuatorTargets, A3OpenLoopBandwidthIsAbout20Hz) { expectInBand("A3"); }

TEST_F(ActuatorTargets, A4ClosedLoopBandwidthAt120NIsTheDocumentedMissAboveTheBand) {
  const TargetResult& r = target("A4");
  EXPECT_GT(r.value, r.high);
  EXPECT_THAT(r.note, HasSubstr("MISS:"));
}

TEST_F(ActuatorTargets, A5SmallSignalBandwidthIsTheDocumentedMissAboveTheBand) {
  const TargetResult& r = target("A5");
  EXPECT_GT(r.value, r.high);
  EXPECT_THAT(r.note, HasSubstr("MISS:"));
}

TEST_F(ActuatorTargets, A6BandwidthDoesNotIncreaseWithAmplitude) { expectInBand("A6"); }

TEST_F(ActuatorTargets, A7LimitCycleExistsJustAboveTheBandAsDocumented) {
  const TargetResult& r = target("A7");
  EXPECT_GT(r.value, 2.44);  // a limit cycle exists, and not at the nominal gain
  EXPECT_LT(r.value, 6.0);
  if (!r.pass) {
    EXPECT_THAT(r.note, HasSubstr("MISS:"));
  }
}

TEST_F(ActuatorTargets, A8LimitCycleSitsAtTheLinearPhaseCrossoverNotAt95Hz) {
  // The documented cause of the miss: the oscillation is where the published linear blocks
  // reach -180 degrees.
  const double crossover = linearPhaseCrossoverHz(*config_);
  EXPECT_GT(crossover, 150.0);
  EXPECT_NEAR(target("A8").value, crossover, 0.15 * crossover);
  EXPECT_FALSE(target("A8").pass);
}

TEST_F(ActuatorTargets, A9NoLimitCycleAtTheNominalGain) { expectInBand("A9"); }

TEST_F(ActuatorTargets, A10LeadLagSteadyErrorIsSmallButAboveTheBandAsDocumented) {
  const TargetResult& r = target("A10");
  EXPECT_GT(r.value, 0.0);
  // The lead-lag's DC gain 7.5 against K_f = 2.44 must shrink the proportional loop's error:
  // compare with the static error of a 200 N proportional step.
  const StepMetrics proportional = forceStep(*config_, ForceLoop::Proportional, 200.0, 0.3);
  EXPECT_LT(r.value, 0.5 * proportional.steadyStateError);
  if (!r.pass) {
    EXPECT_THAT(r.note, HasSubstr("MISS:"));
  }
}

TEST_F(ActuatorTargets, A11RiseTimeMissIsCausedByCurrentSaturation) {
  const TargetResult& r = target("A11");
  EXPECT_LT(r.value, r.low);
  const ControllerConfig& c = config_->controller;
  const double directCurrent = c.ka * makeLeadLag(c).d * 200.0;
  EXPECT_GT(directCurrent, c.currentLimit);
  EXPECT_THAT(r.note, HasSubstr("saturates"));
}

TEST_F(ActuatorTargets, A12LeadLagOvershootIsAbout16Percent) { expectInBand("A12"); }
TEST_F(ActuatorTargets, A13LeadLagSettlesInAbout100ms) { expectInBand("A13"); }
TEST_F(ActuatorTargets, A14LeadLagResidualAtZeroCommandIsBelow1N) { expectInBand("A14"); }
TEST_F(ActuatorTargets, A15ProportionalLowFrequencyErrorIs5To25N) { expectInBand("A15"); }
TEST_F(ActuatorTargets, A16SinusoidsShowLittleDistortion) { expectInBand("A16"); }
TEST_F(ActuatorTargets, A17DampingCurvesReproduceFigure29) { expectInBand("A17"); }
TEST_F(ActuatorTargets, A18HysteresisMinorLoopsCloseInsideTheMajorLoop) { expectInBand("A18"); }

TEST_F(ActuatorTargets, EveryTargetIsReportedOnceInOrder) {
  const std::vector<TargetResult> all = runActuatorTargets(*config_);
  ASSERT_EQ(all.size(), 18u);
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].id, "A" + std::to_string(i + 1));
}

}  // namespace
}  // namespace rigbench::sim

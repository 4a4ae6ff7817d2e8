#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/actuatorConfig.h"
#include "sim/actuatorExperiments.h"
#include "sim/identificationExperiments.h"
#include "sim/jointConfig.h"

namespace rigbench::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The actuator with every nonlinear block made linear or removed: a straight hysteresis branch
// (no loop), no damping curve and no friction, ideal sensors and driver. Around the valve's null
// only F~ is left, and a small signal sees its slope: the plant is then G(z) D(z) k_s S(s) times
// a gain.
ActuatorConfig linearisedActuator() {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.hysteresis.pointCount = 2;
  c.hysteresis.currents[0] = -1.0;
  c.hysteresis.currents[1] = 1.0;
  c.hysteresis.positions[0] = -3.0e-5;
  c.hysteresis.positions[1] = 4.0e-5;
  for (std::size_t k = 0; k < c.damping.knotCount; ++k) c.damping.amplitudes[k] = 0.0;
  c.damping.linear = 0.0;
  c.friction.coulomb = 0.0;
  c.friction.sigma = 0.0;
  c.sensors.forceResolution = 0.0;
  c.sensors.lvdtResolution = 0.0;
  c.controller.currentResolution = 0.0;
  c.controller.currentOffset = restCurrentOffset(c);
  return c;
}

double db(std::complex<double> h) { return 20.0 * std::log10(std::abs(h)); }

TEST(IdentifyLockedActuator, OnALinearisedActuatorTheArxModelIsTheSimulatorsLinearBlocks) {
  ActuatorIdentificationOptions o;
  o.amplitudeA = 0.002;
  o.durationS = 1.0;
  const ActuatorIdentification r = identifyLockedActuator(linearisedActuator(), o);
  // What is left is F~'s curvature over the +-0.002 A swing.
  EXPECT_GT(r.selection.validationFitPercent, 98.0);
  // Relative to DC, up to 185 Hz: within 0.5 dB of G D k_s S, and within half a plant sample of
  // phase at 95 Hz (3.4 deg): the continuous load cell behind a zero-order hold, sampled at the end
  // of each period, is the only part a discrete model approximates.
  EXPECT_LT(r.worstMagnitudeDeviationDb, 0.5);
  EXPECT_NEAR(r.identifiedPhaseAt95HzDeg, r.linearBlocksPhaseAt95HzDeg, 3.4);
  // The model sheet's figure for G(z) D(z) alone at 95 Hz is -119.9 deg; the load cell adds a
  // few degrees of lag at 95 Hz (412 Hz resonance, zeta 0.14).
  EXPECT_NEAR(r.linearBlocksPhaseAt95HzDeg, -119.9, 6.0);
  EXPECT_LT(r.linearBlocksPhaseAt95HzDeg, -119.9);
  // And eq. 2.14 as read in the model sheet: -137.5 deg.
  EXPECT_NEAR(r.thesisArxPhaseAt95HzDeg, -137.5, 0.5);
}

TEST(IdentifyLockedActuator, OnTheNominalActuatorFindsAHighOrderModelThatPredictsHeldOutData) {
  const ActuatorIdentification r = identifyLockedActuator(loadActuatorConfig(defaultRigFile()), {});
  EXPECT_GT(r.selection.validationFitPercent, 85.0);
  EXPECT_GE(r.selection.chosen.model.orders.na, 4);
  EXPECT_GE(r.selection.chosen.model.orders.nb, 6);
  // Stable model: every pole inside the unit circle.
  for (const auto& p : r.selection.chosen.model.poles()) EXPECT_LT(std::abs(p), 1.0);
  // DC gain against the static force slope about the trim: F~ over +-0.02 A.
  const ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  const double slope = (staticForce(c, 0.02) - staticForce(c, -0.02)) / 0.04;
  EXPECT_GT(r.selection.chosen.model.staticGain(), 0.3 * slope);
  EXPECT_LT(r.selection.chosen.model.staticGain(), 1.5 * slope);
}

TEST(IdentifyForceLoop, OnALinearisedActuatorTheMultisineResponseIsTheSineResponse) {
  const ActuatorConfig c = linearisedActuator();
  ForceLoopIdentificationOptions o;
  o.peakAmplitudeN = 5.0;
  o.realisations = 1;
  const ForceLoopIdentification r = identifyForceLoop(c, o);
  ASSERT_GT(r.coherentBins, 100u);
  for (double f : {19.53125, 97.65625, 195.3125}) {
    std::size_t k = 0;
    while (std::abs(r.measured.frequencyHz[k] - f) > 1e-6) ++k;
    ASSERT_GT(r.measured.coherence[k], 0.99) << f;
    const double sine = sineGain(c, ForceLoop::Proportional, 1.0, f);
    EXPECT_NEAR(db(r.measured.response[k]), 20.0 * std::log10(sine), 0.2) << f;
  }
}

TEST(IdentifyForceLoop, OnTheNominalActuatorGivesABandwidthAndMarginsWithCoherentBins) {
  ForceLoopIdentificationOptions o;
  o.realisations = 2;
  const ForceLoopIdentification r = identifyForceLoop(loadActuatorConfig(defaultRigFile()), o);
  EXPECT_GT(r.coherentBins, 100u);
  // The published linear blocks put the proportional loop's -3 dB point near 220 Hz (docs/model.md:
  // A4 is a documented miss); the loop crosses over near 90 Hz with -180 deg near 180 Hz.
  EXPECT_GT(r.bandwidthHz, 150.0);
  EXPECT_LT(r.bandwidthHz, 300.0);
  EXPECT_GT(r.loop.margins.gainCrossoverHz, 60.0);
  EXPECT_LT(r.loop.margins.gainCrossoverHz, 120.0);
  EXPECT_GT(r.loop.margins.phaseMarginDeg, 20.0);
  EXPECT_GT(r.loop.margins.gainMarginDb, 2.0);
}

TEST(IdentifyJoint, PdResponseIsWithinTwoDecibelsOfTheIdealUpToFourHertzAsJ11) {
  const JointSimulatorConfig c = loadJointSimulatorConfig(defaultRigFile());
  const JointIdentification r = identifyJoint(c, {});
  ASSERT_GT(r.frequencyHz.size(), 5u);
  EXPECT_LT(r.worstDeviationUpTo4HzDb, 2.0);
  // Design: L = (Kp + Kd s) / s^2 crosses |L| = 1 at w^2 = (Kd^2 + sqrt(Kd^4 + 4 Kp^2)) / 2 with
  // phase margin atan(Kd w / Kp).
  const double w2 = (std::pow(r.kd, 2) + std::sqrt(std::pow(r.kd, 4) + 4.0 * r.kp * r.kp)) / 2.0;
  const double w = std::sqrt(w2);
  EXPECT_NEAR(r.designGainCrossoverHz, w / (2.0 * kPi), 1e-6);
  EXPECT_NEAR(r.designPhaseMarginDeg, std::atan(r.kd * w / r.kp) * 180.0 / kPi, 1e-6);
  // The real force loops add lag: the measured loop has less phase margin than the design.
  EXPECT_LT(r.loop.margins.phaseMarginDeg, r.designPhaseMarginDeg);
  EXPECT_GT(r.loop.margins.phaseMarginDeg, 15.0);
}

TEST(IdentifyLockedActuator, RefusesBadOptionsNamingTheField) {
  ActuatorIdentificationOptions o;
  o.amplitudeA = -1.0;
  try {
    identifyLockedActuator(loadActuatorConfig(defaultRigFile()), o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("amplitudeA"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rigbench::sim

#include <gtest/gtest.h>

#include "core/design/hInfLeadDesign.h"
#include "core/design/pdDesign.h"
#include "core/lti/discretisation.h"
#include "core/lti/frequencyAnalysis.h"

namespace rigbench {
namespace {

constexpr double kOracleB0 = 469.875916870416;
constexpr double kOracleB1 = -467.53239608802;
constexpr double kOracleA1 = -0.9559902200489;

TEST(HInfLeadDesign, DiscretisedGainsMatchTustinClosedFormX5) {
  const FirstOrderSection c = hInfLeadTustin(HInfLeadSpec{15.0}, 0.71, 1e-3);
  EXPECT_NEAR(c.b0, kOracleB0, std::abs(kOracleB0) * 1e-12);
  EXPECT_NEAR(c.b1, kOracleB1, std::abs(kOracleB1) * 1e-12);
  EXPECT_NEAR(c.a1, kOracleA1, std::abs(kOracleA1) * 1e-12);
  // C(1) = static stiffness I wa^2 / 3, C(-1) = high-frequency gain.
  EXPECT_NEAR((c.b0 + c.b1) / (1.0 + c.a1), 53.25, 1e-9);
  EXPECT_NEAR((c.b0 - c.b1) / (1.0 - c.a1), 479.25, 1e-9);
}

TEST(HInfLeadDesign, GeneralTustinOfTheContinuousControllerAgreesWithEquation5_64) {
  const HInfLeadDesign d = designHInfLead(HInfLeadSpec{15.0}, 0.71);
  const lti::TransferFunction cz = lti::tustin(d.controller, 1e-3);
  const FirstOrderSection closed = hInfLeadTustin(HInfLeadSpec{15.0}, 0.71, 1e-3);
  for (double w : {0.1, 10.0, 100.0, 1000.0, 3000.0}) {
    const std::complex<double> z = std::exp(std::complex<double>(0.0, w * 1e-3));
    const std::complex<double> expected = (closed.b0 + closed.b1 / z) / (1.0 + closed.a1 / z);
    EXPECT_NEAR(std::abs(cz.evaluate(z) - expected), 0.0, 1e-9 * std::abs(expected)) << w;
  }
}

TEST(HInfLeadDesign, SensitivityAndComplementaryAreThoseOfTheLoopItCloses) {
  const double wa = 15.0, inertia = 0.71;
  const HInfLeadDesign d = designHInfLead(HInfLeadSpec{wa}, inertia);
  const lti::TransferFunction loop = d.controller * jointPlant(inertia);
  for (double w : {0.3, 3.0, 15.0, 40.0, 400.0}) {
    const std::complex<double> l = loop.frequencyResponse(w);
    EXPECT_NEAR(std::abs(d.sensitivity.frequencyResponse(w) - 1.0 / (1.0 + l)), 0.0, 1e-12) << w;
    EXPECT_NEAR(std::abs(d.complementary.frequencyResponse(w) - l / (1.0 + l)), 0.0, 1e-12) << w;
    // The equalising property: |W S| = 3 / wa^2 at every frequency.
    EXPECT_NEAR(std::abs(d.weighting.frequencyResponse(w) * d.sensitivity.frequencyResponse(w)),
                3.0 / (wa * wa), 1e-12)
        << w;
  }
}

TEST(HInfLeadDesign, LoopHasOracleMarginsAndPeaks) {
  const HInfLeadDesign d = designHInfLead(HInfLeadSpec{15.0}, 0.71);
  const lti::TransferFunction loop = d.controller * jointPlant(0.71);
  const lti::Margins m = lti::margins(loop);
  EXPECT_NEAR(m.phaseMarginDeg, 53.13010235, 53.13010235 * 1e-6);
  EXPECT_NEAR(m.gainCrossoverRadPerS, 15.0, 15.0 * 1e-6);
  EXPECT_NEAR(lti::sensitivityPeak(loop).value, 1.299038106, 1.299038106 * 1e-6);
}

TEST(HInfLeadDesign, RejectsNonPositiveCornerAndSampleTime) {
  EXPECT_THROW(designHInfLead(HInfLeadSpec{0.0}, 0.71), std::invalid_argument);
  EXPECT_THROW(hInfLeadTustin(HInfLeadSpec{15.0}, 0.71, -1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench

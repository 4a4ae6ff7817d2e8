#include <gtest/gtest.h>

#include "core/design/pdDesign.h"
#include "core/lti/frequencyAnalysis.h"

namespace rigbench {
namespace {

TEST(PdDesign, GainsFromNaturalFrequencyAndDampingMatchThesisX2) {
  const PdGains g = designPd(25.0, 0.71);
  EXPECT_DOUBLE_EQ(g.kp, 625.0);
  EXPECT_DOUBLE_EQ(g.kd, 35.5);
}

TEST(PdDesign, PublishedGainsGiveOracleMarginsX3) {
  const auto loop = pdLoop(PdGains{632.0, 35.7}, 0.71, 0.71);
  const lti::Margins m = lti::margins(loop);
  EXPECT_TRUE(std::isinf(m.gainMargin));
  EXPECT_NEAR(m.phaseMarginDeg, 65.68235916, 65.68235916 * 1e-6);
  EXPECT_NEAR(m.gainCrossoverRadPerS, 39.17581409, 39.17581409 * 1e-6);
}

TEST(PdDesign, RejectsNonPositiveDesignInputsNamingTheField) {
  try {
    designPd(-1.0, 0.7);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("omegaN = -1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(designPd(25.0, 0.0), std::invalid_argument);
  EXPECT_THROW(pdLoop(PdGains{632.0, 35.7}, 0.0, 0.71), std::invalid_argument);
  std::string error;
  EXPECT_FALSE((PdGains{std::nan(""), 1.0}).isValid(&error));
  EXPECT_NE(error.find("PdGains.kp"), std::string::npos) << error;
}

TEST(PdDesign, DiscreteEquivalentIsTheBackwardDifferenceLaw) {
  const PdGains g{632.0, 35.7};
  const auto cz = pdDiscreteEquivalent(g, 0.71, 1e-3);
  for (double w : {1.0, 100.0, 2000.0}) {
    const std::complex<double> zinv = std::exp(std::complex<double>(0.0, -w * 1e-3));
    const std::complex<double> expected = 0.71 * (g.kp + g.kd * (1.0 - zinv) / 1e-3);
    EXPECT_NEAR(std::abs(cz.frequencyResponse(w) - expected), 0.0, 1e-9 * std::abs(expected));
  }
}

TEST(PdDesign, DefaultGainsAreValid) {
  std::string error;
  EXPECT_TRUE(PdGains{}.isValid(&error)) << error;
}

}  // namespace
}  // namespace rigbench

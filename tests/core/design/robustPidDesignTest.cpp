#include <gtest/gtest.h>

#include "core/design/robustPidDesign.h"
#include "core/lti/transferFunction.h"

namespace rigbench {
namespace {

TEST(RobustPidDesign, ThesisInnerGainsAndOneHertzTriplePoleGiveX1Gains) {
  const RobustPidDesign d = designRobustPid(RobustPidSpec{});
  EXPECT_NEAR(d.gains.kp, 118.4, 118.4 * 1e-3);
  EXPECT_NEAR(d.gains.kd, 18.85, 18.85 * 1e-3);
  EXPECT_NEAR(d.gains.ki, 248.1, 248.1 * 1e-3);
  // The intermediate state-feedback products printed in the thesis: K2 Kp = 93.13, K3 Kp = 11.71.
  EXPECT_NEAR(d.k2 * 25.3, 93.13, 0.05);
  EXPECT_NEAR(d.k3 * 25.3, 11.71, 0.01);
  EXPECT_NEAR(d.k1 * 25.3, 248.1, 0.1);
}

// For any inner loop and any robust poles the closed loop s^3 + Kd~ s^2 + Kp~ s + Ki~ (eq. 5.34
// on the nominal plant) must have exactly the requested poles.
TEST(RobustPidDesign, PlacesArbitraryRobustPolesForArbitraryInnerGains) {
  RobustPidSpec spec;
  spec.inner = PdGains{40.0, 3.0};
  spec.robustPoles = {{{-4.0, 3.0}, {-4.0, -3.0}, {-10.0, 0.0}}};
  const RobustPidDesign d = designRobustPid(spec);
  const lti::Polynomial closed({d.gains.ki, d.gains.kp, d.gains.kd, 1.0});
  for (const auto& p : spec.robustPoles) {
    EXPECT_LT(std::abs(closed.evaluate(p)), 1e-9) << "pole " << p;
  }
  // (s^2 + 8 s + 25)(s + 10) = s^3 + 18 s^2 + 105 s + 250.
  EXPECT_NEAR(d.gains.kd, 18.0, 1e-9);
  EXPECT_NEAR(d.gains.kp, 105.0, 1e-9);
  EXPECT_NEAR(d.gains.ki, 250.0, 1e-9);
}

TEST(RobustPidDesign, RejectsRightHalfPlaneAndUnpairedComplexPoles) {
  RobustPidSpec spec;
  spec.robustPoles[1] = {1.0, 0.0};
  std::string error;
  EXPECT_FALSE(spec.isValid(&error));
  EXPECT_NE(error.find("robustPoles[1]"), std::string::npos) << error;
  EXPECT_THROW(designRobustPid(spec), std::invalid_argument);

  RobustPidSpec unpaired;
  unpaired.robustPoles = {{{-4.0, 3.0}, {-4.0, 2.0}, {-10.0, 0.0}}};
  EXPECT_FALSE(unpaired.isValid(&error));
  EXPECT_NE(error.find("conjugate"), std::string::npos) << error;
}

TEST(RobustPidDesign, GainsThatDestabiliseTheNominalLoopAreRefused) {
  // Routh: s^3 + 1 s^2 + 1 s + 5 has two right-half-plane roots.
  std::string error;
  EXPECT_FALSE((PidGains{1.0, 1.0, 5.0}).isValid(&error));
  EXPECT_NE(error.find("PidGains.ki = 5"), std::string::npos) << error;
  EXPECT_THROW(pidLoop(PidGains{1.0, 1.0, 5.0}, 0.71, 0.71), std::invalid_argument);
}

TEST(RobustPidDesign, LoopHasATripleIntegratorAndScalesWithTheInertiaRatio) {
  const auto l = pidLoop(PidGains{118.4, 18.85, 248.1}, 0.36, 0.71);
  const auto poles = l.poles();
  ASSERT_EQ(poles.size(), 3u);
  for (const auto& p : poles) EXPECT_NEAR(std::abs(p), 0.0, 1e-9);
  // L(j w) at w = 2: (0.36 / 0.71) (248.1 - 18.85 * 4 + 118.4 * 2j) / (2j)^3.
  const std::complex<double> s(0.0, 2.0);
  const std::complex<double> expected =
      (0.36 / 0.71) * std::complex<double>(248.1 - 18.85 * 4.0, 118.4 * 2.0) / (s * s * s);
  EXPECT_NEAR(std::abs(l.frequencyResponse(2.0) - expected), 0.0, 1e-12);
}

// The discrete equivalent is what the runtime law computes: compare C(z) applied to a sequence
// with the difference equation written out by hand.
TEST(RobustPidDesign, DiscreteEquivalentMatchesTheRuntimeDifferenceEquation) {
  const PidGains g{118.4, 18.85, 248.1};
  const double i = 0.71, t = 1e-3;
  const auto cz = pidDiscreteEquivalent(g, i, t);
  const double w = 30.0;
  const std::complex<double> zinv = std::exp(std::complex<double>(0.0, -w * t));
  const std::complex<double> expected =
      i * (g.kp + g.kd * (1.0 - zinv) / t + g.ki * t / (1.0 - zinv));
  EXPECT_NEAR(std::abs(cz.frequencyResponse(w) - expected), 0.0, 1e-9 * std::abs(expected));
}

}  // namespace
}  // namespace rigbench

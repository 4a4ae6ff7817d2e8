// The sampled-loop check (core/design/sampledLoop.h) against closed forms and the oracle's
// robustness figure (targets X7: the PID loop is unstable below I^ = 0.0789).
#include <cmath>

#include <gtest/gtest.h>

#include "core/design/hInfLeadDesign.h"
#include "core/design/pdDesign.h"
#include "core/design/robustPidDesign.h"
#include "core/design/sampledLoop.h"
#include "core/lti/discretisation.h"
#include "core/lti/polynomial.h"

namespace rigbench {
namespace {

constexpr double kI = 0.71;  // kg m^2, the joint (resources/rig.toml)
constexpr double kT = 1e-3;  // s, 1 kHz
constexpr double kPi = 3.14159265358979323846;

SampledLoopCheck pd(const PdGains& g, double estimate = kI) {
  return checkSampledLoop(pdDiscreteEquivalent(g, estimate, kT), pdLoop(g, estimate, kI), kI);
}

SampledLoopCheck pid(double estimate) {
  const PidGains g;  // the thesis gains
  return checkSampledLoop(pidDiscreteEquivalent(g, estimate, kT), pidLoop(g, estimate, kI), kI);
}

TEST(SampledLoop, ProportionalControlOfTheHeldDoubleIntegratorIsUnstableAsTheClosedFormSays) {
  // C = k, G(z) = T^2 (z + 1) / (2 I (z - 1)^2): the characteristic polynomial
  // z^2 + (a - 2) z + (1 + a), a = k T^2 / (2 I), has its root product 1 + a > 1, and for
  // a < 4 complex roots of modulus sqrt(1 + a).
  const double k = 1000.0, a = k * kT * kT / (2.0 * kI);
  const lti::TransferFunction c = lti::TransferFunction::gain(k, lti::Domain::Discrete, kT);
  const lti::TransferFunction design = jointPlant(kI).scaled(k);
  const SampledLoopCheck r = checkSampledLoop(c, design, kI);
  EXPECT_FALSE(r.stable);
  EXPECT_FALSE(r.passed());
  EXPECT_NEAR(r.largestPoleMagnitude, std::sqrt(1.0 + a), 1e-9);
  EXPECT_NE(r.reason.find("unstable"), std::string::npos) << r.reason;
}

TEST(SampledLoop, TheThesisPdPassesWithItsClosedFormCrossover) {
  const PdGains g{632.0, 35.7};
  const SampledLoopCheck r = pd(g);
  EXPECT_TRUE(r.stable) << r.reason;
  EXPECT_TRUE(r.passed()) << r.reason;
  // |I^ (Kd j w + Kp)| = I w^2 with I^ = I: w^2 = (Kd^2 + sqrt(Kd^4 + 4 Kp^2)) / 2.
  const double w2 = (std::pow(g.kd, 2) + std::sqrt(std::pow(g.kd, 4) + 4.0 * g.kp * g.kp)) / 2.0;
  EXPECT_NEAR(r.designCrossoverRadPerS, std::sqrt(w2), 1e-6 * std::sqrt(w2));
  EXPECT_NEAR(r.nyquistRadPerS, kPi / kT, 1e-9);
  EXPECT_NEAR(r.crossoverLimitRadPerS, 0.2 * kPi / kT, 1e-9);
  EXPECT_GT(r.sampledMargins.phaseMarginDeg, 45.0);
  EXPECT_NE(r.reason.find("stable"), std::string::npos) << r.reason;
}

TEST(SampledLoop, Kp1e8HasItsCrossoverFarBeyondPiOverTAndIsRefused) {
  const PdGains g{1e8, 35.7};
  const SampledLoopCheck r = pd(g);
  const double w2 = (std::pow(g.kd, 2) + std::sqrt(std::pow(g.kd, 4) + 4.0 * g.kp * g.kp)) / 2.0;
  EXPECT_NEAR(r.designCrossoverRadPerS, std::sqrt(w2), 1e-6 * std::sqrt(w2));  // about 1e4
  EXPECT_GT(r.designCrossoverRadPerS, 3.0 * r.nyquistRadPerS);
  EXPECT_FALSE(r.crossoverOk);
  EXPECT_FALSE(r.stable);
  EXPECT_FALSE(r.passed());
  EXPECT_NE(r.reason.find("x pi/T"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("10 x the crossover frequency"), std::string::npos) << r.reason;
}

TEST(SampledLoop, ThePidLoopIsUnstableBelowTheOraclesInertiaEstimate) {
  EXPECT_FALSE(pid(0.07).stable) << pid(0.07).reason;
  // Just outside: 1 + 9e-5 (six digits in the reason, so it does not read "|z| = 1").
  EXPECT_NE(pid(0.07).reason.find("|z| = 1.00009"), std::string::npos) << pid(0.07).reason;
  EXPECT_FALSE(pid(0.07).passed());
  for (double estimate : {0.71, 0.36, 0.2}) {  // the thesis's estimates
    EXPECT_TRUE(pid(estimate).passed()) << pid(estimate).reason;
  }
  // The sampled loop's threshold (bisection on I^) is the continuous one, 0.0789 (X7), to 2 %:
  // at 1 kHz the hold barely moves a loop crossing over at about 20 rad/s.
  double lo = 0.05, hi = 0.2;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (pid(mid).stable ? hi : lo) = mid;
  }
  EXPECT_NEAR(hi, 0.0789, 0.02 * 0.0789);
}

TEST(SampledLoop, TheThesisHInfLeadPasses) {
  const HInfLeadSpec spec{15.0};
  const HInfLeadDesign d = designHInfLead(spec, kI);
  const SampledLoopCheck r =
      checkSampledLoop(lti::tustin(d.controller, kT), d.controller * jointPlant(kI), kI);
  EXPECT_TRUE(r.passed()) << r.reason;
}

TEST(SampledLoop, ALowerRateMovesTheCrossoverLimit) {
  // The thesis PD crosses over at about 45 rad/s; 0.2 pi/T is above it at 1 kHz (628 rad/s) and
  // below it at 50 Hz (31.4 rad/s).
  const PdGains g{632.0, 35.7};
  const double T = 0.02;
  const SampledLoopCheck r =
      checkSampledLoop(pdDiscreteEquivalent(g, kI, T), pdLoop(g, kI, kI), kI);
  EXPECT_FALSE(r.crossoverOk) << r.reason;
  EXPECT_NEAR(r.crossoverLimitRadPerS, 0.2 * kPi / T, 1e-9);
}

TEST(SampledLoopRules, AFractionOutsideZeroToOneIsRefusedNamingIt) {
  SampledLoopRules rules;
  rules.maxCrossoverFraction = 1.5;
  std::string error;
  EXPECT_FALSE(rules.isValid(&error));
  EXPECT_NE(error.find("SampledLoopRules.maxCrossoverFraction = 1.5: must lie in (0, 1]"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace rigbench

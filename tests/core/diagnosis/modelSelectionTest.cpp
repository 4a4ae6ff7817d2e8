#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/diagnosis/modelSelection.h"

namespace rigbench::diagnosis {
namespace {

std::vector<double> autoregressive(std::size_t n, double a, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> w(0.0, 1.0);
  std::vector<double> e;
  double previous = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    previous = a * previous + w(rng);
    e.push_back(previous);
  }
  return e;
}

TEST(EffectiveSampleCount, IsAboutNForWhiteNoise) {
  EXPECT_NEAR(effectiveSampleCount(autoregressive(20000, 0.0, 1)), 20000.0, 2000.0);
}

TEST(EffectiveSampleCount, IsNTimesOneMinusAOverOnePlusAForAnArOneResidual) {
  // The integrated autocorrelation time of AR(1) is (1 + a) / (1 - a) = 9 for a = 0.8.
  EXPECT_NEAR(effectiveSampleCount(autoregressive(20000, 0.8, 2)), 20000.0 / 9.0,
              0.2 * 20000.0 / 9.0);
  EXPECT_THROW(effectiveSampleCount(autoregressive(100, 0.8, 2), 0), std::invalid_argument);
}

TEST(InformationCriterion, MatchesTheClosedFormsOfAicAiccAndBic) {
  // One channel, V = 0.04, N = 500, k = 3.
  const InformationCriterion ic = informationCriterion({{0.04, 500.0}}, 3);
  const double lnL = 500.0 * std::log(0.04);
  EXPECT_NEAR(ic.logLikelihoodTerm, lnL, 1e-9);
  EXPECT_NEAR(ic.aic, lnL + 6.0, 1e-9);
  EXPECT_NEAR(ic.aicc, lnL + 6.0 + 2.0 * 3.0 * 4.0 / (500.0 - 4.0), 1e-9);
  EXPECT_NEAR(ic.bic, lnL + 3.0 * std::log(500.0), 1e-9);
  // Two channels add their terms; the penalty uses the pooled N.
  const InformationCriterion two = informationCriterion({{0.04, 500.0}, {2.0, 300.0}}, 3);
  EXPECT_NEAR(two.logLikelihoodTerm, lnL + 300.0 * std::log(2.0), 1e-9);
  EXPECT_NEAR(two.bic, two.logLikelihoodTerm + 3.0 * std::log(800.0), 1e-9);
  EXPECT_TRUE(std::isinf(informationCriterion({{0.04, 3.0}}, 2).aicc));
}

TEST(InformationCriterion, ChargesForAParameterThatBuysTooLittleFit) {
  // With N_eff = 400, one more parameter pays in AIC only if it lowers V by more than
  // exp(-2 / 400) = 0.5 %: 0.2 % does not pay, 2 % does.
  const double n = 400.0;
  const InformationCriterion base = informationCriterion({{1.0, n}}, 2);
  EXPECT_GT(informationCriterion({{0.998, n}}, 3).aic, base.aic);
  EXPECT_LT(informationCriterion({{0.98, n}}, 3).aic, base.aic);
  EXPECT_GT(informationCriterion({{0.998, n}}, 3).bic, base.bic);
}

TEST(InformationCriterion, RefusesBadTermsNamingTheChannel) {
  EXPECT_THROW(informationCriterion({}, 1), std::invalid_argument);
  EXPECT_THROW(informationCriterion({{1.0, 10.0}}, -1), std::invalid_argument);
  try {
    informationCriterion({{1.0, 10.0}, {0.0, 10.0}}, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("channel 1 has meanSquaredError = 0"), std::string::npos)
        << e.what();
  }
}

TEST(AkaikeWeights, AreTheNormalisedRelativeLikelihoods) {
  const std::vector<double> w = akaikeWeights({10.0, 12.0, 10.0 + 2.0 * std::log(100.0)});
  const double sum = 1.0 + std::exp(-1.0) + 0.01;
  EXPECT_NEAR(w[0], 1.0 / sum, 1e-12);
  EXPECT_NEAR(w[1], std::exp(-1.0) / sum, 1e-12);
  EXPECT_NEAR(w[2], 0.01 / sum, 1e-12);
  const std::vector<double> inf = akaikeWeights({5.0, std::numeric_limits<double>::infinity()});
  EXPECT_DOUBLE_EQ(inf[0], 1.0);
  EXPECT_DOUBLE_EQ(inf[1], 0.0);
  EXPECT_THROW(akaikeWeights({}), std::invalid_argument);
}

TEST(ComparePaired, OfACandidateThatHalvesEveryRunIsCertain) {
  const std::vector<double> before = {0.4, 0.3, 0.5, 0.2, 0.6, 0.35};
  std::vector<double> after;
  for (double b : before) after.push_back(0.5 * b);
  const PairedComparison p = comparePaired(before, after);
  EXPECT_EQ(p.runs, 6u);
  EXPECT_EQ(p.improved, 6u);
  EXPECT_EQ(p.worsened, 0u);
  EXPECT_DOUBLE_EQ(p.shareImproved, 1.0);
  EXPECT_NEAR(p.shrink, 0.5, 1e-12);
  EXPECT_NEAR(p.medianShrink, 0.5, 1e-12);
  EXPECT_NEAR(p.meanShrink, 0.5, 1e-12);
  EXPECT_NEAR(p.signTestPValue, 1.0 / 64.0, 1e-12);  // 2^-6
  EXPECT_NEAR(p.bootstrapLow, 0.5, 1e-12);
  EXPECT_NEAR(p.bootstrapHigh, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(p.probabilityImproved, 1.0);
}

TEST(ComparePaired, OfACoinFlipCandidateIsNotSignificant) {
  // 5 of 10 improved by 10 %, 5 worsened by 10 %: P(X >= 5 | Bin(10, 1/2)) = 638 / 1024.
  std::vector<double> before(10, 0.3);
  std::vector<double> after;
  for (int i = 0; i < 10; ++i) after.push_back(i % 2 == 0 ? 0.27 : 0.33);
  const PairedComparison p = comparePaired(before, after);
  EXPECT_EQ(p.improved, 5u);
  EXPECT_EQ(p.worsened, 5u);
  EXPECT_NEAR(p.signTestPValue, 638.0 / 1024.0, 1e-12);
  EXPECT_NEAR(p.meanShrink, 0.0, 1e-12);
  EXPECT_LT(p.bootstrapLow, 0.0);
  EXPECT_GT(p.bootstrapHigh, 0.0);
  EXPECT_GT(p.probabilityImproved, 0.2);
  EXPECT_LT(p.probabilityImproved, 0.8);
}

TEST(ComparePaired, LeavesTiesOutOfTheSignTestAndHonoursTheMinimumImprovement) {
  // Runs 0, 1 improve by 20 % and 2 %, run 2 ties. With a 5 % minimum only run 0 counts:
  // P(X >= 1 | Bin(2, 1/2)) = 3/4.
  PairedComparisonOptions options;
  options.minimumRelativeImprovement = 0.05;
  const PairedComparison p = comparePaired({1.0, 1.0, 1.0}, {0.8, 0.98, 1.0}, options);
  EXPECT_EQ(p.improved, 1u);
  EXPECT_NEAR(p.signTestPValue, 0.75, 1e-12);
}

TEST(ComparePaired, RefusesUnpairedOrBadNrmsesAndBadOptions) {
  EXPECT_THROW(comparePaired({0.1, 0.2}, {0.1}), std::invalid_argument);
  EXPECT_THROW(comparePaired({}, {}), std::invalid_argument);
  try {
    comparePaired({0.1, 0.0}, {0.1, 0.1});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("run 1"), std::string::npos) << e.what();
  }
  PairedComparisonOptions bad;
  bad.bootstrapResamples = 10;
  std::string error;
  EXPECT_FALSE(bad.isValid(&error));
  EXPECT_NE(error.find("bootstrapResamples = 10: must be >= 100"), std::string::npos) << error;
}

}  // namespace
}  // namespace rigbench::diagnosis

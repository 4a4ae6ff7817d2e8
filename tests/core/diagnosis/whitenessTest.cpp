#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/diagnosis/whiteness.h"

namespace rigbench::diagnosis {
namespace {

std::vector<double> whiteNoise(std::size_t n, unsigned seed, double sigma = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> e(n);
  for (double& v : e) v = noise(rng);
  return e;
}

TEST(ChiSquareUpperTail, MatchesTabulatedQuantiles) {
  // Textbook table: chi2(1) 95 % = 3.841, chi2(10) 95 % = 18.307, chi2(20) 99 % = 37.566.
  EXPECT_NEAR(chiSquareUpperTail(3.841459, 1.0), 0.05, 1e-6);
  EXPECT_NEAR(chiSquareUpperTail(18.307038, 10.0), 0.05, 1e-6);
  EXPECT_NEAR(chiSquareUpperTail(37.566235, 20.0), 0.01, 1e-6);
  // chi2(2) is exponential with mean 2: P(X >= x) = exp(-x / 2).
  EXPECT_NEAR(chiSquareUpperTail(5.0, 2.0), std::exp(-2.5), 1e-12);
  EXPECT_EQ(chiSquareUpperTail(0.0, 3.0), 1.0);
  EXPECT_THROW(chiSquareUpperTail(1.0, 0.0), std::invalid_argument);
}

TEST(Whiteness, OfAnAlternatingSequenceIsItsClosedFormAutocorrelationAndQ) {
  // e = +1, -1, +1, ... (N even): mean 0, r[k] = (-1)^k (N - k) / N.
  const std::size_t n = 100;
  std::vector<double> e(n);
  for (std::size_t i = 0; i < n; ++i) e[i] = (i % 2 == 0) ? 1.0 : -1.0;
  const int lags = 5;
  const WhitenessResult w = whiteness(e, lags);
  double q = 0.0;
  for (int k = 1; k <= lags; ++k) {
    const double expected = ((k % 2 == 0) ? 1.0 : -1.0) * (100.0 - k) / 100.0;
    EXPECT_NEAR(w.autocorrelation[static_cast<std::size_t>(k)], expected, 1e-12);
    q += expected * expected / (100.0 - k);
  }
  EXPECT_DOUBLE_EQ(w.autocorrelation[0], 1.0);
  EXPECT_NEAR(w.ljungBoxQ, 100.0 * 102.0 * q, 1e-9);
  EXPECT_EQ(w.degreesOfFreedom, lags);
  EXPECT_DOUBLE_EQ(w.band, 1.96 / 10.0);
  EXPECT_DOUBLE_EQ(w.fractionOutside, 1.0);
  EXPECT_LT(w.pValue, 1e-12);
  EXPECT_FALSE(w.isWhite());
}

TEST(Whiteness, GaussianWhiteNoisePasses) {
  int passed = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const WhitenessResult w = whiteness(whiteNoise(5000, seed), 20);
    EXPECT_EQ(w.samples, 5000u);
    // Each lag is outside the band with probability 5 %: 6 of 20 is far in the binomial's tail.
    EXPECT_LE(w.fractionOutside, 0.3) << "seed " << seed;
    if (w.isWhite(0.05)) ++passed;
  }
  // 95 % of white sequences pass at alpha = 0.05; 20 of 20 passing 15 or fewer is p < 0.003.
  EXPECT_GE(passed, 16);
}

TEST(Whiteness, AnAutoregressiveResidualWithPoleAtPointEightFails) {
  // e_k = 0.8 e_{k-1} + w_k: r[k] = 0.8^k; its r[1] alone gives Q ~ N 0.64, far beyond any table.
  const std::vector<double> w = whiteNoise(5000, 3);
  std::vector<double> e;
  double previous = 0.0;
  for (double wk : w) {
    previous = 0.8 * previous + wk;
    e.push_back(previous);
  }
  const WhitenessResult result = whiteness(e, 20);
  // The standard error of r[k] of an AR(1) is about sqrt((1 + a^2) / (1 - a^2) / N) = 0.034 at k=1
  // for N = 5000 (Bartlett); 0.1 is about 3 of them.
  EXPECT_NEAR(result.autocorrelation[1], 0.8, 0.1);
  EXPECT_NEAR(result.autocorrelation[2], 0.64, 0.1);
  EXPECT_NEAR(result.autocorrelation[3], 0.512, 0.1);
  EXPECT_GE(result.fractionOutside, 0.5);
  EXPECT_LT(result.pValue, 1e-10);
  EXPECT_FALSE(result.isWhite(0.05));
}

TEST(Whiteness, SkipsMissingSamplesAndCountsOnlyTheFiniteOnes) {
  std::vector<double> e = whiteNoise(4000, 5);
  for (std::size_t i = 0; i < e.size(); i += 97) e[i] = std::numeric_limits<double>::quiet_NaN();
  const WhitenessResult w = whiteness(e, 10);
  EXPECT_EQ(w.samples, 4000u - (4000u + 96u) / 97u);
  EXPECT_TRUE(std::isfinite(w.ljungBoxQ));
  EXPECT_LE(w.fractionOutside, 0.3);
}

TEST(Whiteness, RefusesBadLagsShortAndConstantResiduals) {
  const std::vector<double> e = whiteNoise(100, 7);
  EXPECT_THROW(whiteness(e, 0), std::invalid_argument);
  EXPECT_THROW(whiteness(e, 5, 5), std::invalid_argument);
  EXPECT_THROW(whiteness(e, 5, -1), std::invalid_argument);
  EXPECT_THROW(whiteness(std::vector<double>(6, 0.1), 5), std::invalid_argument);
  EXPECT_THROW(whiteness(std::vector<double>(50, 0.1), 5), std::invalid_argument);
  EXPECT_EQ(whiteness(e, 5, 2).degreesOfFreedom, 3);
}

TEST(DefaultWhitenessLag, IsTwentyOrAFifthOfTheSamples) {
  EXPECT_EQ(defaultWhitenessLag(5000), 20);
  EXPECT_EQ(defaultWhitenessLag(50), 10);
  EXPECT_EQ(defaultWhitenessLag(3), 1);
}

}  // namespace
}  // namespace rigbench::diagnosis

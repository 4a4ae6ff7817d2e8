#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/diagnosis/colouredNoiseLevel.h"
#include "core/diagnosis/fitMetrics.h"

namespace rigbench::diagnosis {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A slow sine (0.01 m at 0.5 Hz, sampled at 1 kHz) plus AR(1) noise of marginal level sigma
/// and pole a, optionally rounded to the step q.
std::vector<double> noisySine(double sigma, double a, double q, unsigned seed,
                              std::size_t n = 20000) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> x(n);
  double noise = sigma * normal(rng);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = 0.01 * std::sin(2.0 * kPi * 0.5 * static_cast<double>(i) * 1e-3) + noise;
    x[i] = q > 0.0 ? q * std::round(v / q) : v;
    noise = a * noise + std::sqrt(1.0 - a * a) * sigma * normal(rng);
  }
  return x;
}

TEST(ColouredNoiseLevel, AWhiteNoiseReadsItsLevelAndAZeroPole) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const ColouredNoiseLevel r = colouredNoiseLevel(noisySine(3e-5, 0.0, 0.0, seed));
    EXPECT_NEAR(r.sigma, 3e-5, 0.05 * 3e-5) << "seed " << seed;
    EXPECT_LT(r.pole, 0.1);
    EXPECT_TRUE(r.coloured);
  }
}

TEST(ColouredNoiseLevel, AnArOneNoiseReadsItsMarginalLevelWhereTheWhiteReadingIsAThirdLow) {
  // Pole 0.45: the third difference's variance gain is 8.75 instead of 20, so the white reading
  // is sqrt(8.75 / 20) = 0.66 of the marginal level.
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const std::vector<double> x = noisySine(6e-5, 0.45, 0.0, seed);
    const ColouredNoiseLevel r = colouredNoiseLevel(x);
    EXPECT_NEAR(noiseFloorSigma(x) / 6e-5, std::sqrt(8.75 / 20.0), 0.04) << "seed " << seed;
    EXPECT_NEAR(r.sigma, 6e-5, 0.12 * 6e-5) << "seed " << seed;
    EXPECT_NEAR(r.pole, 0.45, 0.1);
  }
}

TEST(ColouredNoiseLevel, ADitheredTwelveBitLvdtReadsTheNoiseLevel) {
  // The rig's 12-bit LVDT step (17.8 um) with a noise of 3.5 steps, pole 0.4.
  const double q = 1.78e-5;
  const ColouredNoiseLevel r = colouredNoiseLevel(noisySine(6.2e-5, 0.4, q, 7));
  EXPECT_TRUE(r.coloured);
  EXPECT_NEAR(r.sigma, std::sqrt(6.2e-5 * 6.2e-5 + q * q / 12.0), 0.15 * 6.2e-5);
}

TEST(ColouredNoiseLevel, ANoiseBelowTheQuantisationStepKeepsTheWhiteReading) {
  // 2 um of noise under a 17.8 um step: the rounding error is a sawtooth, not a noise.
  const std::vector<double> x = noisySine(2e-6, 0.1, 1.78e-5, 3);
  const ColouredNoiseLevel r = colouredNoiseLevel(x);
  EXPECT_FALSE(r.coloured);
  EXPECT_EQ(r.pole, 0.0);
  EXPECT_EQ(r.sigma, noiseFloorSigma(x));
}

TEST(ColouredNoiseLevel, APoleBeyondTheCapIsReadAtTheCap) {
  const ColouredNoiseLevel r = colouredNoiseLevel(noisySine(5e-5, 0.85, 0.0, 2), 0.7);
  EXPECT_NEAR(r.pole, 0.7, 1e-12);
  // Read at the cap: below the marginal level, above the white reading.
  EXPECT_LT(r.sigma, 5e-5);
  EXPECT_GT(r.sigma, r.white);
}

TEST(ColouredNoiseLevel, TooShortASignalOrABadCapIsRefused) {
  EXPECT_THROW(colouredNoiseLevel(std::vector<double>(6, 1.0)), std::invalid_argument);
  try {
    colouredNoiseLevel(noisySine(1e-5, 0.0, 0.0, 1, 100), 0.99);
    FAIL() << "a cap of 0.99 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("maxPole 0.99"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rigbench::diagnosis

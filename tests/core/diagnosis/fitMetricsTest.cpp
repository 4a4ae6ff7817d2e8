#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/diagnosis/fitMetrics.h"

namespace rigbench::diagnosis {
namespace {

constexpr double kPi = 3.14159265358979323846;

// amplitude sin(2 pi f t) sampled at fs for the given number of samples.
std::vector<double> sine(double amplitude, double frequencyHz, double fs, std::size_t n) {
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) {
    y[i] = amplitude * std::sin(2.0 * kPi * frequencyHz * static_cast<double>(i) / fs);
  }
  return y;
}

TEST(NormalisedRmsError, OfAnOffsetCopyIsTheOffsetOverThePopulationStandardDeviation) {
  // Whole periods of A sin: the population standard deviation is A / sqrt 2, so
  // NRMSE(y, y + c) = |c| sqrt(N) / (sqrt(N) A / sqrt 2) = sqrt(2) |c| / A.
  const double amplitude = 2.0;
  const double offset = 0.1;
  const std::vector<double> y = sine(amplitude, 1.0, 1000.0, 5000);
  std::vector<double> shifted = y;
  for (double& v : shifted) v += offset;
  EXPECT_NEAR(normalisedRmsError(y, shifted), std::sqrt(2.0) * offset / amplitude, 1e-9);
  EXPECT_NEAR(fitPercent(y, shifted), 100.0 * (1.0 - std::sqrt(2.0) * offset / amplitude), 1e-7);
}

TEST(NormalisedRmsError, IsZeroForAPerfectFitAndOneForTheMean) {
  const std::vector<double> y = {1.0, 3.0, -2.0, 4.0, 0.5};
  double mean = 0.0;
  for (double v : y) mean += v / 5.0;
  EXPECT_DOUBLE_EQ(normalisedRmsError(y, y), 0.0);
  EXPECT_DOUBLE_EQ(fitPercent(y, y), 100.0);
  EXPECT_NEAR(normalisedRmsError(y, std::vector<double>(5, mean)), 1.0, 1e-12);
  EXPECT_NEAR(fitPercent(y, std::vector<double>(5, mean)), 0.0, 1e-10);
}

TEST(NormalisedRmsError, SkipsSamplesWhereEitherSignalIsNotFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Over the finite pairs (1, 3): mean 2, spread 1 + 1 = 2, error 0.5^2 + 0.5^2 = 0.5.
  const std::vector<double> y = {1.0, nan, 3.0, 7.0};
  const std::vector<double> yhat = {1.5, 2.0, 2.5, nan};
  EXPECT_NEAR(normalisedRmsError(y, yhat), std::sqrt(0.5 / 2.0), 1e-12);
}

TEST(NormalisedRmsError, RefusesDifferentLengthsTooFewPairsAndAConstantMeasurement) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(normalisedRmsError({1.0, 2.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(normalisedRmsError({1.0, nan, 2.0}, {1.0, 2.0, nan}), std::invalid_argument);
  EXPECT_THROW(normalisedRmsError({4.0, 4.0, 4.0}, {1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(normalisedRmsError(std::vector<double>(7, 0.1), std::vector<double>(7, 0.0)),
               std::invalid_argument);
  EXPECT_THROW(fitPercent({}, {}), std::invalid_argument);
  try {
    normalisedRmsError({1.0, 2.0, 3.0}, {1.0, 2.0});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("same length"), std::string::npos) << e.what();
  }
}

TEST(NoiseFloorSigma, OfASlowSinePlusGaussianNoiseIsTheNoiseSigmaWithinTenPercent) {
  const double sigma = 0.01;
  std::vector<double> y = sine(1.0, 1.0, 1000.0, 10000);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, sigma);
  for (double& v : y) v += noise(rng);
  EXPECT_NEAR(noiseFloorSigma(y), sigma, 0.1 * sigma);
}

TEST(NoiseFloorSigma, IgnoresALargerAndFasterSmoothPart) {
  // The same noise on a sine 10 times larger and 5 times faster: its 3rd difference has amplitude
  // 10 (2 sin(pi 5/1000))^3 = 3.1e-4, against the noise's sqrt(20) sigma = 0.045.
  const double sigma = 0.01;
  std::mt19937 rng(12);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> y = sine(10.0, 5.0, 1000.0, 10000);
  for (double& v : y) v += noise(rng);
  EXPECT_NEAR(noiseFloorSigma(y), sigma, 0.1 * sigma);
}

TEST(NoiseFloorSigma,
     OfANoiselessTwelveBitQuantisedSineIsNeverMoreThanTheLargestQuantisationError) {
  // 12 bits over [-1, 1]: q = 2 / 4096. Whatever the speed, the error of rounding is at most q/2,
  // so no honest estimate of its standard deviation can exceed that.
  const double q = 2.0 / 4096.0;
  for (double frequencyHz : {0.02, 0.05, 0.2, 0.5, 1.0, 3.0, 5.0}) {
    std::vector<double> y = sine(1.0, frequencyHz, 1000.0, 20000);
    for (double& v : y) v = q * std::round(v / q);
    const double floor = noiseFloorSigma(y);
    EXPECT_GE(floor, 0.0) << frequencyHz << " Hz";
    EXPECT_LE(floor, 0.5 * q) << frequencyHz << " Hz";
  }
}

TEST(NoiseFloorSigma, OfASlowNoiselessQuantisedSineIsZero) {
  // At 0.01 Hz the sine moves by at most 2 pi 0.01 / 1000 / q = 0.13 step per sample: a step is a
  // rare event, most 3rd differences are exactly 0 and so is their median.
  const double q = 2.0 / 4096.0;
  std::vector<double> y = sine(1.0, 0.01, 1000.0, 20000);
  for (double& v : y) v = q * std::round(v / q);
  EXPECT_EQ(noiseFloorSigma(y), 0.0);
}

TEST(NoiseFloorSigma, OfAQuantisedSignalWithNoiseWellAboveTheStepIsTheNoise) {
  const double q = 2.0 / 4096.0;
  const double sigma = 5.0 * q;
  std::mt19937 rng(13);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> y = sine(1.0, 0.5, 1000.0, 10000);
  for (double& v : y) v = q * std::round((v + noise(rng)) / q);
  // Dithered by the noise, the quantisation adds q^2 / 12 of white variance.
  EXPECT_NEAR(noiseFloorSigma(y), std::sqrt(sigma * sigma + q * q / 12.0), 0.1 * sigma);
}

TEST(NoiseFloorSigma, OfAPureRampOrCubicIsZero) {
  std::vector<double> ramp(2000);
  std::vector<double> cubic(2000);
  for (std::size_t i = 0; i < ramp.size(); ++i) {
    const double t = static_cast<double>(i) * 1e-3;
    ramp[i] = 0.3 + 2.5 * t;
    cubic[i] = 1.0 - t + 0.5 * t * t - 0.2 * t * t * t;
  }
  EXPECT_LT(noiseFloorSigma(ramp), 1e-12);
  EXPECT_LT(noiseFloorSigma(cubic), 1e-12);
}

TEST(NoiseFloorSigma, SkipsGapsOfMissingSamples) {
  const double sigma = 0.02;
  std::mt19937 rng(14);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> y = sine(1.0, 1.0, 1000.0, 10000);
  for (double& v : y) v += noise(rng);
  // A gap of 50 samples every 500: a difference across a gap would mix in the jump.
  for (std::size_t i = 0; i < y.size(); i += 500) {
    for (std::size_t j = i; j < i + 50; ++j) y[j] = std::numeric_limits<double>::quiet_NaN();
  }
  EXPECT_NEAR(noiseFloorSigma(y), sigma, 0.1 * sigma);
}

TEST(NoiseFloorSigma, RefusesASignalTooShortForTheDifference) {
  EXPECT_THROW(noiseFloorSigma(std::vector<double>(10, 1.0)), std::invalid_argument);
  EXPECT_NO_THROW(noiseFloorSigma(std::vector<double>(11, 1.0)));
}

}  // namespace
}  // namespace rigbench::diagnosis

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/diagnosis/measurementFloor.h"

namespace rigbench::diagnosis {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(QuantisationStep, FindsTheLvdtCountOfAQuantisedSignal) {
  const double q = 1.78e-5;  // the 12-bit LVDT of rig.toml
  std::vector<double> x(5000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double v = 0.01 * std::sin(2.0 * kPi * 0.5 * static_cast<double>(i) * 1e-3);
    x[i] = q * std::round(v / q);
  }
  EXPECT_NEAR(quantisationStep(x), q, 1e-9 * q);
}

TEST(QuantisationStep, IsZeroForAContinuousNoisySignalAndForAConstant) {
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1e-3);
  std::vector<double> x(5000);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = std::sin(1e-3 * static_cast<double>(i)) + noise(rng);
  EXPECT_EQ(quantisationStep(x), 0.0);
  EXPECT_EQ(quantisationStep(std::vector<double>(100, 2.0)), 0.0);
  EXPECT_EQ(quantisationStep({}), 0.0);
}

TEST(MeasurementFloorSigma, OfASlowQuantisedSignalIsTheRoundingErrorOfItsStep) {
  // So slow that noiseFloorSigma reads 0: what is left is the uniform rounding error q / sqrt 12.
  const double q = 0.37;  // the load cell's count [N]
  std::vector<double> x(20000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = q * std::round(50.0 * std::sin(2.0 * kPi * 0.01 * static_cast<double>(i) * 1e-3) / q);
  }
  EXPECT_NEAR(measurementFloorSigma(x), q / std::sqrt(12.0), 1e-12);
}

TEST(MeasurementFloorSigma, OfANoisyUnquantisedSignalIsItsNoise) {
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<double> x(10000);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = std::sin(2e-3 * static_cast<double>(i)) + noise(rng);
  EXPECT_NEAR(measurementFloorSigma(x), 0.05, 0.005);
}

}  // namespace
}  // namespace rigbench::diagnosis

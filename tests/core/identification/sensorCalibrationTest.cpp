#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/identification/sensorCalibration.h"

namespace rigbench::identification {
namespace {

TEST(SensorCalibration, AverageOfConstantQuantisedReadingsCarriesTheQuantiserUncertainty) {
  const Estimate e = averageReading(std::vector<double>(100, 0.37), 0.37, "load cell");
  EXPECT_DOUBLE_EQ(e.value, 0.37);
  EXPECT_NEAR(e.uncertainty, 0.37 / std::sqrt(12.0), 1e-15);
  // {1, 2, 3, 4}: s^2 = 5/3, u = sqrt(5/12).
  const Estimate f = averageReading({1.0, 2.0, 3.0, 4.0}, 0.0, "x");
  EXPECT_DOUBLE_EQ(f.value, 2.5);
  EXPECT_NEAR(f.uncertainty, std::sqrt(5.0 / 12.0), 1e-15);
  try {
    averageReading({1.0}, 0.0, "LVDT at the retracted end");
    FAIL();
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("LVDT at the retracted end"), std::string::npos);
  }
}

TEST(SensorCalibration, LineFitUncertaintiesMatchTheScatterOverRepeatedExperiments) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 0.5);
  std::vector<double> x;
  for (int i = 0; i < 20; ++i) x.push_back(0.1 * i + 1.0);
  double sumS = 0.0, sumS2 = 0.0, sumI = 0.0, sumI2 = 0.0, uS = 0.0, uI = 0.0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> y;
    for (double v : x) y.push_back(3.0 * v - 2.0 + g(rng));
    const LineFit f = fitLine(x, y, "test");
    sumS += f.slope;
    sumS2 += f.slope * f.slope;
    sumI += f.intercept;
    sumI2 += f.intercept * f.intercept;
    uS += f.slopeUncertainty;
    uI += f.interceptUncertainty;
  }
  EXPECT_NEAR(sumS / trials, 3.0, 0.05);
  EXPECT_NEAR(sumI / trials, -2.0, 0.1);
  const double sdS = std::sqrt(sumS2 / trials - (sumS / trials) * (sumS / trials));
  const double sdI = std::sqrt(sumI2 / trials - (sumI / trials) * (sumI / trials));
  EXPECT_NEAR(sdS / (uS / trials), 1.0, 0.12);
  EXPECT_NEAR(sdI / (uI / trials), 1.0, 0.12);
}

TEST(SensorCalibration, LvdtGainAndOffsetFromTheStrokeEndsAreExactForExactReadings) {
  // reading = 0.98 L + 0.0021 at L = 0.01 m and 0.06 m.
  const LvdtCalibration c =
      lvdtFromStrokeEnds({0.98 * 0.01 + 0.0021, 1e-6}, {0.98 * 0.06 + 0.0021, 1e-6}, 0.01, 0.06);
  EXPECT_NEAR(c.gain.value, 0.98, 1e-12);
  EXPECT_NEAR(c.offset.value, 0.0021, 1e-14);
  EXPECT_NEAR(c.gain.uncertainty, std::sqrt(2.0) * 1e-6 / 0.05, 1e-15);
  // offset = r1 (1 + L1/span) - r2 L1/span: sqrt(1.2^2 + 0.2^2) 1e-6.
  EXPECT_NEAR(c.offset.uncertainty, std::sqrt(1.44 + 0.04) * 1e-6, 1e-15);
  EXPECT_THROW(lvdtFromStrokeEnds({0.0, 0.0}, {0.0, 0.0}, 0.06, 0.01), std::invalid_argument);
}

TEST(SensorCalibration, StiffnessIsTheInverseSlopeOfLengthAgainstForce) {
  std::vector<double> f, x;
  for (int i = -5; i <= 5; ++i) {
    f.push_back(100.0 * i);
    x.push_back(0.03 + 100.0 * i / 3.7592e6 + (i % 2 == 0 ? 1e-7 : -1e-7));
  }
  const StiffnessEstimate s = stiffnessFromLockedPiston(f, x);
  EXPECT_NEAR(s.stiffness.value / 3.7592e6, 1.0, 0.01);
  EXPECT_GT(s.stiffness.uncertainty, 0.0);
  EXPECT_LT(s.stiffness.uncertainty, 0.02 * 3.7592e6);
  std::vector<double> flat(11, 0.03);
  flat[0] = 0.0300001;
  EXPECT_THROW(stiffnessFromLockedPiston(f, flat), std::invalid_argument);
}

TEST(SensorCalibration, ValveTrimIsTheRootOfTheForceLineWithPropagatedUncertainty) {
  const ValveTrim exact =
      valveTrimFromForces({-0.01, -0.005, 0.0, 0.005, 0.01},
                          {-300.0 - 45.0, -150.0 - 45.0, -45.0, 150.0 - 45.0, 300.0 - 45.0});
  EXPECT_NEAR(exact.currentOffset.value, 0.0015, 1e-12);
  EXPECT_NEAR(exact.currentOffset.uncertainty, 0.0, 1e-12);
  // With a driver resolution q only q / sqrt(12) is left.
  const ValveTrim stepped = valveTrimFromForces({-0.01, 0.0, 0.01}, {-345.0, -45.0, 255.0}, 0.0012);
  EXPECT_NEAR(stepped.currentOffset.uncertainty, 0.0012 / std::sqrt(12.0), 1e-12);
  // Coverage: the root scatters as the propagated uncertainty says.
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 4.0);
  const std::vector<double> i{-0.004, -0.002, 0.0, 0.002, 0.004, 0.006};
  double sum = 0.0, sum2 = 0.0, u = 0.0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> f;
    for (double c : i) f.push_back(30000.0 * (c - 0.0012) + g(rng));
    const ValveTrim v = valveTrimFromForces(i, f);
    sum += v.currentOffset.value;
    sum2 += v.currentOffset.value * v.currentOffset.value;
    u += v.currentOffset.uncertainty;
  }
  const double mean = sum / trials;
  EXPECT_NEAR(mean, 0.0012, 2e-5);
  EXPECT_NEAR(std::sqrt(sum2 / trials - mean * mean) / (u / trials), 1.0, 0.15);
}

}  // namespace
}  // namespace rigbench::identification

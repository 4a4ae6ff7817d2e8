#include <cmath>

#include <gtest/gtest.h>

#include "core/control/rigFrames.h"
#include "core/control/velocityEstimator.h"

namespace rigbench {
namespace {

TEST(VelocityEstimator, ConstantPistonVelocityIsRecoveredAfterTheFilterSettles) {
  VelocityEstimator v;
  Eigen::Vector2d rate;
  v.reset({0.0, 0.0}, {0.0, 0.0});
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 1e-3;
    ASSERT_EQ(v.update({0.02 * t, -0.01 * t}, {kNotMeasured, kNotMeasured}, {0.0, 0.0}, &rate),
              Status::Ok);
  }
  EXPECT_NEAR(rate(0), 0.02, 1e-9);
  EXPECT_NEAR(rate(1), -0.01, 1e-9);
}

TEST(VelocityEstimator, AnalogLvdtRateIsUsedWhenMeasured) {
  VelocityEstimator v;
  Eigen::Vector2d rate;
  for (int k = 0; k < 1000; ++k) v.update({0.0, 0.0}, {0.05, 0.05}, {0.0, 0.0}, &rate);
  EXPECT_NEAR(rate(0), 0.05, 1e-9);
}

// rho = rho0 + LVDT - F / k_s: a rising pushing force shortens the actuator.
TEST(VelocityEstimator, LoadCellDeflectionRateIsSubtracted) {
  VelocityEstimatorConfig config;
  VelocityEstimator v(config);
  Eigen::Vector2d rate;
  const double forceRate = 1000.0;  // N/s
  for (int k = 0; k < 1000; ++k) {
    v.update({0.0, 0.0}, {kNotMeasured, kNotMeasured}, {forceRate * k * 1e-3, 0.0}, &rate);
  }
  EXPECT_NEAR(rate(0), -forceRate / config.loadCellStiffness(0), 1e-12);
}

TEST(VelocityEstimator, NonFiniteReadingIsRefused) {
  VelocityEstimator v;
  Eigen::Vector2d rate(7.0, 7.0);
  EXPECT_EQ(v.update({std::nan(""), 0.0}, {0.0, 0.0}, {0.0, 0.0}, &rate), Status::InvalidInput);
  EXPECT_EQ(rate(0), 7.0);
}

}  // namespace
}  // namespace rigbench

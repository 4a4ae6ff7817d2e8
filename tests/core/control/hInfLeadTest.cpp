#include <cmath>

#include <gtest/gtest.h>

#include "core/control/hInfLead.h"

namespace rigbench {
namespace {

TEST(HInfLead, CoefficientsAreTheOracleTustinValues) {
  HInfLead c(HInfLeadConfig{});
  EXPECT_NEAR(c.coefficients().b0, 469.875916870416, 1e-9);
  EXPECT_NEAR(c.coefficients().b1, -467.53239608802, 1e-9);
  EXPECT_NEAR(c.coefficients().a1, -0.9559902200489, 1e-12);
}

// A constant error e gives u -> C(1) e = (I wa^2 / 3) e = 53.25 e, the static stiffness.
TEST(HInfLead, ConstantErrorConvergesToTheStaticStiffness) {
  HInfLeadConfig config;
  config.feedforward = false;
  HInfLead c(config);
  double tau = 0.0;
  for (int k = 0; k < 2000; ++k) ASSERT_EQ(c.update({0.01, 0.0, 0.0, 0.0, 0.0}, &tau), Status::Ok);
  EXPECT_NEAR(tau, 53.25 * 0.01, 1e-9);
}

// The first sample of the step response is b0 e, the second b0 e + b1 e - a1 b0 e.
TEST(HInfLead, StepResponseFollowsTheDifferenceEquation) {
  HInfLeadConfig config;
  config.feedforward = false;
  HInfLead c(config);
  const FirstOrderSection s = c.coefficients();
  double u0 = 0.0, u1 = 0.0;
  c.update({1.0, 0.0, 0.0, 0.0, 0.0}, &u0);
  c.update({1.0, 0.0, 0.0, 0.0, 0.0}, &u1);
  EXPECT_NEAR(u0, s.b0, 1e-12);
  EXPECT_NEAR(u1, s.b0 + s.b1 - s.a1 * s.b0, 1e-12);
}

TEST(HInfLead, FeedforwardAddsInertiaTimesDesiredAcceleration) {
  HInfLead c(HInfLeadConfig{});
  double tau = 0.0;
  c.update({0.0, 0.0, 3.0, 0.0, 0.0}, &tau);
  EXPECT_NEAR(tau, 0.71 * 3.0, 1e-12);
}

TEST(HInfLead, CornerAboveNyquistIsRefused) {
  HInfLeadConfig config;
  config.spec.omegaA = 2000.0;
  std::string error;
  EXPECT_FALSE(config.isValid(&error));
  EXPECT_NE(error.find("spec.omegaA = 2000"), std::string::npos) << error;
}

}  // namespace
}  // namespace rigbench

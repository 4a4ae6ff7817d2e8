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

// Retuned to wa = 30 rad/s the section is eq. 5.64 at x = wa Ts = 0.03, and the next output
// continues from the kept memory: u = b0' e - a1' u[k-1] + b1' e[k-1].
TEST(HInfLead, RetuningRediscretisesEquation5_64AndKeepsTheMemory) {
  HInfLeadConfig config;
  config.feedforward = false;
  HInfLead c(config);
  double u1 = 0.0;
  ASSERT_EQ(c.update({0.01, 0.0, 0.0, 0.0, 0.0}, &u1), Status::Ok);
  config.spec.omegaA = 30.0;
  c.retune(config);
  const double x = 0.03, gain = 0.71 * 900.0 * (6.0 + x) / (2.0 + 3.0 * x);
  const double b0 = gain, b1 = gain * (x - 6.0) / (x + 6.0), a1 = (3.0 * x - 2.0) / (3.0 * x + 2.0);
  EXPECT_NEAR(c.coefficients().b0, b0, 1e-9);
  EXPECT_NEAR(c.coefficients().b1, b1, 1e-9);
  EXPECT_NEAR(c.coefficients().a1, a1, 1e-12);
  double u2 = 0.0;
  ASSERT_EQ(c.update({0.02, 0.0, 0.0, 0.0, 0.0}, &u2), Status::Ok);
  EXPECT_NEAR(u2, b0 * 0.02 + b1 * 0.01 - a1 * u1, 1e-9);
}

}  // namespace
}  // namespace rigbench

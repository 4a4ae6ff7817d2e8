#include <cmath>

#include <gtest/gtest.h>

#include "core/control/pdComputedTorque.h"
#include "core/design/pdDesign.h"
#include "core/lti/stepResponse.h"
#include "core/lti/transferFunction.h"

namespace rigbench {
namespace {

TEST(PdComputedTorque, TorqueIsEquation5_5) {
  PdComputedTorque pd(PdComputedTorqueConfig{});
  double tau = 0.0;
  ASSERT_EQ(pd.update({0.4, 0.1, 2.0, 0.35, 0.3}, &tau), Status::Ok);
  EXPECT_NEAR(tau, 0.71 * (2.0 + 632.0 * 0.05 + 35.7 * (0.1 - 0.3)), 1e-12);
}

TEST(PdComputedTorque, FeedforwardOffDropsTheAccelerationTerm) {
  PdComputedTorqueConfig c;
  c.feedforward = false;
  PdComputedTorque pd(c);
  double tau = 0.0;
  ASSERT_EQ(pd.update({0.0, 0.0, 5.0, 0.0, 0.0}, &tau), Status::Ok);
  EXPECT_DOUBLE_EQ(tau, 0.0);
}

// On the double integrator I gamma'' = tau, sampled at 1 kHz, a step of gamma_des (with
// gamma_des' = 0, so the derivative acts on the measurement) follows the closed form
// Kp / (s^2 + Kd s + Kp) to within the sampling effect.
TEST(PdComputedTorque, StepResponseOnTheJointFollowsTheClosedLoopTransferFunction) {
  PdComputedTorque pd(PdComputedTorqueConfig{});
  const double inertia = 0.71, ts = 1e-3, substep = 1e-5;
  double gamma = 0.0, omega = 0.0, worst = 0.0;
  const lti::TransferFunction t(lti::Polynomial({632.0}), lti::Polynomial({632.0, 35.7, 1.0}));
  const lti::StepResponse ideal = lti::stepResponse(t, 0.5, ts);
  for (std::size_t k = 0; k < ideal.t.size(); ++k) {
    worst = std::max(worst, std::abs(gamma - ideal.y[k]));
    double tau = 0.0;
    ASSERT_EQ(pd.update({1.0, 0.0, 0.0, gamma, omega}, &tau), Status::Ok);
    for (int j = 0; j < 100; ++j) {  // zero-order hold on the torque, fine integration
      omega += tau / inertia * substep;
      gamma += omega * substep;
    }
  }
  ASSERT_NEAR(ideal.y.back(), 1.0, 1e-3);
  EXPECT_LT(worst, 0.03);  // a 1 ms hold against 25 rad/s dynamics: a few percent
}

TEST(PdComputedTorque, NonFiniteInputIsRefusedAndTheOutputUntouched) {
  PdComputedTorque pd(PdComputedTorqueConfig{});
  double tau = 123.0;
  EXPECT_EQ(pd.update({0.0, 0.0, 0.0, std::nan(""), 0.0}, &tau), Status::InvalidInput);
  EXPECT_EQ(tau, 123.0);
  EXPECT_EQ(pd.update({0.0, 0.0, 0.0, 0.0, 0.0}, nullptr), Status::InvalidInput);
}

TEST(PdComputedTorque, InvalidConfigurationThrowsNamingTheField) {
  PdComputedTorqueConfig c;
  c.inertiaEstimate = -0.7;
  try {
    PdComputedTorque pd(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inertiaEstimate = -0.7"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rigbench

#include <cmath>

#include <gtest/gtest.h>

#include "core/control/robustPid.h"

namespace rigbench {
namespace {

// Simulates I gamma'' = tau + disturbance with the controller at 1 kHz (zero-order hold).
double finalErrorWithConstantDisturbance(PositionController& c, double disturbance, double tEnd) {
  const double inertia = 0.71, ts = 1e-3, substep = 1e-5;
  double gamma = 0.0, omega = 0.0;
  for (double t = 0.0; t < tEnd; t += ts) {
    double tau = 0.0;
    EXPECT_NE(c.update({0.3, 0.0, 0.0, gamma, omega}, &tau), Status::InvalidInput);
    for (int j = 0; j < 100; ++j) {
      omega += (tau + disturbance) / inertia * substep;
      gamma += omega * substep;
    }
  }
  return 0.3 - gamma;
}

TEST(RobustPid, TorqueIsEquation5_39AtTheFirstStep) {
  RobustPid pid(RobustPidConfig{});
  double tau = 0.0;
  ASSERT_EQ(pid.update({0.4, 0.1, 2.0, 0.35, 0.3}, &tau), Status::Ok);
  const double e = 0.05;
  EXPECT_NEAR(tau, 0.71 * (2.0 + 118.4 * e + 18.85 * (0.1 - 0.3) + 248.1 * e * 1e-3), 1e-12);
}

TEST(RobustPid, IntegralActionRejectsAConstantDisturbanceTorque) {
  RobustPid pid(RobustPidConfig{});
  // Triple pole at -6.28 rad/s: 5 s is about 30 time constants.
  EXPECT_NEAR(finalErrorWithConstantDisturbance(pid, -2.0, 5.0), 0.0, 1e-5);
}

TEST(RobustPid, FrozenIntegratorLeavesTheProportionalSteadyStateError) {
  RobustPid pid(RobustPidConfig{});
  pid.freezeIntegrator(true);
  // With the integrator held at zero the loop is PD: e_ss = -d / (I^ Kp).
  EXPECT_NEAR(finalErrorWithConstantDisturbance(pid, -2.0, 5.0), 2.0 / (0.71 * 118.4), 1e-4);
  EXPECT_DOUBLE_EQ(pid.state().integral, 0.0);
}

TEST(RobustPid, SaturatedOutputStopsIntegrationInTheErrorsDirection) {
  RobustPidConfig c;
  c.torqueLimit = 1.0;
  RobustPid pid(c);
  double tau = 0.0;
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(pid.update({1.0, 0.0, 0.0, 0.0, 0.0}, &tau), Status::Saturated);
    EXPECT_DOUBLE_EQ(tau, 1.0);
  }
  EXPECT_DOUBLE_EQ(pid.state().integral, 0.0);
}

TEST(RobustPid, IntegralIsClampedToItsTorqueLimit) {
  RobustPidConfig c;
  c.integralTorqueLimit = 0.5;
  RobustPid pid(c);
  double tau = 0.0;
  for (int k = 0; k < 20000; ++k) pid.update({0.01, 0.0, 0.0, 0.0, 0.0}, &tau);
  EXPECT_NEAR(0.71 * 248.1 * pid.state().integral, 0.5, 1e-12);
}

TEST(RobustPid, ResetClearsTheIntegrator) {
  RobustPid pid(RobustPidConfig{});
  double tau = 0.0;
  pid.update({1.0, 0.0, 0.0, 0.0, 0.0}, &tau);
  pid.reset();
  EXPECT_DOUBLE_EQ(pid.state().integral, 0.0);
}

TEST(RobustPid, UnstableGainsAreRefusedAtConstruction) {
  RobustPidConfig c;
  c.gains = PidGains{1.0, 1.0, 5.0};
  EXPECT_THROW(RobustPid pid(c), std::invalid_argument);
}

// Retuning keeps I^ Ki int e: right after a change of Ki and I^ the torque is
// I^new (Kp e + Kd e') + (integral torque before) + I^new Ki_new e Ts (this step's integration).
TEST(RobustPid, RetuningKeepsTheIntegralTorqueSoTheJointIsNotKicked) {
  RobustPid pid(RobustPidConfig{});
  double tau = 0.0;
  for (int k = 0; k < 200; ++k) ASSERT_EQ(pid.update({0.05, 0.0, 0.0, 0.0, 0.0}, &tau), Status::Ok);
  const double integralTorque = 0.71 * 248.1 * 200 * 0.05 * 1e-3;
  ASSERT_NEAR(0.71 * 248.1 * pid.state().integral, integralTorque, 1e-12);

  RobustPidConfig next;
  next.gains = PidGains{200.0, 30.0, 600.0};
  next.inertiaEstimate = 0.8;
  pid.retune(next);
  EXPECT_NEAR(0.8 * 600.0 * pid.state().integral, integralTorque, 1e-12);
  ASSERT_EQ(pid.update({0.05, 0.0, 0.0, 0.0, 0.0}, &tau), Status::Ok);
  EXPECT_NEAR(tau, 0.8 * 200.0 * 0.05 + integralTorque + 0.8 * 600.0 * 0.05 * 1e-3, 1e-12);
}

TEST(RobustPid, RetuningToASmallerIntegralLimitClampsTheIntegral) {
  RobustPid pid(RobustPidConfig{});
  double tau = 0.0;
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(pid.update({0.1, 0.0, 0.0, 0.0, 0.0}, &tau), Status::Ok);
  RobustPidConfig next;
  next.integralTorqueLimit = 0.5;  // below the 0.71 * 248.1 * 0.1 = 17.6 N m accumulated
  pid.retune(next);
  EXPECT_NEAR(0.71 * 248.1 * pid.state().integral, 0.5, 1e-12);
}

}  // namespace
}  // namespace rigbench

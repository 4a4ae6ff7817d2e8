// The as-built low-frequency null pressure gain (AsBuiltEffectsConfig::lowFrequencyGain*,
// docs/model.md 7.1): a lag-lead on the valve opening F~ sees, static gain g, high-frequency
// gain 1, pole at f_c and zero at g f_c.
#include <cmath>
#include <complex>
#include <string>

#include <gtest/gtest.h>

#include "sim/actuator.h"
#include "sim/actuatorConfig.h"
#include "sim/actuatorLowFrequencyGain.h"

namespace rigbench::sim {
namespace {

constexpr double kT = 2.0e-4;
constexpr double kPi = 3.141592653589793;

TEST(LowFrequencyGain, StepOfTheOpeningFollowsTheDiscreteLagLeadClosedForm) {
  const double g = 2.5;
  const double fc = 2.0;
  LowFrequencyGain effect(g, fc, kT);
  ASSERT_TRUE(effect.enabled());
  effect.reset(0.0);
  const double alpha = 1.0 - std::exp(-2.0 * kPi * fc * kT);
  const double u = 3.0e-6;
  for (int n = 1; n <= 5000; ++n) {
    const double expected = u * (1.0 + (g - 1.0) * (1.0 - std::pow(1.0 - alpha, n)));
    ASSERT_NEAR(effect.step(u), expected, 1e-18) << n;
  }
  // 5000 periods = 1 s = 12.6 time constants: the static gain g.
  EXPECT_NEAR(effect.step(u) / u, g, 1e-5);
}

TEST(LowFrequencyGain, SinusoidGainMatchesTheContinuousLagLeadAtOneAndNinetyFiveHertz) {
  const double g = 3.0;
  const double fc = 1.0;
  for (double f : {1.0, 95.0}) {
    LowFrequencyGain effect(g, fc, kT);
    effect.reset(0.0);
    // Run 20 s (the lag's transient decays as exp(-2 pi f_c t)), then fit one second: whole
    // periods of both frequencies (5000 samples).
    const int settle = static_cast<int>(std::lround(20.0 / kT));
    const int window = static_cast<int>(std::lround(1.0 / kT));
    std::complex<double> fitted = 0.0;
    for (int n = 0; n < settle + window; ++n) {
      const double t = n * kT;
      const double y = effect.step(std::sin(2.0 * kPi * f * t));
      if (n >= settle) fitted += y * std::exp(std::complex<double>(0.0, -2.0 * kPi * f * t));
    }
    const double gain = 2.0 * std::abs(fitted) / window;
    // The fitted phasor of sin is (N / 2)(-j): the output's phase is arg(j fitted).
    const double phaseDeg = std::arg(std::complex<double>(0.0, 1.0) * fitted) * 180.0 / kPi;
    const std::complex<double> closedForm =
        1.0 + (g - 1.0) / (1.0 + std::complex<double>(0.0, f / fc));
    EXPECT_NEAR(gain, std::abs(closedForm), 2e-3 * std::abs(closedForm)) << f << " Hz";
    EXPECT_NEAR(phaseDeg, std::arg(closedForm) * 180.0 / kPi, 0.1) << f << " Hz";
  }
  // At 95 Hz (the rig's limit cycle) the closed form is 1.0004 at -1.2 deg: the crossover keeps
  // the published blocks' gain and phase.
}

TEST(LowFrequencyGain, SpanClampsTheBoostToAFixedExtraOpening) {
  // With span s the extra opening never exceeds (g - 1) s: a large step gets u + (g - 1) s.
  const double g = 3.0;
  LowFrequencyGain effect(g, 5.0, kT, 1.0e-6);
  effect.reset(0.0);
  double y = 0.0;
  for (int n = 0; n < 5000; ++n) y = effect.step(1.0e-5);
  EXPECT_NEAR(y, 1.0e-5 + (g - 1.0) * 1.0e-6, 1e-18);
  for (int n = 0; n < 5000; ++n) y = effect.step(-4.0e-7);  // inside the span: the full g
  EXPECT_NEAR(y, -4.0e-7 * g, 1e-15);
}

TEST(LowFrequencyGain, OffReturnsTheOpeningUnchanged) {
  LowFrequencyGain effect(1.0, 0.0, kT);
  EXPECT_FALSE(effect.enabled());
  EXPECT_EQ(effect.step(1.7e-5), 1.7e-5);
}

TEST(LowFrequencyGain, LockedProportionalLoopErrorShrinksAndRestIsUnchanged) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  const auto settledForce = [](const ActuatorConfig& config, double command) {
    Actuator actuator(config, ForceLoop::Proportional);
    ActuatorOutput out;
    ActuatorInput in;
    in.forceCommand = command;
    for (int k = 0; k < 10000; ++k) actuator.step(in, &out);  // 2 s, 12 corner time constants
    return out.sensedForce;
  };
  const double restNominal = settledForce(c, 0.0);
  const double nominal = settledForce(c, 100.0);
  c.asBuilt.lowFrequencyGainRatio = 2.0;
  c.asBuilt.lowFrequencyGainCornerHz = 1.0;
  // At rest the opening is at null: the effect changes nothing there (trim and A14 unchanged).
  EXPECT_NEAR(settledForce(c, 0.0), restNominal, 0.05);
  const double boosted = settledForce(c, 100.0);
  // Static error 100 / (1 + L): a doubled null gain roughly halves it (F~ is nearly linear at
  // these openings, the hysteresis adds its own part).
  const double errorNominal = 100.0 - nominal;
  const double errorBoosted = 100.0 - boosted;
  EXPECT_GT(errorNominal, 0.0);
  EXPECT_LT(errorBoosted, 0.7 * errorNominal);
  EXPECT_GT(errorBoosted, 0.3 * errorNominal);
}

TEST(LowFrequencyGain, ConfigRejectsARatioBelowOneAndAMissingCorner) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  std::string error;
  c.asBuilt.lowFrequencyGainRatio = 0.5;
  c.asBuilt.lowFrequencyGainCornerHz = 1.0;
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_NE(error.find("asBuilt.lowFrequencyGainRatio"), std::string::npos) << error;
  c.asBuilt.lowFrequencyGainRatio = 2.0;
  c.asBuilt.lowFrequencyGainCornerHz = 0.0;
  error.clear();
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_NE(error.find("asBuilt.lowFrequencyGainCornerHz"), std::string::npos) << error;
}

}  // namespace
}  // namespace rigbench::sim

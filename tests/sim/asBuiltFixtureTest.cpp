// The as-built actuator fixture compliance (AsBuiltEffectsConfig::fixtureStiffness*, docs/model.md
// 7.1): a massless spring with one stiffness in compression (push) and another in tension (pull)
// and a softening/hardening term, in series between the actuator body and ground.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/actuator.h"
#include "sim/actuatorConfig.h"

namespace rigbench::sim {
namespace {

constexpr double kT = 2.0e-4;

AsBuiltEffectsConfig fixture(double push, double pull, double nonlinearity) {
  AsBuiltEffectsConfig e;
  e.fixtureStiffnessPush = push;
  e.fixtureStiffnessPull = pull;
  e.fixtureNonlinearity = nonlinearity;
  return e;
}

TEST(FixtureCompliance, LinearDeflectionIsForceOverTheStiffnessOfItsSide) {
  const AsBuiltEffectsConfig e = fixture(2.0e6, 5.0e5, 0.0);
  EXPECT_DOUBLE_EQ(fixtureDeflection(e, 400.0), 400.0 / 2.0e6);
  EXPECT_DOUBLE_EQ(fixtureDeflection(e, -300.0), -300.0 / 5.0e5);
  EXPECT_DOUBLE_EQ(fixtureCompliance(e, 400.0), 1.0 / 2.0e6);
  EXPECT_DOUBLE_EQ(fixtureCompliance(e, -300.0), 1.0 / 5.0e5);
  EXPECT_EQ(fixtureDeflection(AsBuiltEffectsConfig{}, 900.0), 0.0);  // rigid: the published model
  EXPECT_EQ(fixtureCompliance(AsBuiltEffectsConfig{}, 900.0), 0.0);
}

TEST(FixtureCompliance, NonlinearTermSoftensAtHighForceAndItsComplianceIsTheDerivative) {
  const AsBuiltEffectsConfig e = fixture(1.0e6, 1.0e6, 0.5);
  // x_f(F) = F / k (1 + n |F| / 1000 N): at 800 N, 800e-6 (1.4) m.
  EXPECT_NEAR(fixtureDeflection(e, 800.0), 800.0e-6 * 1.4, 1e-15);
  EXPECT_NEAR(fixtureDeflection(e, -800.0), -800.0e-6 * 1.4, 1e-15);
  for (double f : {-700.0, -50.0, 20.0, 600.0}) {
    const double h = 1e-3;
    const double numeric = (fixtureDeflection(e, f + h) - fixtureDeflection(e, f - h)) / (2 * h);
    EXPECT_NEAR(fixtureCompliance(e, f), numeric, 1e-12) << f;
  }
  // Hardening (n < 0) stays monotone up to 1000 N at the lower bound.
  EXPECT_GT(fixtureCompliance(fixture(1.0e6, 1.0e6, -0.45), 1000.0), 0.0);
}

// Locked actuator, proportional loop, the command ramped to `command` over 0.5 s and held for
// 0.5 s (a slow ramp: the trapezoidal travel integral below is then accurate).
ActuatorOutput settled(const ActuatorConfig& c, double command, double* travel) {
  Actuator actuator(c, ForceLoop::Proportional);
  ActuatorOutput out;
  actuator.step(ActuatorInput{}, &out);
  const double start = out.deflection + out.fixtureDeflection;
  ActuatorInput in;
  double integral = 0.0;
  double previous = out.relativeVelocity;
  for (int k = 0; k < 5000; ++k) {
    in.forceCommand = command * std::min(1.0, k / 2500.0);
    actuator.step(in, &out);
    integral += 0.5 * (previous + out.relativeVelocity) * kT;
    previous = out.relativeVelocity;
  }
  *travel = integral - (out.deflection + out.fixtureDeflection - start);
  return out;
}

TEST(FixtureCompliance, LockedActuatorDeflectsTheFixtureByTheSensedForceOverEachSidesStiffness) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.asBuilt = fixture(2.0e6, 5.0e5, 0.0);
  double mismatch = 0.0;
  const ActuatorOutput push = settled(c, 400.0, &mismatch);
  EXPECT_GT(push.sensedForce, 300.0);
  EXPECT_NEAR(push.fixtureDeflection, push.sensedForce / 2.0e6, 1e-12);
  // The piston moves in the cylinder by the load cell's and the fixture's deflection together
  // (without the fixture's travel the mismatch would be the whole x_f; the trapezoid over the
  // sampled relative velocity of the quantised-current loop is good to a few per cent).
  EXPECT_NEAR(mismatch, 0.0, 0.05 * push.fixtureDeflection);
  const ActuatorOutput pull = settled(c, -300.0, &mismatch);
  EXPECT_LT(pull.sensedForce, -200.0);
  EXPECT_NEAR(pull.fixtureDeflection, pull.sensedForce / 5.0e5, 1e-12);
  EXPECT_NEAR(mismatch, 0.0, 0.05 * std::abs(pull.fixtureDeflection));
  // The LVDT spans the piston in its cylinder: it sees the fixture's bending.
  EXPECT_NEAR(pull.measuredLength, pull.deflection + pull.fixtureDeflection,
              c.sensors.lvdtResolution);
}

TEST(FixtureCompliance, SofterSideRespondsSlowerThanTheStiffSideAndTheRigidActuator) {
  // The softer the fixture, the more the piston must travel for the same force, against the
  // hydraulic damping: the response to a pull step is slower than to the same push step.
  ActuatorConfig rigid = loadActuatorConfig(defaultRigFile());
  ActuatorConfig c = rigid;
  c.asBuilt = fixture(4.0e6, 2.0e5, 0.0);
  const auto riseSamples = [](const ActuatorConfig& config, double command) {
    Actuator actuator(config, ForceLoop::Proportional);
    ActuatorOutput out;
    actuator.step(ActuatorInput{}, &out);
    const double start = out.sensedForce;
    ActuatorInput in;
    in.forceCommand = start + command;
    double finalForce = 0.0;
    std::vector<double> force;
    for (int k = 0; k < 3000; ++k) {
      actuator.step(in, &out);
      force.push_back(out.sensedForce - start);
    }
    finalForce = force.back();
    int k = 0;
    while (k < static_cast<int>(force.size()) && std::abs(force[k]) < 0.63 * std::abs(finalForce))
      ++k;
    return k;
  };
  const int rigidPull = riseSamples(rigid, -100.0);
  const int softPull = riseSamples(c, -100.0);
  const int stiffPush = riseSamples(c, 100.0);
  EXPECT_GT(softPull, stiffPush);
  EXPECT_GT(softPull, rigidPull);
}

TEST(FixtureCompliance, ValidationNamesTheFieldValueAndRule) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.asBuilt.fixtureStiffnessPush = 1.0e6;  // the pull side left rigid: refused
  c.asBuilt.fixtureNonlinearity = -0.6;
  std::string error;
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_NE(error.find("asBuilt.fixtureStiffnessPull"), std::string::npos) << error;
  EXPECT_NE(error.find("asBuilt.fixtureNonlinearity"), std::string::npos) << error;
  EXPECT_NE(error.find("-0.6"), std::string::npos) << error;
  c.asBuilt.fixtureStiffnessPull = 5.0e5;
  c.asBuilt.fixtureNonlinearity = 0.5;
  EXPECT_TRUE(c.isValid(&error)) << error;
}

}  // namespace
}  // namespace rigbench::sim

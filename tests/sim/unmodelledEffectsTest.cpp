#include <cmath>

#include <gtest/gtest.h>

#include "sim/unmodelledEffects.h"

namespace rigbench::sim {
namespace {

TEST(UnmodelledEffects, EveryEffectIsNeutralWhenOff) {
  const UnmodelledEffectsConfig off;
  EXPECT_EQ(supplyPressureRatio(off.supplyPressureDrop, 3.45e6, 1e-3), 1.0);
  EXPECT_EQ(mountDeflection(off.mountCompliance, 500.0), 0.0);
  EXPECT_EQ(pistonFriction(off.pistonFriction, 0.01, 1.0), 0.0);
  SensorFrame f;
  f.lvdt = {1e-3, -2e-3};
  f.force = {10.0, -20.0};
  applySensorErrors(off.sensorErrors, &f);
  EXPECT_EQ(f.lvdt[0], 1e-3);
  EXPECT_EQ(f.force[1], -20.0);
}

TEST(SupplyPressureDrop, FallsLinearlyWithFlowDownToTheFloor) {
  SupplyPressureDropConfig c;
  c.enabled = true;
  c.resistance = 2e10;
  c.minimumRatio = 0.3;
  EXPECT_DOUBLE_EQ(supplyPressureRatio(c, 3.45e6, 0.0), 1.0);
  EXPECT_NEAR(supplyPressureRatio(c, 3.45e6, 1e-5), 1.0 - 2e10 * 1e-5 / 3.45e6, 1e-12);
  EXPECT_DOUBLE_EQ(supplyPressureRatio(c, 3.45e6, 1.0), 0.3);
}

TEST(MountCompliance, IsAsymmetricAndStiffensWithLoad) {
  MountComplianceConfig c;
  c.enabled = true;
  c.pushStiffness = 2e6;
  c.pullStiffness = 5e6;
  c.hardeningForce = 300.0;
  // Small loads: the initial stiffnesses.
  EXPECT_NEAR(mountDeflection(c, 1.0), 1.0 / 2e6, 1e-9);
  EXPECT_NEAR(mountDeflection(c, -1.0), -1.0 / 5e6, 1e-9);
  // Secant compliance falls with load (hardening); the local stiffness at F is k0 (1 + F/h).
  EXPECT_LT(mountDeflection(c, 600.0) / 600.0, mountDeflection(c, 60.0) / 60.0);
  const double h = 1e-3;
  const double local = 2.0 * h / (mountDeflection(c, 300.0 + h) - mountDeflection(c, 300.0 - h));
  EXPECT_NEAR(local, 2e6 * 2.0, 1.0);
}

TEST(PistonFriction, BreaksAwayAtTwentySevenNewtonsPushingAndFifteenPulling) {
  PistonFrictionConfig c;
  c.enabled = true;
  // Well above the smoothing velocity, well below the Stribeck velocity: the stiction level.
  EXPECT_NEAR(pistonFriction(c, 2e-5 * 50.0, 1.0),
              27.0 * std::exp(-1.0) + 7.0 * (1 - std::exp(-1.0)), 1e-6);
  EXPECT_NEAR(pistonFriction(c, 5e-4, 1.0), std::tanh(5.0) * (7.0 + 20.0 * std::exp(-0.25)), 1e-9);
  EXPECT_NEAR(pistonFriction(c, -5e-4, 1.0), -std::tanh(5.0) * (7.0 + 8.0 * std::exp(-0.25)), 1e-9);
}

TEST(PistonFriction, KineticLevelScalesWithSupplyPressure) {
  PistonFrictionConfig c;
  c.enabled = true;
  const double fast = 0.02;  // 20 Stribeck velocities: kinetic only
  EXPECT_NEAR(pistonFriction(c, fast, 1.0), 7.0, 1e-9);
  EXPECT_NEAR(pistonFriction(c, fast, 0.5), 3.5, 1e-9);
  EXPECT_NEAR(pistonFriction(c, -fast, 0.5), -3.5, 1e-9);
}

TEST(SensorErrors, ApplyGainThenOffsetPerChannel) {
  SensorErrorConfig c;
  c.enabled = true;
  c.lvdtGain = {1.1, 0.9};
  c.lvdtOffset = {1e-4, -2e-4};
  c.forceGain = {1.05, 1.0};
  c.forceOffset = {2.0, -3.0};
  SensorFrame f;
  f.lvdt = {1e-3, 2e-3};
  f.force = {100.0, 50.0};
  applySensorErrors(c, &f);
  EXPECT_DOUBLE_EQ(f.lvdt[0], 1.1e-3 + 1e-4);
  EXPECT_DOUBLE_EQ(f.lvdt[1], 0.9 * 2e-3 - 2e-4);
  EXPECT_DOUBLE_EQ(f.force[0], 107.0);
  EXPECT_DOUBLE_EQ(f.force[1], 47.0);
}

TEST(CommandDelay, ReturnsTheCommandOfExactlyNStepsAgo) {
  CommandDelay d;
  d.configure(3);
  d.reset({0.0, 0.0});
  for (int k = 0; k < 20; ++k) {
    const auto out = d.push({static_cast<double>(k), -static_cast<double>(k)});
    const double expected = k >= 3 ? static_cast<double>(k - 3) : 0.0;
    EXPECT_EQ(out[0], expected) << k;
    EXPECT_EQ(out[1], -expected) << k;
  }
  d.configure(0);
  EXPECT_EQ(d.push({5.0, 6.0})[0], 5.0);
}

}  // namespace
}  // namespace rigbench::sim
